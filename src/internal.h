/* SPDX-License-Identifier: MIT */
/*
 * Declarations shared by the library's files; never installed. Names with a gp__ prefix are
 * private to the library but used across its files.
 */
#ifndef GP_INTERNAL_H
#define GP_INTERNAL_H

#include "glossprint.h"
#include "checked.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

#if defined(__GNUC__) || defined(__clang__)
#define GP_PRINTF(fmt_index, first_arg) __attribute__((format(printf, fmt_index, first_arg)))
#else
#define GP_PRINTF(fmt_index, first_arg)
#endif

/* The hottest loops (the SSIM filters, the display luminances, Eq. 1 per pixel, the ink
 * model), compiled twice where the compiler can, for AVX2 and for the baseline, the processor
 * choosing at load time (GCC's target_clones: Clang 14 does not export a cloned function from
 * its file, so Clang builds, the ThreadSanitizer one among them, have the baseline only).
 * Without contraction into FMA (ISO C's default in GCC) and without reductions reordered, both
 * give the same bits. Their files are compiled without trapping math (CMakeLists.txt), so that
 * their clamps vectorize. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) &&                             \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define GP__WIDE_VECTORS __attribute__((target_clones("avx2", "default")))
#else
#define GP__WIDE_VECTORS
#endif

#define GP_MESSAGE_MAX 1024
/* The library's own name for the public frame limit (viewing.h). */
#define GP__MAX_FRAMES GP_MAX_FRAMES

/* A regular file this context has read: an output may not replace it. */
typedef struct gp__input_id {
    uint64_t dev;
    uint64_t ino;
    char *path;
} gp__input_id;

/* An output written under its temporary name and held until gp_ctx_commit_outputs. */
typedef struct gp__held {
    char *tmp_path;   /* the temporary file */
    char *final_path; /* where it goes; NULL: standard output */
    bool stream;      /* final_path is a device or FIFO: copied into it, not renamed */
    int fd;           /* the stream's target, once opened; -1 before */
} gp__held;

/* What a context holds: its configuration with defaults filled in, its last error, the inputs
 * it has read and the outputs it holds back. */
struct gp_ctx {
    gp_ctx_config config;
    gp_status last_status;
    char last_error[GP_MESSAGE_MAX];
    char subject[GP_MESSAGE_MAX / 2]; /* names messages that have no file of their own */
    gp__input_id *inputs;
    size_t input_count, input_cap;
    bool holding; /* gp_ctx_hold_outputs was called: commits wait for gp_ctx_commit_outputs */
    gp__held *held;
    size_t held_count, held_cap;
    /* The last light probe read, by its path: a viewing's probe is read once however many
     * viewings name it (fitting a viewing makes several; "-" can be read only once) */
    char *probe_path;
    gp_image *probe_image;
};

/* The light probe image at `path`, read once per context and kept until the context goes or
 * another probe is read. Borrowed. */
gp_status gp__ctx_probe_image(gp_ctx *ctx, const char *path, const gp_image **out);

/* ---- option structs (ctx.c) ---- */

/* Reads a caller's option struct whose first field is its size: copies the prefix that size
 * covers over `dst` (the library's struct of `full` bytes, holding the defaults) and sets dst's
 * size to `full`, so that a program built against an older, shorter header keeps working and
 * gets the defaults for the fields it does not know (docs/style.md, item 8). False, with `dst`
 * untouched, when the size covers no field after itself or is larger than `full`: the caller
 * reports it. */
bool gp__options_prefix(void *dst, const void *src, size_t full);

/* ---- messages (ctx.c) ---- */

/* Formats "path: reason" (or just the reason for a NULL path) and sends it to the callback at
 * `level`; an error is also stored as the last error. Returns `status`. */
gp_status gp__message(gp_ctx *ctx, gp_log_level level, gp_status status, const char *path,
                      const char *fmt, ...) GP_PRINTF(5, 6);
/* An error: reported, stored and returned, so an error site reports and returns at once. */
#define gp__fail(ctx, status, ...) gp__message(ctx, GP_LOG_ERROR, status, __VA_ARGS__)
/* A warning or a note; the last error is not touched. */
#define gp__warn(ctx, ...) ((void)gp__message(ctx, GP_LOG_WARNING, GP_OK, __VA_ARGS__))
#define gp__note(ctx, ...) ((void)gp__message(ctx, GP_LOG_INFO, GP_OK, __VA_ARGS__))
/* Reports progress; returns GP_ERR_CANCELLED (already reported) if the callback asks to stop. */
gp_status gp__progress(gp_ctx *ctx, const char *stage, uint64_t done, uint64_t total);

