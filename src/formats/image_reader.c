/* SPDX-License-Identifier: MIT */
/*
 * Reading an HDR image in rows: opening the input (a regular file in place, a stream whole
 * into memory), sniffing its format, and the stages every decoded row goes through in order:
 * the colour conversion to Rec.709, then the repair of non-finite and negative samples. A whole
 * image (gp_image_read) is the same reader asked for every row at once.
 */
#include "formats/decoder.h"
#include "core/input.h"
#include "formats/fmt_exr.h"
#include "formats/fmt_pfm.h"
#include "formats/fmt_rgbe.h"
#include "formats/source.h"
#include "formats/stream_bound.h"
#include "image/color.h"
#include "image/image.h"

#include <errno.h>
#include <string.h>
#include <unistd.h>

/* The first bytes that sniffing looks at (the longest signature is 18 bytes). */
#define SNIFF_BYTES 64
/* The rows decoded at a time when the whole image must be scanned for its channel maxima. */
#define SCAN_ROWS 64
/* An image whose rows take at most this many bytes as floats (2.8 megapixels) is kept as it is
 * read in order, converted and repaired, and read again from memory: a print's and an
 * evaluation's second pass do not decode the file twice. A larger one streams, in memory
 * bounded by its strips. */
#define KEEP_BYTES ((size_t)32 << 20)

struct gp_image_reader {
    gp_ctx *ctx;
    gp__source src;
    uint8_t *owned;        /* a stream's bytes, read whole */
    const gp_image *image; /* gp_image_reader_open_image: served as it is */
    gp__decoder rows;
    bool have_rows; /* rows.close is to be called */
    bool have_max;  /* max holds the whole image's channel maxima */
    float max[3];
    uint8_t *counted; /* one bit per row: its repairs are counted in the info */
    int32_t counted_rows;
    bool warned; /* the one repair warning was sent (or nothing was repaired) */
    float *kept; /* the first kept_rows rows as read (KEEP_BYTES), or NULL */
    int32_t kept_rows;
    char path[]; /* for messages */
};

static gp_status
dispatch(gp_image_reader *r)
{
    gp_ctx *ctx = r->ctx;
    const char *path = r->path;
    if (r->src.size == 0)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "file is empty");
    uint8_t head[SNIFF_BYTES];
    size_t n;
    if (!gp__source_pread(&r->src, 0, head, sizeof head, &n))
        return gp__fail(ctx, GP_ERR_IO, path, "cannot read: %s", strerror(errno));
    gp_status st;
    if (gp__exr_sniff(head, n))
        st = gp__exr_open(ctx, path, &r->src, &r->rows);
    else if (gp__pfm_sniff(head, n))
        st = gp__pfm_open(ctx, path, &r->src, &r->rows);
    else if (gp__rgbe_sniff(head, n))
        st = gp__rgbe_open(ctx, path, &r->src, &r->rows);
    else
        return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                        "unknown image format (supported: OpenEXR .exr, Radiance RGBE .hdr/.pic, "
                        "PFM .pfm)");
    if (st != GP_OK)
        return st;
    r->have_rows = true;
    r->counted = gp__calloc_array(ctx, (size_t)r->rows.height / 8 + 1, 1);
    return r->counted ? GP_OK : ctx->last_status;
}

static gp_image_reader *
reader_new(gp_ctx *ctx, const char *path)
{
    /* One allocation with the name: a bad header costs nothing more. */
    size_t n = strlen(path) + 1;
    gp_image_reader *r = gp__alloc(ctx, sizeof *r + n);
    if (!r)
        return NULL;
    memset(r, 0, sizeof *r);
    memcpy(r->path, path, n);
    r->ctx = ctx;
    r->src.fd = -1;
    return r;
}

void
gp_image_reader_close(gp_image_reader *reader)
{
    if (!reader)
        return;
    gp_ctx *ctx = reader->ctx;
    if (reader->have_rows && reader->rows.close)
        reader->rows.close(reader->rows.state);
    if (reader->src.fd >= 0)
        close(reader->src.fd);
    gp__free(ctx, reader->owned);
    gp__free(ctx, reader->counted);
    gp__free(ctx, reader->kept);
    gp__free(ctx, reader);
}

/* Opens a reader on bytes in memory (borrowed, or owned: `owned`). */
static gp_status
open_memory(gp_ctx *ctx, const char *path, const uint8_t *data, size_t size, uint8_t *owned,
            gp_image_reader **out)
{
    gp_image_reader *r = reader_new(ctx, path);
    if (!r) {
        gp__free(ctx, owned);
        return ctx->last_status;
    }
    r->owned = owned;
    r->src = (gp__source){-1, data, size};
    gp_status st = dispatch(r);
    if (st != GP_OK) {
        gp_image_reader_close(r);
        return st;
    }
    *out = r;
    return GP_OK;
}

