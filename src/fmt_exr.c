/* SPDX-License-Identifier: MIT */
/*
 * OpenEXR through the library's C core (openexr.h): reading a whole file held in memory
 * (scanline and tiled parts, half/float/uint channels, every compression, RGB, luminance/chroma
 * and luminance-only pixels, the chromaticities attribute, the first RGB part or default view
 * of multi-part and multi-view files, the top level of mip- and rip-maps) and writing RGB
 * half or float with ZIP compression (fmt_exr_write.c).
 *
 * The library is never trusted with more than it needs: the chunk table is read and checked
 * against the file's size before the image is allocated, every chunk's geometry is checked
 * before pixels are decoded into our buffers, and the library's own messages go to our context
 * (its default handler prints to stderr).
 */
#include "internal.h"
#include "exr_source.h"

#include <openexr.h>
/* OpenEXR's C interface to its C++ RGBA reader: the only decoder of DWAA/DWAB in 3.1. */
#include <ImfCRgbaFile.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Every chunk needs an 8-byte entry in the offset table and at least an 8-byte header. */
#define MIN_CHUNK_BYTES 16
/*
 * The largest believable ratio of decoded to stored bytes. zlib stops near 1032:1; RLE, PIZ's
 * run codes, B44A's flat blocks and DWA's end-of-block codes are all below it, so four times
 * zlib's bound only refuses headers that promise far more pixels than the file can hold.
 */
#define MAX_EXPANSION 4096
/* Decoded bytes always allowed, whatever the file size (a small constant-colour image). */
#define EXPANSION_SLACK ((uint64_t)1 << 24)
/* Tile sides the library accepts; real files use 16 to 1024. */
#define MAX_TILE_SIDE 65536

/* Which channels of which part are read, and how. */
typedef enum pixel_model { MODEL_RGB, MODEL_YC, MODEL_Y } pixel_model;

typedef struct exr_selection {
    int part;
    pixel_model model;
    int index[3];   /* channel indices: R, G, B or Y, RY, BY (-1: absent) */
    char layer[64]; /* the prefix before ".R" etc., "" for none */
} exr_selection;

/* The decoded geometry and the pointers each chunk is decoded into. */
typedef struct exr_target {
    int32_t min_x, min_y;
    int64_t width, height;
    int tiled;
    int32_t tile_w, tile_h;
    int32_t lines_per_chunk;
    float *rgb;         /* the image: R, G, B interleaved (Y goes into R) */
    float *plane[2];    /* RY and BY samples, planar, for MODEL_YC */
    int32_t plane_w[2]; /* samples per row of each plane */
    int32_t xs[2], ys[2];
} exr_target;

/* ---- library callbacks ---- */

void
gp__exr_on_error(exr_const_context_t e, exr_result_t code, const char *msg)
{
    void *user = NULL;
    if (!e || exr_get_user_data(e, &user) != EXR_ERR_SUCCESS || !user)
        return;
    gp__exr_source *s = user;
    /* Chunks are decoded on several threads, and any of them may report. */
#pragma omp critical(gp_exr_error)
    {
        if (!s->has_error) {
            snprintf(s->error, sizeof s->error, "%s",
                     msg ? msg : exr_get_default_error_message(code));
            /* The library quotes names from the file; a damaged one holds any bytes. */
            for (char *c = s->error; *c; c++)
                if ((unsigned char)*c < 0x20 || (unsigned char)*c >= 0x7f)
                    *c = '?';
            s->has_error = 1;
        }
    }
}

static int64_t
on_read(exr_const_context_t e, void *user, void *buffer, uint64_t sz, uint64_t offset,
        exr_stream_error_func_ptr_t error_cb)
{
    (void)e;
    (void)error_cb;
    const gp__exr_source *s = user;
    if (offset >= s->size)
        return 0;
    uint64_t n = (uint64_t)s->size - offset;
    if (n > sz)
        n = sz;
    memcpy(buffer, s->data + offset, (size_t)n);
    return (int64_t)n;
}

static int64_t
on_size(exr_const_context_t e, void *user)
{
    (void)e;
    return (int64_t)((const gp__exr_source *)user)->size;
}

/* ---- messages ---- */

static gp_status
map_result(exr_result_t rv)
{
    switch (rv) {
    case EXR_ERR_OUT_OF_MEMORY:
        return GP_ERR_NOMEM;
    case EXR_ERR_FEATURE_NOT_IMPLEMENTED:
        return GP_ERR_UNSUPPORTED;
    /* Writing (a full disk, a missing folder): the file system failed, not the input. Reading
     * is from memory, where a short read is a truncated file and stays BAD_INPUT. */
    case EXR_ERR_FILE_ACCESS:
    case EXR_ERR_WRITE_IO:
        return GP_ERR_IO;
    default:
        return GP_ERR_BAD_INPUT;
    }
}

gp_status
gp__exr_fail(gp_ctx *ctx, const char *path, gp__exr_source *s, exr_result_t rv, const char *doing)
{
    const char *why = s->has_error ? s->error : exr_get_default_error_message(rv);
    return gp__fail(ctx, map_result(rv), path, "%s: %s (%s)", doing, why,
                    exr_get_error_code_as_string(rv));
}

static void
note_append(gp_image_info *info, const char *text)
{
    size_t len = strlen(info->note);
    snprintf(info->note + len, sizeof info->note - len, "%s%s", len ? "; " : "", text);
}