/* ---- memory (ctx.c) ---- */

/* Allocates n bytes through the context's allocator; NULL (reported as GP_ERR_NOMEM, or
 * GP_ERR_LIMIT above the cap) for 0, above the cap, or on failure. */
void *gp__alloc(gp_ctx *ctx, size_t n);
/* As gp__alloc for count * size bytes, checked for overflow. */
void *gp__alloc_array(gp_ctx *ctx, size_t count, size_t size);
/* As gp__alloc_array, zero-filled. */
void *gp__calloc_array(gp_ctx *ctx, size_t count, size_t size);
/* Frees memory from gp__alloc*; NULL is a no-op. */
void gp__free(gp_ctx *ctx, void *ptr);
/* gp__free of each of n pointers: for the structs that own many arrays. */
void gp__free_each(gp_ctx *ctx, void *const *ptrs, size_t n);
/* Copies a string into the context's memory; NULL on failure (reported). */
char *gp__strdup(gp_ctx *ctx, const char *s);
/* The number of threads to use for parallel work (>= 1). */
int gp__threads(const gp_ctx *ctx);
/* Seconds on a monotonic clock, for the timings. */
double gp__seconds(void);

/* ---- images (image.c) ---- */

struct gp_image {
    gp_ctx *ctx;
    int32_t width;
    int32_t height;
    float *rgb; /* width * height * 3 */
    gp_image_info info;
};

/* Rows [y0, y0 + rows) of an image in memory, as a gp_read_rows_fn (image: the gp_image). */
gp_status gp__image_rows(void *image, int32_t y0, int32_t rows, float *rgb);
/* Checks width x height against the context's limits; reports GP_ERR_LIMIT or BAD_INPUT
 * naming `path`. */
gp_status gp__image_check_size(gp_ctx *ctx, const char *path, int64_t width, int64_t height);
/* As gp_image_create, with `path` named in any error. */
gp_status gp__image_new(gp_ctx *ctx, const char *path, int64_t width, int64_t height,
                        gp_image **out);
/* Repairs NaN, +Inf and negative samples, counts them in the info and warns once. */
void gp__image_repair(gp_image *image, const char *path);
/* Raises max[c] to the largest finite sample of channel c among `pixels` RGB pixels. */
void gp__channel_max(const float *p, size_t pixels, float max[3]);
/* True if some sample is +Inf. */
bool gp__has_posinf(const float *p, size_t pixels);
/* Sets NaN and negative samples (and -Inf) to 0 and +Inf to max[c], adding each kind to
 * counts[0] (NaN), counts[1] (+Inf), counts[2] (negative). */
void gp__repair_samples(float *p, size_t pixels, const float max[3], uint64_t counts[3]);
/* The matrix from the RGB space of `chromaticities` (rx ry gx gy bx by wx wy) to linear
 * Rec.709 through XYZ, as OpenEXR's RGBtoXYZ and XYZtoRGB do: no white-point adaptation unless
 * the context's config asks for Bradford's. *apply is false for Rec.709 itself (the pixels are
 * left as they are). Returns BAD_INPUT for degenerate primaries. */
gp_status gp__primaries_matrix(gp_ctx *ctx, const char *path, const float chromaticities[8],
                               bool *apply, double m[3][3]);
/* The matrix from CIE XYZ to linear Rec.709 (D65). */
void gp__xyz_matrix(double m[3][3]);
/* Multiplies `pixels` RGB pixels by m, in double, each result rounded to float. */
void gp__rgb_apply_matrix(float *p, size_t pixels, const double m[3][3]);
/* The 3x3 matrix from the RGB space of `chromaticities` to XYZ; false if degenerate. */
bool gp__rgb_to_xyz_matrix(const float chromaticities[8], double m[3][3]);
/* The 3x3 matrix from linear Rec.709 to the RGB space of `chromaticities` (the writer's
 * inverse of gp__image_convert_primaries without adaptation); false if degenerate. */
bool gp__rec709_to_rgb_matrix(const float chromaticities[8], double m[3][3]);

/* ---- ink maps in memory (inkmap.c) ---- */

/* Rows [y0, y0 + rows) of a gp_inkmap, read (a gp_read_inks_fn) or written (a gp_write_inks_fn). */
gp_status gp__inkmap_get_rows(void *map, int32_t y0, int32_t rows, uint8_t *inks);
gp_status gp__inkmap_put_rows(void *map, int32_t y0, int32_t rows, const uint8_t *inks);