gp_status
gp_image_reader_open(gp_ctx *ctx, const char *path, gp_image_reader **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !path || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_image_reader_open: bad arguments")
                   : GP_ERR_INVALID_ARG;
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, path, saved);
    int fd;
    bool regular;
    uint64_t size;
    gp_status st = gp__input_open(ctx, path, false, &fd, &regular, &size);
    if (st == GP_OK && regular) {
        if (size > ctx->config.max_file_bytes) {
            close(fd);
            st = gp__fail(ctx, GP_ERR_LIMIT, path, "file of %llu bytes exceeds the limit of %llu",
                          (unsigned long long)size, (unsigned long long)ctx->config.max_file_bytes);
        } else {
            gp_image_reader *r = reader_new(ctx, path);
            if (!r) {
                close(fd);
                st = ctx->last_status;
            } else {
                r->src = (gp__source){fd, NULL, size};
                st = dispatch(r);
                if (st == GP_OK)
                    *out = r;
                else
                    gp_image_reader_close(r);
            }
        }
    } else if (st == GP_OK) {
        /* A stream cannot be read twice: it is read whole, as far as its header allows. */
        uint8_t *data;
        size_t len;
        st = gp__input_read_fd(ctx, path, fd, false, size, gp__image_stream_bound, 0, &data, &len);
        close(fd);
        if (st == GP_OK)
            st = open_memory(ctx, path, data, len, data, out);
    }
    gp__subject_restore(ctx, saved);
    return st;
}

gp_status
gp_image_reader_open_image(gp_ctx *ctx, const gp_image *image, gp_image_reader **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !image || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                              "gp_image_reader_open_image: bad arguments")
                   : GP_ERR_INVALID_ARG;
    gp_image_reader *r = reader_new(ctx, "(image)");
    if (!r)
        return ctx->last_status;
    r->image = image;
    r->rows.info = image->info;
    r->rows.width = image->width;
    r->rows.height = image->height;
    *out = r;
    return GP_OK;
}

int32_t
gp_image_reader_width(const gp_image_reader *reader)
{
    return reader->rows.width;
}

int32_t
gp_image_reader_height(const gp_image_reader *reader)
{
    return reader->rows.height;
}

const gp_image_info *
gp_image_reader_info(const gp_image_reader *reader)
{
    return &reader->rows.info;
}

/* Decodes rows and converts them to Rec.709: everything before the repair. */
static gp_status
decode_rows(gp_image_reader *r, int32_t y0, int32_t rows, float *out)
{
    gp_status st = r->rows.read(r->rows.state, y0, rows, out);
    if (st != GP_OK || !r->rows.convert)
        return st;
    const size_t w = (size_t)r->rows.width;
#pragma omp parallel for schedule(static) num_threads(gp__threads(r->ctx))
    for (int32_t y = 0; y < rows; y++)
        gp__rgb_apply_matrix(out + (size_t)y * w * 3, w, (const double(*)[3])r->rows.matrix);
    return GP_OK;
}

/* +Inf becomes the largest finite value of its channel over the whole image, which rows read
 * so far cannot tell: every row is decoded once more, a strip at a time, to find it. Only
 * files with +Inf pay for this, once. */
static gp_status
scan_max(gp_image_reader *r)
{
    gp_ctx *ctx = r->ctx;
    const int32_t h = r->rows.height;
    const size_t w = (size_t)r->rows.width;
    int32_t strip = h < SCAN_ROWS ? h : SCAN_ROWS;
    float *buf = gp__alloc_array(ctx, (size_t)strip * w, 3 * sizeof(float));
    if (!buf)
        return ctx->last_status;
    float max[3] = {0.0f, 0.0f, 0.0f};
    gp_status st = GP_OK;
    for (int32_t y = 0; y < h && st == GP_OK; y += strip) {
        int32_t n = h - y < strip ? h - y : strip;
        st = decode_rows(r, y, n, buf);
        if (st == GP_OK)
            gp__channel_max(buf, (size_t)n * w, max);
    }
    gp__free(ctx, buf);
    if (st == GP_OK)
        memcpy(r->max, max, sizeof max);
    return st;
}

/* Repairs the rows; counts a row's repairs the first time it is read, and sends the one
 * warning once every row has been counted. */
static void
repair_rows(gp_image_reader *r, int32_t y0, int32_t rows, float *out)
{
    const size_t w = (size_t)r->rows.width;
    for (int32_t i = 0; i < rows; i++) {
        uint64_t c[3] = {0, 0, 0};
        gp__repair_samples(out + (size_t)i * w * 3, w, r->max, c);
        int32_t y = y0 + i;
        uint8_t bit = (uint8_t)(1u << (y % 8));
        if (r->counted[y / 8] & bit)
            continue;
        r->counted[y / 8] |= bit;
        r->counted_rows++;
        r->rows.info.repaired_nan += c[0];
        r->rows.info.repaired_posinf += c[1];
        r->rows.info.repaired_negative += c[2];
    }
    const gp_image_info *in = &r->rows.info;
    if (r->counted_rows == r->rows.height && !r->warned) {
        r->warned = true;
        if (in->repaired_nan || in->repaired_posinf || in->repaired_negative)
            gp__warn(r->ctx, r->path, "repaired %llu NaN, %llu +Inf and %llu negative samples",
                     (unsigned long long)in->repaired_nan, (unsigned long long)in->repaired_posinf,
                     (unsigned long long)in->repaired_negative);
    }
}