static const char *
compression_name(exr_compression_t c)
{
    static const char *const names[] = {"none",  "rle", "zips", "zip",  "piz",
                                        "pxr24", "b44", "b44a", "dwaa", "dwab"};
    return (unsigned)c < sizeof names / sizeof names[0] ? names[c] : "unknown";
}

static const char *
pixel_type_name(exr_pixel_type_t t)
{
    switch (t) {
    case EXR_PIXEL_UINT:
        return "uint";
    case EXR_PIXEL_HALF:
        return "half";
    case EXR_PIXEL_FLOAT:
        return "float";
    default:
        return "unknown";
    }
}

/* ---- choosing the part and channels ---- */

static int
find_channel(const exr_attr_chlist_t *ch, const char *layer, const char *name)
{
    char full[160];
    if (layer[0])
        snprintf(full, sizeof full, "%s.%s", layer, name);
    else
        snprintf(full, sizeof full, "%s", name);
    for (int i = 0; i < ch->num_channels; i++)
        if (ch->entries[i].name.str && strcmp(ch->entries[i].name.str, full) == 0)
            return i;
    return -1;
}

/* Looks for R,G,B or Y[,RY,BY] under `layer`; true if found. */
static bool
select_in_layer(const exr_attr_chlist_t *ch, const char *layer, exr_selection *sel)
{
    int r = find_channel(ch, layer, "R"), g = find_channel(ch, layer, "G"),
        b = find_channel(ch, layer, "B");
    if (r >= 0 && g >= 0 && b >= 0) {
        sel->model = MODEL_RGB;
        sel->index[0] = r;
        sel->index[1] = g;
        sel->index[2] = b;
    } else {
        int y = find_channel(ch, layer, "Y");
        if (y < 0 && (r >= 0 || g >= 0 || b >= 0)) {
            /* Some of R, G, B: the missing ones read as 0, as OpenEXR's RGBA interface does. */
            sel->model = MODEL_RGB;
            sel->index[0] = r;
            sel->index[1] = g;
            sel->index[2] = b;
            snprintf(sel->layer, sizeof sel->layer, "%s", layer);
            return true;
        }
        if (y < 0)
            return false;
        int ry = find_channel(ch, layer, "RY"), by = find_channel(ch, layer, "BY");
        sel->model = ry >= 0 && by >= 0 ? MODEL_YC : MODEL_Y;
        sel->index[0] = y;
        sel->index[1] = sel->model == MODEL_YC ? ry : -1;
        sel->index[2] = sel->model == MODEL_YC ? by : -1;
    }
    snprintf(sel->layer, sizeof sel->layer, "%s", layer);
    return true;
}

/*
 * Chooses the channels of one part: unprefixed R,G,B (or Y), which is also the default view
 * of a multi-view part (OpenEXR's MultiView convention gives the default view's channels no
 * view prefix); else the default view's prefix; else the first layer, in file order, that has
 * them.
 */
static bool
select_channels(exr_context_t e, int part, const exr_attr_chlist_t *ch, exr_selection *sel,
                char *view, size_t view_size)
{
    view[0] = '\0';
    int32_t nviews = 0;
    const char *views[16];
    if (exr_attr_get_string_vector(e, part, "multiView", &nviews, NULL) == EXR_ERR_SUCCESS &&
        nviews > 0 && nviews <= 16 &&
        exr_attr_get_string_vector(e, part, "multiView", &nviews, views) == EXR_ERR_SUCCESS &&
        views[0])
        snprintf(view, view_size, "%s", views[0]);
    if (select_in_layer(ch, "", sel))
        return true;
    if (view[0] && strlen(view) < sizeof sel->layer && select_in_layer(ch, view, sel))
        return true;
    for (int i = 0; i < ch->num_channels; i++) {
        const char *name = ch->entries[i].name.str;
        const char *dot = name ? strrchr(name, '.') : NULL;
        if (!dot || dot == name || (size_t)(dot - name) >= sizeof sel->layer)
            continue;
        char layer[64];
        memcpy(layer, name, (size_t)(dot - name));
        layer[dot - name] = '\0';
        if (select_in_layer(ch, layer, sel))
            return true;
    }
    return false;
}

static void
list_channels(const exr_attr_chlist_t *ch, char *out, size_t size)
{
    out[0] = '\0';
    size_t len = 0;
    for (int i = 0; i < ch->num_channels && len + 1 < size; i++) {
        snprintf(out + len, size - len, "%s%s", i ? "," : "",
                 ch->entries[i].name.str ? ch->entries[i].name.str : "?");
        len = strlen(out);
    }
}

/* ---- decoding DWAA/DWAB ---- */

