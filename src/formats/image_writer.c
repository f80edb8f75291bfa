/* SPDX-License-Identifier: MIT */
/*
 * Writing an image strip by strip (gp_image_writer): the options are checked, the atomic
 * output is begun, and each format's row writer takes the rows as they come, so a wall-sized
 * print is written with the memory of a strip. gp_image_write is one strip loop over it.
 */
#include "internal.h"
#include "core/row_sink.h"
#include "checked.h"
#include "core/atomic.h"
#include "core/input.h"
#include "formats/fmt_exr.h"
#include "formats/fmt_pfm.h"
#include "formats/fmt_png.h"
#include "formats/fmt_rgbe.h"
#include "formats/fmt_tiff.h"
#include "image/color.h"
#include "image/image.h"

#include <math.h>
#include <string.h>

/* sRGB samples are encoded for PNG and TIFF in pieces of about this many bytes. */
#define ENCODE_PIECE_BYTES (1u << 20)

/* An image file being written: its output (the atomic temporary, how far the rows have come)
 * and the row writer of its format. */
struct gp_image_writer {
    gp_ctx *ctx;
    gp__row_sink sink;
    gp_format format;
    int32_t width, height;
    int bits;
    double scale;
    gp__exr_out *exr;
    gp__rgbe_out *rgbe;
    gp__pfm_out *pfm;
    gp__png_out *png;
    gp__tiff_out *tiff;
    void *encoded;        /* PNG and TIFF: sRGB samples of up to encoded_rows rows */
    int32_t encoded_rows; /* at least 1 */
};

/* Fills *o from the caller's options, reading only the fields its struct has. */
static gp_status
resolve_options(gp_ctx *ctx, const char *path, const gp_write_options *options, gp_write_options *o,
                gp_format *format, int *bits)
{
    gp_write_options d = GP_WRITE_OPTIONS_INIT;
    *o = d;
    if (options && !gp__options_prefix(o, options, sizeof *o))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_write_options: bad size %zu",
                        options->size);
    *format = o->format != GP_FORMAT_UNKNOWN ? o->format : gp_format_from_path(path);
    if (*format == GP_FORMAT_UNKNOWN)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "cannot tell the output format from the name (use .exr, .hdr, .pfm, "
                        ".png or .tif)");
    *bits = o->bits == 0 ? 8 : o->bits;
    if ((*format == GP_FORMAT_PNG || *format == GP_FORMAT_TIFF) && *bits != 8 && *bits != 16)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "bits must be 8 or 16, not %d", *bits);
    if (!isfinite(o->exposure_stops) || fabs(o->exposure_stops) > 200)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "exposure %g stops is out of range",
                        o->exposure_stops);
    if (o->exr_chromaticities && *format == GP_FORMAT_OPENEXR) {
        double m[3][3];
        if (!gp__rec709_to_rgb_matrix(o->exr_chromaticities, m))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "degenerate output chromaticities");
    }
    return GP_OK;
}

/* Starts the format's row writer on the atomic temporary. */
static gp_status
begin_format(gp_image_writer *w, const gp_write_options *o)
{
    gp_ctx *ctx = w->ctx;
    const char *path = w->sink.path;
    gp__atomic *a = &w->sink.atomic;
    switch (w->format) {
    case GP_FORMAT_OPENEXR:
        return gp__exr_out_begin(ctx, path, a->tmp_path, w->width, w->height, w->scale, o->exr_half,
                                 o->exr_chromaticities, &w->exr);
    case GP_FORMAT_RGBE:
        return gp__rgbe_out_begin(ctx, path, a->fp, w->width, w->height, w->scale, &w->rgbe);
    case GP_FORMAT_PFM:
        return gp__pfm_out_begin(ctx, path, a->fp, w->width, w->height, w->scale, &w->pfm);
    case GP_FORMAT_PNG:
    case GP_FORMAT_TIFF: {
        size_t row_bytes;
        if (!gp__size_mul3((size_t)w->width, 3, (size_t)(w->bits / 8), &row_bytes))
            return gp__fail(ctx, GP_ERR_LIMIT, path, "width %d is too large", (int)w->width);
        size_t rows = ENCODE_PIECE_BYTES / row_bytes;
        w->encoded_rows = rows < 1 ? 1 : (rows > (size_t)w->height ? w->height : (int32_t)rows);
        w->encoded = gp__alloc_array(ctx, (size_t)w->encoded_rows, row_bytes);
        if (!w->encoded)
            return ctx->last_status;
        if (w->format == GP_FORMAT_PNG)
            return gp__png_out_begin(ctx, path, a->fp, w->width, w->height, 3, w->bits, &w->png);
        gp__tiff_layout layout = {w->width, w->height, 3, w->bits, 0};
        return gp__tiff_out_begin(ctx, path, a->tmp_path, &layout, &w->tiff);
    }
    case GP_FORMAT_UNKNOWN:
        break;
    }
    return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "no writer for this format");
}

/* PNG and TIFF: rows encoded as sRGB piece by piece, each piece handed on. */
static gp_status
write_display(gp_image_writer *w, int32_t rows, const float *rgb)
{
    const size_t row_floats = (size_t)w->width * 3;
    gp_status st = GP_OK;
    for (int32_t done = 0; st == GP_OK && done < rows; done += w->encoded_rows) {
        int32_t n = rows - done < w->encoded_rows ? rows - done : w->encoded_rows;
        gp__encode_srgb(rgb + (size_t)done * row_floats, (size_t)n * (size_t)w->width, w->scale,
                        w->bits, w->encoded);
        st = w->png ? gp__png_out_rows(w->png, n, w->encoded)
                    : gp__tiff_out_rows(w->tiff, n, w->encoded);
    }
    return st;
}