/* ---- readers: sniffing a file's first bytes (the decoders are in decoder.h) ---- */

bool gp__exr_sniff(const uint8_t *data, size_t size);
bool gp__rgbe_sniff(const uint8_t *data, size_t size);
bool gp__pfm_sniff(const uint8_t *data, size_t size);

/* ---- inputs (input.c) ---- */

/* Largest text input (gamut CSV, JSON, press parameters) read from a stream, which has no size
 * of its own to check: a regular file is limited by max_file_bytes. */
#define GP_STREAM_TEXT_MAX (UINT64_C(64) << 20)

/* How much of a stream an image may take, from the bytes read so far (`eof`: there are no
 * more): GP__BOUND_MORE (read more first), GP__BOUND_KNOWN (*total bytes at most, and in dims
 * the width and height the header declares, {0, 0} where it declares none) or GP__BOUND_NONE
 * (not an image we read: stop reading, the decoder will say why). */
typedef enum gp__bound { GP__BOUND_MORE, GP__BOUND_KNOWN, GP__BOUND_NONE } gp__bound;
typedef gp__bound (*gp__bound_fn)(const uint8_t *data, size_t len, bool eof, uint64_t *total,
                                  int64_t dims[2]);

/* Opens `path` ("-": standard input) for reading without ever blocking in open: a FIFO is
 * given config.fifo_wait_ms to have something to read. Refuses directories, sockets and, if
 * `need_seek`, anything but a regular file (GP_ERR_UNSUPPORTED). Records a regular file as an
 * input of the context if config.keep_inputs asks for it. *fd is the caller's to close; *regular
 * and *size describe it. */
gp_status gp__input_open(gp_ctx *ctx, const char *path, bool need_seek, int *fd, bool *regular,
                         uint64_t *size);
/* Reads a whole input into memory: a regular file up to max_file_bytes; a stream (standard
 * input, a FIFO, a device) as far as `bound` allows, or up to `stream_cap` bytes if `bound` is
 * NULL. A NUL follows the *size bytes. *data is owned by the caller (gp__free). */
gp_status gp__input_read(gp_ctx *ctx, const char *path, gp__bound_fn bound, uint64_t stream_cap,
                         uint8_t **data, size_t *size);
/* As gp__input_read for an input gp__input_open has opened (fd is left open). */
gp_status gp__input_read_fd(gp_ctx *ctx, const char *path, int fd, bool regular, uint64_t file_size,
                            gp__bound_fn bound, uint64_t stream_cap, uint8_t **data, size_t *size);
/* Reads a whole text input (gp__input_read without a bound). */
gp_status gp__file_read_all(gp_ctx *ctx, const char *path, uint8_t **data, size_t *size);
/* The input of this context that writing `path` would replace, or NULL. Borrowed. */
const char *gp__input_replaced_by(const gp_ctx *ctx, const char *path);
/* Creates a temporary file from `templ` (mkstemp's XXXXXX) and tells the context's temp
 * callback; -1 with errno on failure. SIGINT, SIGTERM and SIGHUP wait on the calling thread
 * until the callback has been told (so do they in the two below), see gp_temp_fn. */
int gp__temp_create(gp_ctx *ctx, char *templ);
/* Removes a temporary file made by gp__temp_create (or renamed away: only tells). */
void gp__temp_remove(gp_ctx *ctx, const char *path, bool unlink_it);
/* Renames a temporary file into place and, if it was renamed, tells the callback it is gone;
 * 0, or -1 with errno (the temporary is still there and still reported). */
int gp__temp_rename(gp_ctx *ctx, const char *tmp_path, const char *final_path);
/* Holds SIGINT, SIGTERM and SIGHUP on the calling thread (a context with a temp callback
 * only), keeping the old mask in `saved`; true if they were held. gp__signals_deliver ends it
 * (a signal that came meanwhile arrives then), keeping errno. */
bool gp__signals_hold(const gp_ctx *ctx, sigset_t *saved);
void gp__signals_deliver(bool held, const sigset_t *saved);
/* The folder for temporaries that have no target beside them: $TMPDIR or /tmp. Borrowed. */
const char *gp__temp_dir(void);

/* ---- image streams (stream_bound.c) ---- */

/* The bound of gp__input_read for an image: its format's header says how large it can be. */
gp__bound gp__image_stream_bound(const uint8_t *data, size_t len, bool eof, uint64_t *total,
                                 int64_t dims[2]);