/* Half to float, exactly (every half is a float). */
static float
half_to_float(uint16_t h)
{
    uint32_t sign = (uint32_t)(h >> 15) << 31, exp = (h >> 10) & 0x1f, man = h & 0x3ffu;
    uint32_t bits;
    if (exp == 0x1f) {
        bits = sign | 0x7f800000u | (man << 13);
    } else if (exp != 0) {
        bits = sign | ((exp + 112) << 23) | (man << 13);
    } else if (man == 0) {
        bits = sign;
    } else {
        /* Subnormal: normalize the mantissa. */
        int e = -1;
        do {
            e++;
            man <<= 1;
        } while (!(man & 0x400u));
        bits = sign | ((uint32_t)(112 - e) << 23) | ((man & 0x3ffu) << 13);
    }
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

/*
 * OpenEXR 3.1's C core has no DWA decoder ("DWA/B decompression not yet implemented in C"), so
 * DWA parts go through the C++ library's RGBA interface. That interface opens files by name
 * only, so the bytes go to a private temporary file, unlinked as soon as it is open. It also
 * returns half values and converts luminance/chroma and luminance-only pixels to RGB itself
 * (with the file's chromaticities), which is why only unlayered part-0 channels qualify: the
 * core has already checked the header and the chunk table, and chosen the same channels.
 */
/* The C++ library's error text as a status: running out of memory is a resource failure (exit
 * 3), anything else a bad file. */
static gp_status
imf_status(const char *message)
{
    return strstr(message, "bad_alloc") || strstr(message, "allocate memory") ? GP_ERR_NOMEM
                                                                              : GP_ERR_BAD_INPUT;
}

/* OpenEXR 3.1.5's DWA decoder crashes (SIGSEGV in ScanLineInputFile::readPixels) instead of
 * throwing when an allocation fails near an address-space limit (measured under ulimit -v
 * 38-41 MB for a 1024x512 image). So room for its buffers is asked for first: if a block of
 * several decoded chunks cannot be had now, it is reported as out of memory instead. */
static bool
dwa_headroom(int64_t width)
{
    size_t chunk = (size_t)(width > 0 ? width : 1) * 256 * 4 * sizeof(float);
    size_t want = 2 * chunk + ((size_t)4 << 20);
    void *probe = malloc(want);
    free(probe);
    return probe != NULL;
}

static gp_status
decode_rgba_interface(gp_ctx *ctx, const char *path, gp__exr_source *s, const exr_target *t)
{
    /* The C++ reader trusts headers more than the core does: a fuzzed header that the core
     * tolerated made it allocate 1.7 GB for a 600-byte file. Only strictly valid headers go. */
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = gp__exr_on_error;
    init.user_data = s;
    init.read_fn = on_read;
    init.size_fn = on_size;
    init.max_image_width = ctx->config.max_width;
    init.max_image_height = ctx->config.max_height;
    init.flags = EXR_CONTEXT_FLAG_STRICT_HEADER;
    exr_context_t strict = NULL;
    s->has_error = 0;
    exr_result_t rv = exr_start_read(&strict, path, &init);
    if (strict)
        exr_finish(&strict);
    if (rv != EXR_ERR_SUCCESS)
        return gp__exr_fail(ctx, path, s, rv, "header not strictly valid, as DWA decoding needs");
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s/glossprint-exr-XXXXXX", gp__temp_dir());
    int fd = gp__temp_create(ctx, tmp);
    if (fd < 0)
        return gp__fail(ctx, GP_ERR_IO, path, "cannot create a temporary file for DWA decoding: %s",
                        strerror(errno));
    size_t done = 0;
    while (done < s->size) {
        ssize_t n = write(fd, s->data + done, s->size - done);
        if (n <= 0)
            break;
        done += (size_t)n;
    }
    bool written = done == s->size && close(fd) == 0;
    if (done != s->size)
        close(fd);
    if (written && !dwa_headroom(t->width)) {
        gp__temp_remove(ctx, tmp, true);
        return gp__fail(ctx, GP_ERR_NOMEM, path,
                        "out of memory: no room for the OpenEXR library's DWA decoder");
    }
    ImfInputFile *in = written ? ImfOpenInputFile(tmp) : NULL;
    gp__temp_remove(ctx, tmp, true);
    if (!written)
        return gp__fail(ctx, GP_ERR_IO, path, "cannot write a temporary file for DWA decoding");
    if (!in)
        return gp__fail(ctx, imf_status(ImfErrorMessage()), path, "OpenEXR (DWA): %s",
                        ImfErrorMessage());
    size_t n = (size_t)t->width * (size_t)t->height;
    ImfRgba *px = gp__alloc_array(ctx, n, sizeof *px);
    if (!px) {
        ImfCloseInputFile(in);
        return ctx->last_status;
    }
    /* The frame buffer is addressed in data-window coordinates. */
    ptrdiff_t origin = (ptrdiff_t)t->min_x + (ptrdiff_t)t->min_y * (ptrdiff_t)t->width;
    int ok = ImfInputSetFrameBuffer(in, px - origin, 1, (size_t)t->width) &&
             ImfInputReadPixels(in, t->min_y, (int)(t->min_y + t->height - 1));
    gp_status st = GP_OK;
    if (!ok)
        st = gp__fail(ctx, imf_status(ImfErrorMessage()), path, "OpenEXR (DWA): %s",
                      ImfErrorMessage());
    ImfCloseInputFile(in);
    if (st == GP_OK) {
        uint16_t h[4];
#pragma omp parallel for schedule(static) private(h) num_threads(gp__threads(ctx))
        for (size_t i = 0; i < n; i++) {
            memcpy(h, &px[i], sizeof h);
            for (int c = 0; c < 3; c++)
                t->rgb[i * 3 + (size_t)c] = half_to_float(h[c]);
        }
    }
    gp__free(ctx, px);
    return st;
}

/* ---- decoding through the core ---- */

static int
thread_index(void)
{
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}

/* Points the pipeline's channels at where this chunk's pixels go; all others are skipped. */
static void
point_channels(exr_decode_pipeline_t *d, const exr_selection *sel, const exr_target *t,
               const exr_chunk_info_t *ci, int64_t x0, int64_t y0, float *scratch)
{
    /* Channels we do not want still get somewhere to go: OpenEXR 3.1.5 writes subsampled
     * channels through a NULL pointer instead of skipping them (found by fuzz_exr). */
    for (int c = 0; c < d->channel_count; c++) {
        exr_coding_channel_info_t *o = &d->channels[c];
        o->user_bytes_per_element = 4;
        o->user_data_type = EXR_PIXEL_FLOAT;
        o->user_pixel_stride = 4;
        o->user_line_stride = ci->width * 4;
        o->decode_to_ptr = (uint8_t *)scratch;
    }
    const size_t row = (size_t)t->width * 3 * sizeof(float);
    for (int k = 0; k < 3; k++) {
        int idx = sel->index[k];
        if (idx < 0 || idx >= d->channel_count)
            continue;
        exr_coding_channel_info_t *c = &d->channels[idx];
        c->user_bytes_per_element = 4;
        c->user_data_type = EXR_PIXEL_FLOAT;
        if (sel->model == MODEL_YC && k > 0) {
            /* A subsampled plane: sample rows are those with y % ys == 0 (OpenEXR's rule),
             * and the library advances one plane row per sampled line of the chunk. */
            int p = k - 1;
            int64_t first = ((int64_t)ci->start_y - t->min_y + t->ys[p] - 1) / t->ys[p];
            c->user_pixel_stride = 4;
            c->user_line_stride = t->plane_w[p] * 4;
            c->decode_to_ptr = (uint8_t *)(t->plane[p] + (size_t)first * (size_t)t->plane_w[p]);
        } else {
            c->user_pixel_stride = 3 * (int32_t)sizeof(float);
            c->user_line_stride = (int32_t)row;
            c->decode_to_ptr =
                (uint8_t *)(t->rgb + ((size_t)y0 * (size_t)t->width + (size_t)x0) * 3 +
                            (sel->model == MODEL_RGB ? (size_t)k : 0));
        }
    }
}

/* Where a chunk's pixels go in the image, checked against the image: a damaged table or a
 * library bug must not send the decoder outside our buffers. */
static bool
chunk_origin(const exr_target *t, const exr_chunk_info_t *ci, int64_t *x0, int64_t *y0)
{
    if (t->tiled) {
        *x0 = (int64_t)ci->start_x * t->tile_w;
        *y0 = (int64_t)ci->start_y * t->tile_h;
    } else {
        *x0 = 0;
        *y0 = (int64_t)ci->start_y - t->min_y;
        if (ci->width != t->width)
            return false;
    }
    return ci->width > 0 && ci->height > 0 && *x0 >= 0 && *y0 >= 0 && *x0 + ci->width <= t->width &&
           *y0 + ci->height <= t->height;
}

/* Reads the info of every chunk of level 0, so that the table is read (once, on this thread)
 * and checked before anything is allocated for the pixels. */
static gp_status
read_chunk_infos(gp_ctx *ctx, const char *path, exr_context_t e, gp__exr_source *s, int part,
                 const exr_target *t, exr_chunk_info_t *infos, int64_t count)
{
    int64_t tiles_x = t->tiled ? (t->width + t->tile_w - 1) / t->tile_w : 1;
    for (int64_t i = 0; i < count; i++) {
        exr_result_t rv;
        if (t->tiled)
            rv = exr_read_tile_chunk_info(e, part, (int)(i % tiles_x), (int)(i / tiles_x), 0, 0,
                                          &infos[i]);
        else
            rv = exr_read_scanline_chunk_info(
                e, part, (int)(t->min_y + i * (int64_t)t->lines_per_chunk), &infos[i]);
        if (rv != EXR_ERR_SUCCESS) {
            char doing[64];
            snprintf(doing, sizeof doing, "chunk %lld of %lld", (long long)i, (long long)count);
            return gp__exr_fail(ctx, path, s, rv, doing);
        }
        int64_t x0, y0;
        if (!chunk_origin(t, &infos[i], &x0, &y0))
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "chunk %lld (%dx%d at %d,%d) lies outside the %lldx%lld data window",
                            (long long)i, (int)infos[i].width, (int)infos[i].height,
                            (int)infos[i].start_x, (int)infos[i].start_y, (long long)t->width,
                            (long long)t->height);
        if (infos[i].packed_size > s->size)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "chunk %lld claims %llu bytes, more than the file's %zu", (long long)i,
                            (unsigned long long)infos[i].packed_size, s->size);
    }
    return GP_OK;
}

