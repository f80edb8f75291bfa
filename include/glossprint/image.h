/* SPDX-License-Identifier: MIT */
/*
 * Images: linear Rec.709 (D65) float RGB, read from and written to HDR and display formats.
 * Included by glossprint.h; do not include on its own.
 */
#ifndef GLOSSPRINT_IMAGE_H
#define GLOSSPRINT_IMAGE_H

#ifdef __cplusplus
extern "C" {
#endif

/** An RGB float image in linear Rec.709 primaries, D65 white, rows top to bottom. */
typedef struct gp_image gp_image;

/** The file formats of the image layer. */
typedef enum gp_format {
    GP_FORMAT_UNKNOWN = 0,
    GP_FORMAT_OPENEXR, /**< .exr: read and written through the OpenEXR library */
    GP_FORMAT_RGBE,    /**< .hdr, .pic: Radiance RGBE */
    GP_FORMAT_PFM,     /**< .pfm: portable float map */
    GP_FORMAT_PNG,     /**< .png: written only, sRGB 8 or 16 bits */
    GP_FORMAT_TIFF     /**< .tif, .tiff: written only by gp_image_write, 8 or 16 bits */
} gp_format;

/** What a reader found in the file, beyond the pixels. */
typedef struct gp_image_info {
    gp_format format;
    char channels[128];       /**< the channels read, e.g. "R,G,B" or "Y,RY,BY" */
    char pixel_type[32];      /**< e.g. "half", "float", "uint", "rgbe", "float32" */
    char compression[32];     /**< e.g. "dwab", "rle", "none" */
    int has_chromaticities;   /**< 1 if the file declared primaries (EXR chromaticities, PRIMARIES=)
                               */
    float chromaticities[8];  /**< red x,y, green x,y, blue x,y, white x,y as declared */
    uint64_t repaired_nan;    /**< NaN samples set to 0 */
    uint64_t repaired_posinf; /**< +Inf samples set to the largest finite value of the channel */
    uint64_t repaired_negative; /**< negative samples (and -Inf) set to 0 */
    char note[256];             /**< e.g. which part of a multi-part file was read; may be "" */
} gp_image_info;

/** Summary statistics of an image's luminance Y = Rec.709 weights of linear RGB. */
typedef struct gp_image_stats {
    size_t size;          /**< sizeof(gp_image_stats), set by GP_IMAGE_STATS_INIT */
    double key;           /**< exp(mean(log(1e-5 + Y))) over all pixels (Dong 2012, Sec. 3.3) */
    double y_max;         /**< largest Y */
    double y_min_nonzero; /**< smallest Y > 0; 0 if none */
    double range_stops;   /**< log2(y_max / y_min_nonzero); 0 if no pixel is > 0 */
    double mean_rgb[3];   /**< mean of each channel */
} gp_image_stats;

#define GP_IMAGE_STATS_INIT                                                                        \
    {                                                                                              \
        .size = sizeof(gp_image_stats)                                                             \
    }

/** The versioned form of GP_IMAGE_STATS_INIT: sets the first `size` bytes of *x to the
 * defaults and its size to `size`; pass sizeof *x. GP_ERR_INVALID_ARG for NULL or a size
 * that covers no field or exceeds this library's. */
GP_API gp_status gp_image_stats_init(gp_image_stats *x, size_t size);

/** Options for gp_image_write. Initialize with GP_WRITE_OPTIONS_INIT. */
typedef struct gp_write_options {
    size_t size;           /**< sizeof(gp_write_options) */
    gp_format format;      /**< GP_FORMAT_UNKNOWN: from the path's extension (required for "-") */
    double exposure_stops; /**< multiply by 2^exposure_stops before writing */
    int bits;              /**< PNG and TIFF: 8 or 16; 0: 8 */
    int exr_half;          /**< OpenEXR: 1 for half channels, 0 for float */
    /** OpenEXR: NULL for Rec.709, else 8 chromaticities (rx ry gx gy bx by wx wy, e.g. CIE XYZ
     * as 1,0 0,1 0,0 and white 1/3,1/3, or ACES AP0): the pixels are written in that RGB
     * space, through XYZ without white adaptation, with the chromaticities attribute. Borrowed
     * for the call. */
    const float *exr_chromaticities;
} gp_write_options;

#define GP_WRITE_OPTIONS_INIT                                                                      \
    {                                                                                              \
        .size = sizeof(gp_write_options), .format = GP_FORMAT_UNKNOWN                              \
    }

/** The versioned form of GP_WRITE_OPTIONS_INIT, for a language without C's initializers or a
 * program that wants the library's defaults: sets the first `size` bytes of *x to the defaults and
 * its size to `size`. Pass sizeof *x, the layout the program was built with. GP_ERR_INVALID_ARG for
 * NULL or a size that covers no field or exceeds this library's. */
GP_API gp_status gp_write_options_init(gp_write_options *x, size_t size);

/**
 * Creates a black image of width x height pixels. Checks the size against the context's limits
 * (GP_ERR_LIMIT) before allocating. Owned: gp_image_destroy.
 */
GP_API gp_status gp_image_create(gp_ctx *ctx, int32_t width, int32_t height, gp_image **out);
/** Destroys an image. NULL is a no-op. */
GP_API void gp_image_destroy(gp_image *image);

GP_API int32_t gp_image_width(const gp_image *image);
GP_API int32_t gp_image_height(const gp_image *image);
/** The pixels: width*height*3 floats, RGB interleaved, rows top to bottom. Borrowed. */
GP_API float *gp_image_pixels(gp_image *image);
GP_API const float *gp_image_pixels_const(const gp_image *image);
/** What the reader found; zeroed for images made by gp_image_create. Borrowed. */
GP_API const gp_image_info *gp_image_get_info(const gp_image *image);

/** The name of a format: "openexr", "radiance", "pfm", "png", "tiff" or "unknown". Borrowed. */
GP_API const char *gp_format_name(gp_format format);
/** The format a path's extension names (case-insensitive), GP_FORMAT_UNKNOWN if none. */
GP_API gp_format gp_format_from_path(const char *path);

/**
 * Reads an HDR image from `path` ("-": standard input). The format is recognized by content:
 * OpenEXR, Radiance RGBE, PFM. Pixels are converted to linear Rec.709 through XYZ from the
 * file's chromaticities, with no white adaptation unless config.adaptation asks for it; NaN,
 * +Inf and negative values are repaired, counted in the info, and reported in one warning.
 * A stream (standard input, a FIFO, a device) is read no further than its header describes; a
 * FIFO with nothing to read within config.fifo_wait_ms is refused (GP_ERR_IO).
 * Errors: GP_ERR_IO (cannot open or read), GP_ERR_BAD_INPUT (malformed),
 * GP_ERR_UNSUPPORTED (unknown format: the message lists the supported ones), GP_ERR_LIMIT,
 * GP_ERR_NOMEM. Owned: gp_image_destroy.
 */
GP_API gp_status gp_image_read(gp_ctx *ctx, const char *path, gp_image **out);

/**
 * Reads an HDR image from memory; `name` is used in messages only. `data` is borrowed for the
 * call. Same errors as gp_image_read.
 */
GP_API gp_status gp_image_read_memory(gp_ctx *ctx, const char *name, const void *data, size_t size,
                                      gp_image **out);

/**
 * An HDR image read in rows, for images too large to hold whole: a regular file is read in
 * place, a strip at a time, and the reader holds a few strips' worth of memory, not the image
 * (a small image it keeps, gp_image_reader_read). Created by gp_image_reader_open or
 * gp_image_reader_open_image; destroyed by gp_image_reader_close. One reader is used from one
 * thread at a time.
 */
typedef struct gp_image_reader gp_image_reader;

/**
 * Opens an HDR image for reading in rows: the same formats, sniffing, chromaticities and XYZ
 * handling, repair and errors as gp_image_read (which is this reader asked for every row). A
 * regular file is read in place, chunk by chunk with pread, never whole in memory; a stream
 * (standard input "-", a FIFO, a device) is read whole into memory first, as gp_image_read
 * reads it, and served from there. The header is read and checked here; errors in the pixel
 * data (a file truncated mid-way) come from gp_image_reader_read. Owned:
 * gp_image_reader_close.
 */
GP_API gp_status gp_image_reader_open(gp_ctx *ctx, const char *path, gp_image_reader **out);
/**
 * Serves the rows of an image already in memory, as they are (no repair). `image` is borrowed
 * and must outlive the reader. Owned: gp_image_reader_close.
 */
GP_API gp_status gp_image_reader_open_image(gp_ctx *ctx, const gp_image *image,
                                            gp_image_reader **out);
GP_API int32_t gp_image_reader_width(const gp_image_reader *reader);
GP_API int32_t gp_image_reader_height(const gp_image_reader *reader);
/**
 * What the reader found. The repair counts are those of the rows read so far, each row counted
 * once: those of the whole image once every row has been read (the one repair warning is sent
 * then). A Radiance file's compression is final at the same point. Borrowed: valid until
 * gp_image_reader_close.
 */
GP_API const gp_image_info *gp_image_reader_info(const gp_image_reader *reader);
/**
 * Decodes rows [y0, y0 + rows) into `out` (rows * width * 3 floats, linear Rec.709, rows top
 * to bottom): bit for bit the values gp_image_read gives for those rows. Rows asked in
 * increasing order are decoded once each; going back to any earlier row (a second pass from
 * row 0) works too, at the cost of decoding again from a remembered point, except for a small
 * image (at most 32 MiB of float rows, 2.8 megapixels) read from row 0 in order in more than
 * one request: its rows are kept as they are served and a second pass reads them from memory
 * (the same values). The first request
 * that meets a +Inf sample decodes the whole image once more to find each channel's largest
 * finite value, which +Inf becomes. Errors: GP_ERR_INVALID_ARG (rows out of range),
 * GP_ERR_BAD_INPUT (malformed or truncated pixel data, naming the file), GP_ERR_IO,
 * GP_ERR_NOMEM.
 */
GP_API gp_status gp_image_reader_read(gp_image_reader *reader, int32_t y0, int32_t rows,
                                      float *out);
/** Closes a reader. NULL is a no-op. */
GP_API void gp_image_reader_close(gp_image_reader *reader);

/**
 * Writes an image to `path` ("-": standard output, where options->format must be set). The
 * file is written beside the target under a temporary name and renamed into place, so a failed
 * call leaves no file and the target untouched; a character device or FIFO is written into,
 * never replaced, and a directory, socket or block device is refused. An input this context
 * has read is never overwritten (GP_ERR_INVALID_ARG). `options` may be NULL for the defaults.
 * PNG: the sRGB curve and sRGB chunk, values clamped to [0, 1] after the exposure. TIFF: the
 * sRGB curve, 3 samples, Deflate. OpenEXR: linear, ZIP compression, float or half.
 * RGBE: run-length encoded. PFM: little-endian colour.
 */
GP_API gp_status gp_image_write(gp_ctx *ctx, const gp_image *image, const char *path,
                                const gp_write_options *options);

/**
 * An image file being written strip by strip, rows top to bottom, so that an image larger than
 * memory can be written as it is made. gp_image_write is this writer given every row at once,
 * so a file written whole and one written in strips of any heights are the same bytes.
 * Memory: PNG (libpng deflates row by row), TIFF (one strip of about 64 KiB), Radiance RGBE
 * (one scanline) and OpenEXR (one chunk of 16 scanlines, ZIP) hold a piece of the image at a
 * time, whatever the strips given. PFM stores rows bottom to top: each row is written at its
 * offset in the temporary file that every output is written to first (standard output, a
 * device or a FIFO gets the finished file copied), so no image is buffered there either.
 * Animated WebP (gp_animation_write) is not written this way: libwebp encodes whole pictures.
 * Not thread-safe: one thread at a time per writer, and per context.
 */
typedef struct gp_image_writer gp_image_writer;

/**
 * Starts writing an image of width x height pixels to `path` as gp_image_write would write it:
 * the format from options->format or the extension, the bits, the exposure and the OpenEXR
 * half and chromaticities from `options` (NULL: the defaults; borrowed for the call), the same
 * refusals (a directory, an input of this context, a path already held) and atomicity: nothing
 * appears at `path` before gp_image_writer_close commits. Errors: GP_ERR_INVALID_ARG (bad
 * options, a size not > 0), GP_ERR_IO, GP_ERR_LIMIT, GP_ERR_NOMEM. Owned:
 * gp_image_writer_close (*out is NULL on failure, and nothing is left behind).
 */
GP_API gp_status gp_image_writer_open(gp_ctx *ctx, const char *path, int32_t width, int32_t height,
                                      const gp_write_options *options, gp_image_writer **out);
/**
 * Appends the next `rows` rows: rows * width * 3 floats, linear Rec.709 RGB (borrowed for the
 * call). More rows than are left is GP_ERR_INVALID_ARG and writes nothing. After a failed
 * write (GP_ERR_IO, GP_ERR_NOMEM) every further write fails and the writer can only be closed.
 */
GP_API gp_status gp_image_writer_write(gp_image_writer *writer, int32_t rows, const float *rgb);
/**
 * Ends the writer and frees it, whatever happens. With commit != 0 and every row written, the
 * file is finished and renamed into place (copied into standard output, a device or a FIFO),
 * or, while the context holds outputs, kept under its temporary name until
 * gp_ctx_commit_outputs. Otherwise (commit 0, rows missing, an earlier failed write) the
 * temporary file is removed and the target is untouched. Returns GP_OK for a commit that
 * succeeded or for commit 0; GP_ERR_INVALID_ARG for a commit with rows missing; the earlier
 * write's error; or GP_ERR_IO from finishing. NULL: GP_OK for commit 0, else GP_ERR_INVALID_ARG.
 */
GP_API gp_status gp_image_writer_close(gp_image_writer *writer, int commit);

/** Luminance statistics of the image (see gp_image_stats): the fields `out`'s size covers
 * (GP_IMAGE_STATS_INIT). Errors: GP_ERR_INVALID_ARG. */
GP_API gp_status gp_image_compute_stats(const gp_image *image, gp_image_stats *out);

/** The Rec.709 luminance of a linear RGB colour. */
GP_API double gp_luminance(const float rgb[3]);

/** The sRGB transfer function of a linear value in [0, 1] (IEC 61966-2-1). */
GP_API float gp_srgb_encode(float linear);
/** The inverse sRGB transfer function. */
GP_API float gp_srgb_decode(float encoded);

/**
 * Resamples `src` to width x height by area averaging (shrink) or bilinear interpolation
 * (enlarge). Owned: gp_image_destroy.
 */
GP_API gp_status gp_image_resize(gp_ctx *ctx, const gp_image *src, int32_t width, int32_t height,
                                 gp_image **out);

#ifdef __cplusplus
}
#endif

#endif /* GLOSSPRINT_IMAGE_H */