/* Frees the format's row writer, leaving its file unfinished. */
static void
destroy_format(gp_image_writer *w)
{
    gp__exr_out_destroy(w->exr);
    gp__png_out_destroy(w->png);
    gp__tiff_out_destroy(w->tiff);
    gp__rgbe_out_destroy(w->rgbe);
    gp__pfm_out_destroy(w->pfm);
    w->exr = NULL;
    w->png = NULL;
    w->tiff = NULL;
    w->rgbe = NULL;
    w->pfm = NULL;
}

/* Finishes the format's file (its row writer is freed either way). */
static gp_status
finish_format(gp_image_writer *w)
{
    gp_status st = GP_OK;
    if (w->exr)
        st = gp__exr_out_finish(w->exr);
    else if (w->png)
        st = gp__png_out_finish(w->png);
    else if (w->tiff)
        st = gp__tiff_out_finish(w->tiff);
    /* finishing freed it; RGBE and PFM have nothing to finish */
    w->exr = NULL;
    w->png = NULL;
    w->tiff = NULL;
    destroy_format(w);
    return st;
}

static void
free_writer(gp_image_writer *w)
{
    gp_ctx *ctx = w->ctx;
    gp__free(ctx, w->encoded);
    gp__free(ctx, w);
}

gp_status
gp_image_writer_open(gp_ctx *ctx, const char *path, int32_t width, int32_t height,
                     const gp_write_options *options, gp_image_writer **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !path || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_image_writer_open: bad arguments")
                   : GP_ERR_INVALID_ARG;
    if (width <= 0 || height <= 0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "cannot write an image of %dx%d pixels",
                        (int)width, (int)height);
    gp_write_options o;
    gp_format format = GP_FORMAT_UNKNOWN;
    int bits = 8;
    gp_status st = resolve_options(ctx, path, options, &o, &format, &bits);
    if (st != GP_OK)
        return st;
    gp_image_writer *w = gp__calloc_array(ctx, 1, sizeof *w);
    if (!w)
        return ctx->last_status;
    w->ctx = ctx;
    st = gp__row_sink_init(ctx, path, &w->sink);
    if (st != GP_OK) {
        gp__free(ctx, w);
        return st;
    }
    w->format = format;
    w->width = width;
    w->height = height;
    w->bits = bits;
    w->scale = exp2(o.exposure_stops);
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, path, saved);
    /* The OpenEXR library and libtiff write by path. */
    bool by_path = format == GP_FORMAT_OPENEXR || format == GP_FORMAT_TIFF;
    st = gp__row_sink_begin(&w->sink, height, by_path);
    if (st == GP_OK)
        st = begin_format(w, &o);
    if (st != GP_OK) {
        destroy_format(w);
        gp__row_sink_close(&w->sink, 0, st);
        free_writer(w);
    } else {
        *out = w;
    }
    gp__subject_restore(ctx, saved);
    return st;
}

gp_status
gp_image_writer_write(gp_image_writer *writer, int32_t rows, const float *rgb)
{
    if (!writer)
        return GP_ERR_INVALID_ARG;
    gp_image_writer *w = writer;
    gp_ctx *ctx = w->ctx;
    gp_status st = gp__row_sink_check(&w->sink, "gp_image_writer_write", rows, rgb);
    if (st != GP_OK || rows == 0)
        return st;
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, w->sink.path, saved);
    switch (w->format) {
    case GP_FORMAT_OPENEXR:
        st = gp__exr_out_rows(w->exr, rows, rgb);
        break;
    case GP_FORMAT_RGBE:
        st = gp__rgbe_out_rows(w->rgbe, rows, rgb);
        break;
    case GP_FORMAT_PFM:
        st = gp__pfm_out_rows(w->pfm, rows, rgb);
        break;
    case GP_FORMAT_PNG:
    case GP_FORMAT_TIFF:
        st = write_display(w, rows, rgb);
        break;
    case GP_FORMAT_UNKNOWN:
        break;
    }
    gp__subject_restore(ctx, saved);
    return gp__row_sink_count(&w->sink, rows, st);
}

gp_status
gp_image_writer_close(gp_image_writer *writer, int commit)
{
    if (!writer)
        return commit ? GP_ERR_INVALID_ARG : GP_OK;
    gp_image_writer *w = writer;
    gp_ctx *ctx = w->ctx;
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, w->sink.path, saved);
    gp_status st = commit ? gp__row_sink_complete(&w->sink) : GP_OK;
    if (commit && st == GP_OK)
        st = finish_format(w);
    else
        destroy_format(w);
    st = gp__row_sink_close(&w->sink, commit, st);
    gp__subject_restore(ctx, saved);
    free_writer(w);
    return st;
}

gp_status
gp_image_write(gp_ctx *ctx, const gp_image *image, const char *path,
               const gp_write_options *options)
{
    if (!ctx || !image || !path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_image_write: bad arguments")
                   : GP_ERR_INVALID_ARG;
    /* One path for whole images and strips: the writer takes every row at once. */
    gp_image_writer *w;
    gp_status st = gp_image_writer_open(ctx, path, image->width, image->height, options, &w);
    if (st != GP_OK)
        return st;
    st = gp_image_writer_write(w, image->height, image->rgb);
    gp_status closed = gp_image_writer_close(w, st == GP_OK);
    return st != GP_OK ? st : closed;
}