/* Decodes every chunk, in parallel, each thread with its own pipeline. */
static gp_status
decode_chunks(gp_ctx *ctx, const char *path, exr_context_t e, gp__exr_source *s,
              const exr_selection *sel, const exr_target *t, const exr_chunk_info_t *infos,
              int64_t count)
{
    int64_t failed_chunk = -1;
    exr_result_t failed_rv = EXR_ERR_SUCCESS;
    int part = sel->part;
    /* Scratch for the channels we skip, one chunk's worth per thread, allocated here because
     * the context's allocator need not be thread-safe. */
    size_t scratch_floats = 1;
    for (int64_t i = 0; i < count; i++) {
        size_t n = (size_t)infos[i].width * (size_t)infos[i].height;
        if (n > scratch_floats)
            scratch_floats = n;
    }
    int threads = gp__threads(ctx);
    float *scratch = gp__alloc_array(ctx, (size_t)threads, scratch_floats * sizeof(float));
    if (!scratch)
        return ctx->last_status;
#pragma omp parallel num_threads(threads)
    {
        exr_decode_pipeline_t d = EXR_DECODE_PIPELINE_INITIALIZER;
        int ready = 0;
#pragma omp for schedule(dynamic, 1)
        for (int64_t i = 0; i < count; i++) {
            int64_t stop;
#pragma omp atomic read
            stop = failed_chunk;
            if (stop >= 0)
                continue;
            const exr_chunk_info_t *ci = &infos[i];
            int64_t x0, y0;
            chunk_origin(t, ci, &x0, &y0);
            exr_result_t rv = ready ? exr_decoding_update(e, part, ci, &d)
                                    : exr_decoding_initialize(e, part, ci, &d);
            if (rv == EXR_ERR_SUCCESS) {
                ready = 1;
                point_channels(&d, sel, t, ci, x0, y0,
                               scratch + (size_t)thread_index() * scratch_floats);
                rv = exr_decoding_choose_default_routines(e, part, &d);
            }
            if (rv == EXR_ERR_SUCCESS)
                rv = exr_decoding_run(e, part, &d);
            if (rv != EXR_ERR_SUCCESS) {
#pragma omp critical(gp_exr_fail)
                if (failed_chunk < 0) {
                    failed_rv = rv;
#pragma omp atomic write
                    failed_chunk = i;
                }
            }
        }
        exr_decoding_destroy(e, &d);
    }
    gp__free(ctx, scratch);
    if (failed_chunk >= 0) {
        char doing[80];
        snprintf(doing, sizeof doing, "cannot decode chunk %lld of %lld", (long long)failed_chunk,
                 (long long)count);
        return gp__exr_fail(ctx, path, s, failed_rv, doing);
    }
    return GP_OK;
}