/* Sets the context's subject (see gp_ctx_set_subject) for a call, keeping the old one in
 * `saved` (GP_MESSAGE_MAX / 2 bytes) for gp__subject_restore. */
void gp__subject_push(gp_ctx *ctx, const char *path, char *saved);
void gp__subject_restore(gp_ctx *ctx, const char *saved);

/* ---- atomic output (atomic.c) ---- */

/* A file being written under a temporary name beside its final path. */
typedef struct gp__atomic {
    char *final_path; /* NULL for standard output */
    char *tmp_path;   /* the temporary file, in the final path's directory (or the temporary
                         folder for standard output, a device or a FIFO) */
    FILE *fp;         /* open for writing on tmp_path */
    bool stream;      /* final_path is a character device or FIFO: copied into, never renamed */
} gp__atomic;

/* Creates the temporary file for `path` ("-": standard output). Refuses an empty path, a
 * directory, a socket, a block device, an input this context read, and an output it already
 * holds. A symbolic link is followed, so the file it names is replaced and the link kept. */
gp_status gp__atomic_begin(gp_ctx *ctx, const char *path, gp__atomic *out);
/* Closes the temporary file and renames it into place (or copies it to standard output, a
 * device or a FIFO), or, while the context holds outputs, keeps it for gp_ctx_commit_outputs.
 * On failure the temporary file is removed and the final path is untouched. Always releases. */
gp_status gp__atomic_commit(gp_ctx *ctx, gp__atomic *a);
/* Opens a device or FIFO output for writing (NULL: standard output), waiting a while for a
 * FIFO's reader; -1 (reported) on failure. */
int gp__stream_open(gp_ctx *ctx, const char *final_path);
/* Copies a finished temporary file into `fd` (from gp__stream_open), closes it unless it is
 * standard output, and removes the temporary file. */
gp_status gp__stream_fill(gp_ctx *ctx, const char *tmp_path, const char *final_path, int fd);
/* Renames a finished temporary file onto its target; removes it if that fails. */
gp_status gp__output_rename(gp_ctx *ctx, const char *tmp_path, const char *final_path);
/* Closes and removes the temporary file. Safe on a zeroed or released gp__atomic. */
void gp__atomic_abort(gp_ctx *ctx, gp__atomic *a);
/* The temporary of the output this context holds for `path` ("-": standard output), or NULL
 * if it holds none. Borrowed. */
const char *gp__held_temp(const gp_ctx *ctx, const char *path);
/* The folders the renames of a commit write into, each locked (flock) for the commit. */
typedef struct gp__commit_locks {
    int fd[16];
    size_t count;
} gp__commit_locks;
/* Locks the folder of every held output that is renamed into place, in one order (device,
 * inode) for every process, so that two runs writing the same outputs commit one after the
 * other, never interleaved. Best effort: a folder that cannot be opened or locked (a file
 * system without flock) is left unlocked, and past 16 folders the rest are. */
void gp__commit_lock(const gp_ctx *ctx, gp__commit_locks *locks);
void gp__commit_unlock(gp__commit_locks *locks);

/* ---- writers, row by row: each begins on the atomic writer's temporary (an open FILE or, for
 * the libraries that write by path, its name), takes rows top to bottom, and is finished (which
 * frees it) or destroyed (which leaves the temporary for the caller to remove); `path` names the
 * output in messages and is borrowed until then ---- */

/* OpenEXR (fmt_exr_write.c): RGB, ZIP, half or float; `chromaticities` NULL for Rec.709, else
 * the RGB space the pixels are written in. Rows are linear Rec.709, scaled by `scale`. */
typedef struct gp__exr_out gp__exr_out;
gp_status gp__exr_out_begin(gp_ctx *ctx, const char *path, const char *tmp_path, int32_t width,
                            int32_t height, double scale, int half, const float *chromaticities,
                            gp__exr_out **out);
gp_status gp__exr_out_rows(gp__exr_out *x, int32_t rows, const float *rgb);
gp_status gp__exr_out_finish(gp__exr_out *x);
void gp__exr_out_destroy(gp__exr_out *x);

/* Radiance RGBE (fmt_rgbe.c), run-length encoded where the width allows. */
typedef struct gp__rgbe_out gp__rgbe_out;
gp_status gp__rgbe_out_begin(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height,
                             double scale, gp__rgbe_out **out);