/* Before the first rows of a small image are decoded (not all of them at once: that caller
 * holds the image already), the room to keep them. */
static gp_status
keep_begin(gp_image_reader *r, int32_t y0, int32_t rows)
{
    const size_t w = (size_t)r->rows.width, h = (size_t)r->rows.height;
    if (y0 != 0 || r->kept || (size_t)rows == h || w * h > KEEP_BYTES / (3 * sizeof(float)))
        return GP_OK;
    r->kept = gp__alloc_array(r->ctx, w * h, 3 * sizeof(float));
    return r->kept ? GP_OK : r->ctx->last_status;
}

gp_status
gp_image_reader_read(gp_image_reader *reader, int32_t y0, int32_t rows, float *out)
{
    if (!reader)
        return GP_ERR_INVALID_ARG;
    gp_ctx *ctx = reader->ctx;
    const int32_t h = reader->rows.height;
    if (!out || y0 < 0 || rows < 0 || y0 > h || rows > h - y0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, reader->path,
                        "gp_image_reader_read: rows %d to %d of an image of %d rows", (int)y0,
                        (int)y0 + (int)rows, (int)h);
    if (rows == 0)
        return GP_OK;
    const size_t w = (size_t)reader->rows.width;
    if (reader->image) {
        memcpy(out, reader->image->rgb + (size_t)y0 * w * 3, (size_t)rows * w * 3 * sizeof *out);
        return GP_OK;
    }
    if (y0 + rows <= reader->kept_rows) {
        memcpy(out, reader->kept + (size_t)y0 * w * 3, (size_t)rows * w * 3 * sizeof *out);
        return GP_OK;
    }
    gp_status st = keep_begin(reader, y0, rows);
    if (st != GP_OK)
        return st;
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, reader->path, saved);
    st = decode_rows(reader, y0, rows, out);
    if (st == GP_OK && !reader->have_max && gp__has_posinf(out, (size_t)rows * w)) {
        if (y0 == 0 && rows == h) {
            gp__channel_max(out, (size_t)rows * w, reader->max);
        } else {
            st = scan_max(reader);
        }
        reader->have_max = st == GP_OK;
    }
    if (st == GP_OK)
        repair_rows(reader, y0, rows, out);
    if (st == GP_OK && reader->kept && y0 == reader->kept_rows) {
        /* row by row on the threads: the first touch of the kept rows' pages is shared too */
        float *kept = reader->kept + (size_t)y0 * w * 3;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
        for (int32_t y = 0; y < rows; y++)
            memcpy(kept + (size_t)y * w * 3, out + (size_t)y * w * 3, w * 3 * sizeof *out);
        reader->kept_rows += rows;
    }
    gp__subject_restore(ctx, saved);
    return st;
}

/* Reads every row of an open reader into a new image. */
static gp_status
read_whole(gp_ctx *ctx, gp_image_reader *r, gp_image **out)
{
    gp_image *img;
    gp_status st = gp__image_new(ctx, r->path, r->rows.width, r->rows.height, &img);
    if (st != GP_OK)
        return st;
    st = gp_image_reader_read(r, 0, r->rows.height, img->rgb);
    if (st != GP_OK) {
        gp_image_destroy(img);
        return st;
    }
    img->info = r->rows.info;
    *out = img;
    return GP_OK;
}

gp_status
gp_image_read_memory(gp_ctx *ctx, const char *name, const void *data, size_t size, gp_image **out)
{
    if (!out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, name, "gp_image_read: out is NULL")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    if (!ctx || (!data && size))
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, name, "gp_image_read: data is NULL")
                   : GP_ERR_INVALID_ARG;
    const char *path = name ? name : "(memory)";
    gp_image_reader *r = NULL;
    gp_status st = open_memory(ctx, path, data, size, NULL, &r);
    if (st != GP_OK)
        return st;
    st = read_whole(ctx, r, out);
    gp_image_reader_close(r);
    return st;
}

gp_status
gp_image_read(gp_ctx *ctx, const char *path, gp_image **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !path || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_image_read: bad arguments")
                   : GP_ERR_INVALID_ARG;
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, path, saved);
    gp_image_reader *r = NULL;
    gp_status st = gp_image_reader_open(ctx, path, &r);
    if (st == GP_OK) {
        st = read_whole(ctx, r, out);
        gp_image_reader_close(r);
    }
    gp__subject_restore(ctx, saved);
    return st;
}