/* The luminance weights of the file's primaries: row Y of their RGB-to-XYZ matrix. */
static void
luminance_weights(const float chroma[8], double w[3])
{
    double m[3][3];
    if (!gp__rgb_to_xyz_matrix(chroma, m)) {
        w[0] = 0.2126;
        w[1] = 0.7152;
        w[2] = 0.0722;
        return;
    }
    double sum = m[1][0] + m[1][1] + m[1][2];
    for (int k = 0; k < 3; k++)
        w[k] = m[1][k] / sum;
}

/* Linear interpolation of a sampled plane at pixel (x, y) of the data window. */
static double
plane_sample(const exr_target *t, int p, int64_t x, int64_t y)
{
    int32_t pw = t->plane_w[p];
    int64_t ph = (t->height - 1) / t->ys[p] + 1, pwn = (t->width - 1) / t->xs[p] + 1;
    double fx = (double)x / t->xs[p], fy = (double)y / t->ys[p];
    int64_t ix = (int64_t)fx, iy = (int64_t)fy;
    double tx = fx - (double)ix, ty = fy - (double)iy;
    int64_t ix1 = ix + 1 < pwn ? ix + 1 : ix, iy1 = iy + 1 < ph ? iy + 1 : iy;
    const float *r0 = t->plane[p] + (size_t)iy * (size_t)pw;
    const float *r1 = t->plane[p] + (size_t)iy1 * (size_t)pw;
    double top = r0[ix] * (1 - tx) + r0[ix1] * tx;
    double bot = r1[ix] * (1 - tx) + r1[ix1] * tx;
    return top * (1 - ty) + bot * ty;
}

/*
 * Luminance/chroma to RGB, as OpenEXR's RgbaYca does: RY = (R - Y) / Y, BY = (B - Y) / Y, so
 * R = (RY + 1) Y, B = (BY + 1) Y, and G follows from Y = wr R + wg G + wb B. The chroma planes
 * are subsampled; they are interpolated linearly between samples (OpenEXR uses a longer
 * filter; the difference is far below what a print shows).
 */
static void
yc_to_rgb(gp_ctx *ctx, const exr_target *t, const float chroma[8])
{
    double w[3];
    luminance_weights(chroma, w);
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int64_t y = 0; y < t->height; y++) {
        float *row = t->rgb + (size_t)y * (size_t)t->width * 3;
        for (int64_t x = 0; x < t->width; x++) {
            double lum = row[x * 3];
            double ry = plane_sample(t, 0, x, y), by = plane_sample(t, 1, x, y);
            double r = (ry + 1) * lum, b = (by + 1) * lum;
            double g = (lum - r * w[0] - b * w[2]) / w[1];
            row[x * 3] = (float)r;
            row[x * 3 + 1] = (float)g;
            row[x * 3 + 2] = (float)b;
        }
    }
}

static void
grey_to_rgb(const exr_target *t)
{
    size_t n = (size_t)t->width * (size_t)t->height;
    for (size_t i = 0; i < n; i++)
        t->rgb[i * 3 + 1] = t->rgb[i * 3 + 2] = t->rgb[i * 3];
}

/* Checks the sampling of the selected channels and sizes the chroma planes. */
static gp_status
check_sampling(gp_ctx *ctx, const char *path, const exr_attr_chlist_t *ch, const exr_selection *sel,
               exr_target *t)
{
    for (int k = 0; k < 3; k++) {
        int idx = sel->index[k];
        if (idx < 0)
            continue;
        const exr_attr_chlist_entry_t *c = &ch->entries[idx];
        bool chroma = sel->model == MODEL_YC && k > 0;
        if (!chroma && (c->x_sampling != 1 || c->y_sampling != 1))
            return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                            "channel %s is subsampled %dx%d (only RY and BY may be)", c->name.str,
                            (int)c->x_sampling, (int)c->y_sampling);
        if (!chroma)
            continue;
        int32_t xs = c->x_sampling, ys = c->y_sampling;
        /* The decoder's row arithmetic assumes chunks start on sampled lines. */
        if (xs < 1 || ys < 1 || xs > 64 || ys > 64 || t->tiled || t->min_x % xs != 0 ||
            t->min_y % ys != 0 || (t->lines_per_chunk > 1 && t->lines_per_chunk % ys != 0))
            return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                            "channel %s: sampling %dx%d with a data window at %d,%d and %d lines "
                            "per chunk is not supported",
                            c->name.str, (int)xs, (int)ys, (int)t->min_x, (int)t->min_y,
                            (int)t->lines_per_chunk);
        t->xs[k - 1] = xs;
        t->ys[k - 1] = ys;
        /* One spare sample per row and column: the library counts samples its own way. */
        t->plane_w[k - 1] = (int32_t)(t->width / xs + 1);
    }
    return GP_OK;
}