gp_status gp__rgbe_out_rows(gp__rgbe_out *r, int32_t rows, const float *rgb);
void gp__rgbe_out_destroy(gp__rgbe_out *r);

/* PFM (fmt_pfm.c): rows are stored bottom to top, so each is written at its offset: `fp` must
 * seek (the atomic temporary always does). */
typedef struct gp__pfm_out gp__pfm_out;
gp_status gp__pfm_out_begin(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height,
                            double scale, gp__pfm_out **out);
gp_status gp__pfm_out_rows(gp__pfm_out *p, int32_t rows, const float *rgb);
void gp__pfm_out_destroy(gp__pfm_out *p);

/* PNG (fmt_png.c): 8- or 16-bit samples (native byte order), 3 or 4 per pixel, sRGB chunk. */
typedef struct gp__png_out gp__png_out;
gp_status gp__png_out_begin(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height,
                            int samples, int bits, gp__png_out **out);
/* Before the first row: libpng's filters (PNG_FILTER_* bits) and zlib level for this file,
 * instead of libpng's defaults (every filter tried on each row, level 6). */
void gp__png_out_set_filter(gp__png_out *p, int filter, int level);
gp_status gp__png_out_rows(gp__png_out *p, int32_t rows, const void *pixels);
gp_status gp__png_out_finish(gp__png_out *p);
void gp__png_out_destroy(gp__png_out *p);
/* A whole image through the row writer. */
gp_status gp__png_write(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height,
                        int samples, int bits, const void *pixels);

/* Samples for TIFF: 8 or 16 bits, `samples` 3 or 4 (the 4th an extra, unassociated sample). */
typedef struct gp__tiff_layout {
    int32_t width;
    int32_t height;
    int samples;
    int bits;
    int lzw; /* 0: Deflate, 1: LZW */
} gp__tiff_layout;
/* TIFF (fmt_tiff.c), written by path to `tmp_path`: strips of about 64 KiB, predictor 2. */
typedef struct gp__tiff_out gp__tiff_out;
gp_status gp__tiff_out_begin(gp_ctx *ctx, const char *path, const char *tmp_path,
                             const gp__tiff_layout *layout, gp__tiff_out **out);
gp_status gp__tiff_out_rows(gp__tiff_out *t, int32_t rows, const void *pixels);
gp_status gp__tiff_out_finish(gp__tiff_out *t);
void gp__tiff_out_destroy(gp__tiff_out *t);
/* A whole image through the row writer. */
gp_status gp__tiff_write(gp_ctx *ctx, const char *path, const char *tmp_path,
                         const gp__tiff_layout *layout, const void *pixels);

/* An 8- or 16-bit, 3- or 4-sample contiguous TIFF read row by row (fmt_tiff.c). A `file_size`
 * other than 0 is checked against every strip, so a truncated file fails at once. */
typedef struct gp__tiff_in gp__tiff_in;
gp_status gp__tiff_in_open(gp_ctx *ctx, const char *path, uint64_t file_size, gp__tiff_in **out,
                           gp__tiff_layout *layout);
/* Row y as the file stores it (native 16-bit samples). Borrowed until the next call. */
gp_status gp__tiff_in_row(gp__tiff_in *t, int32_t y, const void **row);
void gp__tiff_in_close(gp__tiff_in *t);
/* Reads a whole TIFF as 16-bit samples (8-bit values are scaled by 257). *pixels is owned by
 * the caller (gp__free). */
gp_status gp__tiff_read(gp_ctx *ctx, const char *path, gp__tiff_layout *layout, uint16_t **pixels);

/* Encodes linear float RGB (3 per pixel) as sRGB 8- or 16-bit samples after `scale`. */
void gp__encode_srgb(const float *rgb, size_t pixels, double scale, int bits, void *out);

/* ---- Ward BRDF integrals (ward.c) ---- */

/* The specular lobe of the isotropic Ward BRDF without rho_s, for unit l and v about the
 * normal (0, 0, 1): exp(-tan^2(th)/a^2) / (4 pi a^2 sqrt(cos(ti) cos(to))); 0 below. */
double gp__ward_lobe(double alpha, const double l[3], const double v[3]);
/* One importance sample of the lobe from (u1, u2) in (0, 1]: sets l and the weight
 * lobe * cos(theta_l) / pdf(l); false (weight 0) if l falls below the surface. */
bool gp__ward_sample(double alpha, const double v[3], double u1, double u2, double l[3],
                     double *weight);