/* Geometry of the chosen part: data window, tiling, lines per chunk, chunk count. */
static gp_status
read_geometry(gp_ctx *ctx, const char *path, exr_context_t e, gp__exr_source *s, int part,
              exr_target *t, int64_t *chunks, gp_image_info *info)
{
    exr_attr_box2i_t dw, disp;
    exr_result_t rv = exr_get_data_window(e, part, &dw);
    if (rv != EXR_ERR_SUCCESS)
        return gp__exr_fail(ctx, path, s, rv, "no data window");
    t->min_x = dw.min.x;
    t->min_y = dw.min.y;
    t->width = (int64_t)dw.max.x - dw.min.x + 1;
    t->height = (int64_t)dw.max.y - dw.min.y + 1;
    gp_status st = gp__image_check_size(ctx, path, t->width, t->height);
    if (st != GP_OK)
        return st;
    if (exr_get_display_window(e, part, &disp) == EXR_ERR_SUCCESS &&
        (disp.min.x != dw.min.x || disp.min.y != dw.min.y || disp.max.x != dw.max.x ||
         disp.max.y != dw.max.y)) {
        char text[200];
        snprintf(text, sizeof text,
                 "data window (%d,%d)-(%d,%d) differs from display window (%d,%d)-(%d,%d); the "
                 "image is the data window",
                 (int)dw.min.x, (int)dw.min.y, (int)dw.max.x, (int)dw.max.y, (int)disp.min.x,
                 (int)disp.min.y, (int)disp.max.x, (int)disp.max.y);
        note_append(info, text);
    }
    exr_storage_t storage;
    rv = exr_get_storage(e, part, &storage);
    if (rv != EXR_ERR_SUCCESS)
        return gp__exr_fail(ctx, path, s, rv, "no storage type");
    t->tiled = storage == EXR_STORAGE_TILED;
    if (t->tiled) {
        uint32_t tw, th;
        exr_tile_level_mode_t mode;
        exr_tile_round_mode_t round;
        int32_t lw, lh, nlx = 1, nly = 1;
        rv = exr_get_tile_descriptor(e, part, &tw, &th, &mode, &round);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_get_level_sizes(e, part, 0, 0, &lw, &lh);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_get_tile_levels(e, part, &nlx, &nly);
        if (rv != EXR_ERR_SUCCESS)
            return gp__exr_fail(ctx, path, s, rv, "bad tile description");
        if (tw == 0 || th == 0 || tw > MAX_TILE_SIDE || th > MAX_TILE_SIDE || lw != t->width ||
            lh != t->height)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "tiles of %ux%u over a %dx%d top level do not fit the %lldx%lld data "
                            "window",
                            tw, th, (int)lw, (int)lh, (long long)t->width, (long long)t->height);
        t->tile_w = (int32_t)tw;
        t->tile_h = (int32_t)th;
        if (mode != EXR_TILE_ONE_LEVEL) {
            char text[96];
            /* A mip-map's levels shrink both sides at once; a rip-map's each side apart. */
            if (mode == EXR_TILE_MIPMAP_LEVELS)
                snprintf(text, sizeof text, "mip-map with %d levels: read the top level", (int)nlx);
            else
                snprintf(text, sizeof text, "rip-map with %dx%d levels: read the top level",
                         (int)nlx, (int)nly);
            note_append(info, text);
        }
        *chunks = ((t->width + tw - 1) / tw) * ((t->height + th - 1) / th);
    } else {
        int32_t lpc = 0;
        rv = exr_get_scanlines_per_chunk(e, part, &lpc);
        if (rv != EXR_ERR_SUCCESS)
            return gp__exr_fail(ctx, path, s, rv, "bad compression");
        if (lpc < 1 || lpc > 256)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "%d scanlines per chunk", (int)lpc);
        t->lines_per_chunk = lpc;
        *chunks = (t->height + lpc - 1) / lpc;
    }
    int32_t declared = 0;
    rv = exr_get_chunk_count(e, part, &declared);
    if (rv != EXR_ERR_SUCCESS)
        return gp__exr_fail(ctx, path, s, rv, "no chunk count");
    if (declared < *chunks)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "%d chunks declared, but the top level needs %lld", (int)declared,
                        (long long)*chunks);
    /* A cheap bound before any table is read: a damaged header can claim billions of
     * chunks, and the library would read (or reconstruct) a table that large. */
    uint64_t need = (uint64_t)declared * MIN_CHUNK_BYTES;
    if (need > s->size)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "%d chunks need at least %llu bytes, but the file has %zu (truncated?)",
                        (int)declared, (unsigned long long)need, s->size);
    return GP_OK;
}

/* Chromaticities: recorded in the info and returned (Rec.709 when absent). */
static void
read_chromaticities(exr_context_t e, int part, gp_image_info *info, float chroma[8])
{
    static const float rec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    memcpy(chroma, rec709, sizeof rec709);
    exr_attr_chromaticities_t c;
    if (exr_attr_get_chromaticities(e, part, "chromaticities", &c) != EXR_ERR_SUCCESS)
        return;
    float v[8] = {c.red_x, c.red_y, c.green_x, c.green_y, c.blue_x, c.blue_y, c.white_x, c.white_y};
    info->has_chromaticities = 1;
    memcpy(info->chromaticities, v, sizeof v);
    memcpy(chroma, v, sizeof v);
}

/* Records what was read; notes which part, view or layer when there was a choice. */
static void
describe(gp_ctx *ctx, const char *path, exr_context_t e, const exr_attr_chlist_t *ch,
         const exr_selection *sel, int parts, const char *view, gp_image_info *info)
{
    info->format = GP_FORMAT_OPENEXR;
    size_t len = 0;
    info->channels[0] = '\0';
    const char *types = NULL;
    bool mixed = false;
    for (int k = 0; k < 3; k++) {
        if (sel->index[k] < 0)
            continue;
        const exr_attr_chlist_entry_t *c = &ch->entries[sel->index[k]];
        snprintf(info->channels + len, sizeof info->channels - len, "%s%s", len ? "," : "",
                 c->name.str);
        len = strlen(info->channels);
        const char *tn = pixel_type_name(c->pixel_type);
        if (types && strcmp(types, tn) != 0)
            mixed = true;
        types = tn;
    }
    snprintf(info->pixel_type, sizeof info->pixel_type, "%s", mixed ? "mixed" : types);
    exr_compression_t comp = EXR_COMPRESSION_NONE;
    exr_get_compression(e, sel->part, &comp);
    snprintf(info->compression, sizeof info->compression, "%s", compression_name(comp));

    char text[200];
    text[0] = '\0';
    if (parts > 1) {
        const char *name = NULL, *pview = NULL;
        int32_t n;
        exr_get_name(e, sel->part, &name);
        exr_attr_get_string(e, sel->part, "view", &n, &pview);
        snprintf(text, sizeof text, "read part %d%s%s%s of %d%s%s", sel->part, name ? " '" : "",
                 name ? name : "", name ? "'" : "", parts, pview ? ", view " : "",
                 pview ? pview : "");
    } else if (view[0]) {
        snprintf(text, sizeof text, "multi-view file: read the default view '%s'", view);
    }
    if (sel->model == MODEL_RGB && (sel->index[0] < 0 || sel->index[1] < 0 || sel->index[2] < 0)) {
        size_t tl = strlen(text);
        char missing[8] = "";
        for (int k = 0; k < 3; k++)
            if (sel->index[k] < 0)
                snprintf(missing + strlen(missing), sizeof missing - strlen(missing), "%s%c",
                         missing[0] ? "," : "", "RGB"[k]);
        snprintf(text + tl, sizeof text - tl, "%sno %s channel: read as 0", tl ? ", " : "",
                 missing);
    }
    if (sel->layer[0] && strcmp(sel->layer, view) != 0) {
        size_t tl = strlen(text);
        snprintf(text + tl, sizeof text - tl, "%sread layer '%s'", tl ? ", " : "", sel->layer);
    }
    if (text[0]) {
        note_append(info, text);
        gp__note(ctx, path, "%s", text);
    }
}

/* Finds the first non-deep part with RGB or Y channels. */
static gp_status
choose_part(gp_ctx *ctx, const char *path, exr_context_t e, gp__exr_source *s, int parts,
            exr_selection *sel, const exr_attr_chlist_t **chlist, char *view, size_t view_size)
{
    char found[200] = "";
    int deep = 0;
    for (int p = 0; p < parts; p++) {
        exr_storage_t storage;
        exr_result_t rv = exr_get_storage(e, p, &storage);
        if (rv != EXR_ERR_SUCCESS)
            return gp__exr_fail(ctx, path, s, rv, "no storage type");
        if (storage == EXR_STORAGE_DEEP_SCANLINE || storage == EXR_STORAGE_DEEP_TILED) {
            deep++;
            continue;
        }
        if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED)
            continue;
        const exr_attr_chlist_t *ch = NULL;
        rv = exr_get_channels(e, p, &ch);
        if (rv != EXR_ERR_SUCCESS || !ch)
            return gp__exr_fail(ctx, path, s, rv, "no channel list");
        memset(sel, 0, sizeof *sel);
        sel->part = p;
        if (select_channels(e, p, ch, sel, view, view_size)) {
            *chlist = ch;
            return GP_OK;
        }
        if (!found[0])
            list_channels(ch, found, sizeof found);
    }
    if (deep == parts)
        return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                        "deep OpenEXR images are not supported (%d deep part%s)", deep,
                        deep == 1 ? "" : "s");
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "no part has R,G,B or Y channels (channels: %s)",
                    found[0] ? found : "none");
}