/* The directional-hemispherical albedo of the lobe (rho_s = 1) seen from v: the integral of
 * lobe * cos(theta_l) over the hemisphere, by n x n stratified importance samples. */
double gp__ward_lobe_albedo(double alpha, const double v[3], int n);

/* ---- JSON (report.c) ---- */

/* Writes `s` (NULL: "") as a JSON string, quoted and escaped. */
void gp__json_string(FILE *fp, const char *s);

/* ---- gamut (gamut.c) ---- */

/* The gamut's white: the sample with the highest level of every ink, that is the most white ink
 * and no colour ink (r = g = b at their top: C = M = Y = 0). Levels rise, so it is the last. */
size_t gp__gamut_white_sample(const gp_gamut *gamut);

/* ---- gamut CSV (gamut_csv.c) ---- */

/* Parses a gamut CSV held in memory (borrowed for the call); `path` names it in messages.
 * What gp_gamut_load does after reading the file; the fuzz target's entry point. */
gp_status gp__gamut_parse(gp_ctx *ctx, const char *path, const uint8_t *data, size_t size,
                          gp_gamut **out);

/* ---- light probes (probe.c) ---- */

/* A lat-long light probe, scaled, with its brightest pixels kept apart: they are summed
 * exactly, the rest is importance-sampled through the Ward lobe (docs: viewing in
 * include/glossprint/viewing.h). World frame: z is the probe's zenith (the print's normal
 * before it turns), x the viewer's side. */
typedef struct gp__probe {
    gp_ctx *ctx;
    int32_t width, height;
    float *rgb;         /* width * height * 3 radiance, after the scale */
    uint8_t *is_bright; /* width * height: 1 where the pixel is in `bright` */
    float *bright;      /* bright_count * 6: world direction, radiance * solid angle */
    size_t bright_count;
    double rotate;       /* azimuth offset, radians */
    double rotate_turns; /* the same in turns */
    double *row_cos;     /* height + 1: cos of each row's upper edge's polar angle */
} gp__probe;

/* Reads a probe (any format of gp_image_read, 2:1), rotates it by rotate_deg in azimuth and
 * scales it so that its mean luminance over the sphere is 1, times scale[ch]. */
gp_status gp__probe_load(gp_ctx *ctx, const char *path, double rotate_deg, const double scale[3],
                         gp__probe **out);
gp_status gp__probe_copy(gp_ctx *ctx, const gp__probe *src, gp__probe **out);
void gp__probe_destroy(gp__probe *probe);
/* The radiance seen along a world direction (unit), nearest pixel. */
void gp__probe_lookup(const gp__probe *probe, const double dir[3], float rgb[3]);
/* For each of `count` print tilts (radians; the print's normal is (sin t, 0, cos t) in the
 * world), the cosine-weighted integral of the probe over the print's hemisphere. */
gp_status gp__probe_diffuse(const gp__probe *probe, const double *tilt, int count,
                            double (*out)[3]);
/* The integral of lobe(alpha; l, v) cos(theta_l) L(l) over the print's hemisphere, v in the
 * print's frame, the print tilted by `tilt` radians: S(alpha, t) of docs/design.md, "Rendering". */
void gp__probe_specular(const gp__probe *probe, double alpha, const double v[3], double tilt,
                        double out[3]);

/* ---- viewing (viewing.c) ---- */

/* The viewing's probe (NULL if none). Borrowed. */
const gp__probe *gp__viewing_probe(const gp_viewing *viewing);
/* How far the print has turned in frame t (radians; 0 in the light scenario). */
double gp__viewing_tilt(const gp_viewing *viewing, int t);

/* ---- a bounds-checked byte reader over a file in memory (fmt_rgbe.c, fmt_pfm.c) ---- */

/* A parser's cursor: it asks for N bytes before fetching them, so no header can make it read
 * past the end of the buffer (docs/style.md, item 12). */
typedef struct gp__reader {
    const uint8_t *data;
    size_t size;
    size_t pos;
} gp__reader;

/* The number of bytes left. */
static inline size_t
gp__reader_left(const gp__reader *r)
{
    return r->size - r->pos;
}

/* Borrows the next n bytes and moves past them; NULL (and no move) if fewer are left. */
static inline const uint8_t *
gp__reader_take(gp__reader *r, size_t n)
{
    if (r->size - r->pos < n)
        return NULL;
    const uint8_t *p = r->data + r->pos;
    r->pos += n;
    return p;
}

#endif /* GP_INTERNAL_H */