/* Everything after the header: choose, check, allocate, decode, convert. */
static gp_status
decode_open(gp_ctx *ctx, const char *path, exr_context_t e, gp__exr_source *s, gp_image **out)
{
    int parts = 0;
    exr_result_t rv = exr_get_count(e, &parts);
    if (rv != EXR_ERR_SUCCESS || parts < 1)
        return gp__exr_fail(ctx, path, s, rv ? rv : EXR_ERR_FILE_BAD_HEADER, "no parts");
    exr_selection sel;
    const exr_attr_chlist_t *ch = NULL;
    char view[64];
    gp_status st = choose_part(ctx, path, e, s, parts, &sel, &ch, view, sizeof view);
    if (st != GP_OK)
        return st;

    gp_image_info info;
    memset(&info, 0, sizeof info);
    exr_target t;
    memset(&t, 0, sizeof t);
    int64_t count = 0;
    st = read_geometry(ctx, path, e, s, sel.part, &t, &count, &info);
    if (st == GP_OK)
        st = check_sampling(ctx, path, ch, &sel, &t);
    if (st != GP_OK)
        return st;

    exr_chunk_info_t *infos = gp__alloc_array(ctx, (size_t)count, sizeof *infos);
    if (!infos)
        return ctx->last_status;
    s->has_error = 0;
    st = read_chunk_infos(ctx, path, e, s, sel.part, &t, infos, count);
    if (st == GP_OK) {
        uint64_t packed = 0, unpacked = 0;
        for (int64_t i = 0; i < count; i++) {
            packed += infos[i].packed_size;
            unpacked += infos[i].unpacked_size;
        }
        uint64_t image_bytes = (uint64_t)t.width * (uint64_t)t.height * 3 * sizeof(float);
        uint64_t claim = unpacked > image_bytes ? unpacked : image_bytes;
        uint64_t allowed = (uint64_t)s->size * MAX_EXPANSION + EXPANSION_SLACK;
        if (claim > allowed)
            st = gp__fail(ctx, GP_ERR_LIMIT, path,
                          "%lldx%lld pixels would expand %llu stored bytes to %llu, more than "
                          "%d times the file's %zu bytes",
                          (long long)t.width, (long long)t.height, (unsigned long long)packed,
                          (unsigned long long)claim, MAX_EXPANSION, s->size);
    }
    gp_image *img = NULL;
    if (st == GP_OK)
        st = gp__image_new(ctx, path, t.width, t.height, &img);
    if (st == GP_OK && sel.model == MODEL_YC) {
        for (int p = 0; p < 2 && st == GP_OK; p++) {
            int64_t rows = t.height / t.ys[p] + 1;
            t.plane[p] = gp__calloc_array(ctx, (size_t)rows * (size_t)t.plane_w[p], sizeof(float));
            if (!t.plane[p])
                st = ctx->last_status;
        }
    }
    exr_compression_t comp = EXR_COMPRESSION_NONE;
    exr_get_compression(e, sel.part, &comp);
    bool dwa = comp == EXR_COMPRESSION_DWAA || comp == EXR_COMPRESSION_DWAB;
    if (st == GP_OK && dwa && (sel.part != 0 || sel.layer[0]))
        st = gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                      "%s in part %d%s%s is not supported by OpenEXR 3.1's C core",
                      compression_name(comp), sel.part, sel.layer[0] ? ", layer " : "", sel.layer);
    if (st == GP_OK) {
        t.rgb = img->rgb;
        s->has_error = 0;
        st = dwa ? decode_rgba_interface(ctx, path, s, &t)
                 : decode_chunks(ctx, path, e, s, &sel, &t, infos, count);
    }
    gp__free(ctx, infos);
    if (st == GP_OK) {
        float chroma[8];
        read_chromaticities(e, sel.part, &info, chroma);
        bool wide = false;
        for (int k = 0; k < 3; k++)
            if (sel.index[k] >= 0 && ch->entries[sel.index[k]].pixel_type != EXR_PIXEL_HALF)
                wide = true;
        if (dwa && wide)
            note_append(&info, "float channels read at half precision (DWA keeps lossy "
                               "channels as half)");
        else if (sel.model == MODEL_YC)
            yc_to_rgb(ctx, &t, chroma);
        else if (sel.model == MODEL_Y)
            grey_to_rgb(&t);
        describe(ctx, path, e, ch, &sel, parts, view, &info);
        img->info = info;
        if (info.has_chromaticities)
            st = gp__image_convert_primaries(img, path, chroma);
    }
    gp__free(ctx, t.plane[0]);
    gp__free(ctx, t.plane[1]);
    if (st != GP_OK) {
        gp_image_destroy(img);
        return st;
    }
    gp__image_repair(img, path);
    *out = img;
    return GP_OK;
}

static exr_context_initializer_t
initializer(gp_ctx *ctx, gp__exr_source *s)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = gp__exr_on_error;
    init.user_data = s;
    init.read_fn = on_read;
    init.size_fn = on_size;
    init.max_image_width = ctx->config.max_width;
    init.max_image_height = ctx->config.max_height;
    init.max_tile_width = MAX_TILE_SIDE;
    init.max_tile_height = MAX_TILE_SIDE;
    return init;
}

/* ---- entry points ---- */

bool
gp__exr_sniff(const uint8_t *data, size_t size)
{
    return size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01;
}

gp_status
gp__exr_decode(gp_ctx *ctx, const char *path, const uint8_t *data, size_t size, gp_image **out)
{
    *out = NULL;
    gp__exr_source s = {data, size, 0, ""};
    exr_context_initializer_t init = initializer(ctx, &s);
    exr_context_t e = NULL;
    exr_result_t rv = exr_start_read(&e, path, &init);
    gp_status st;
    if (rv != EXR_ERR_SUCCESS)
        st = gp__exr_fail(ctx, path, &s, rv, "not a readable OpenEXR file");
    else
        st = decode_open(ctx, path, e, &s, out);
    if (e)
        exr_finish(&e);
    return st;
}
