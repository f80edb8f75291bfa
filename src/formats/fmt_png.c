/* SPDX-License-Identifier: MIT */
/* PNG output through libpng, row by row: 8 or 16 bits, sRGB-encoded samples with the sRGB chunk.
 * libpng deflates as rows arrive and keeps only the previous row for its filters. */
#include "internal.h"
#include "checked.h"
#include "formats/fmt_png.h"

#include <png.h>
#include <setjmp.h>
#include <string.h>

/* What libpng's callbacks need to route its messages into our context. */
typedef struct png_sink {
    gp_ctx *ctx;
    const char *path;
    char reason[256];
} png_sink;

/* A PNG being written. libpng's errors jump back into whichever of our calls was running, so
 * each call that enters libpng sets its own jump point. */
struct gp__png_out {
    png_sink sink;
    png_structp png;
    png_infop info;
    size_t row_bytes;
};

static void
on_png_error(png_structp png, png_const_charp message)
{
    png_sink *sink = png_get_error_ptr(png);
    snprintf(sink->reason, sizeof sink->reason, "%s", message);
    png_longjmp(png, 1);
}

static void
on_png_warning(png_structp png, png_const_charp message)
{
    png_sink *sink = png_get_error_ptr(png);
    gp__warn(sink->ctx, sink->path, "libpng: %s", message);
}

/* png_write_end behind its own jump point. */
static gp_status
end_png(gp__png_out *p)
{
    if (setjmp(png_jmpbuf(p->png)))
        return gp__fail(p->sink.ctx, GP_ERR_IO, p->sink.path, "PNG: %s", p->sink.reason);
    png_write_end(p->png, p->info);
    return GP_OK;
}

void
gp__png_out_destroy(gp__png_out *p)
{
    if (!p)
        return;
    gp_ctx *ctx = p->sink.ctx;
    if (p->png)
        png_destroy_write_struct(&p->png, p->info ? &p->info : NULL);
    gp__free(ctx, p);
}

gp_status
gp__png_out_begin(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height,
                  int samples, int bits, gp__png_out **out)
{
    *out = NULL;
    if ((bits != 8 && bits != 16) || (samples != 3 && samples != 4) || width <= 0 || height <= 0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "PNG: unsupported layout");
    size_t row_bytes;
    if (!gp__size_mul3((size_t)width, (size_t)samples, (size_t)(bits / 8), &row_bytes))
        return gp__fail(ctx, GP_ERR_LIMIT, path, "PNG: row size overflows");
    gp__png_out *p = gp__calloc_array(ctx, 1, sizeof *p);
    if (!p)
        return ctx->last_status;
    p->sink.ctx = ctx;
    p->sink.path = path;
    p->row_bytes = row_bytes;
    p->png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &p->sink, on_png_error, on_png_warning);
    p->info = p->png ? png_create_info_struct(p->png) : NULL;
    if (!p->info) {
        gp__png_out_destroy(p);
        return gp__fail(ctx, GP_ERR_NOMEM, path, "PNG: cannot create the writer");
    }
    if (setjmp(png_jmpbuf(p->png))) {
        gp_status st = gp__fail(ctx, GP_ERR_IO, path, "PNG: %s", p->sink.reason);
        gp__png_out_destroy(p);
        return st;
    }
    png_init_io(p->png, fp);
    png_set_IHDR(p->png, p->info, (png_uint_32)width, (png_uint_32)height, bits,
                 samples == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(p->png, p->info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(p->png, p->info);
    if (bits == 16)
        png_set_swap(p->png); /* our samples are native little-endian; PNG is big-endian */
    *out = p;
    return GP_OK;
}

void
gp__png_out_set_filter(gp__png_out *p, int filter, int level)
{
    /* Both take effect at the first row: libpng starts its deflate stream there. */
    png_set_filter(p->png, PNG_FILTER_TYPE_BASE, filter);
    png_set_compression_level(p->png, level);
}

gp_status
gp__png_out_rows(gp__png_out *p, int32_t rows, const void *pixels)
{
    if (setjmp(png_jmpbuf(p->png)))
        return gp__fail(p->sink.ctx, GP_ERR_IO, p->sink.path, "PNG: %s", p->sink.reason);
    const uint8_t *bytes = pixels;
    for (int32_t r = 0; r < rows; r++)
        png_write_row(p->png, bytes + (size_t)r * p->row_bytes);
    return GP_OK;
}

gp_status
gp__png_out_finish(gp__png_out *p)
{
    gp_status st = end_png(p);
    gp__png_out_destroy(p);
    return st;
}

gp_status
gp__png_write(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height, int samples,
              int bits, const void *pixels)
{
    gp__png_out *p;
    gp_status st = gp__png_out_begin(ctx, path, fp, width, height, samples, bits, &p);
    if (st != GP_OK)
        return st;
    st = gp__png_out_rows(p, height, pixels);
    if (st != GP_OK) {
        gp__png_out_destroy(p);
        return st;
    }
    return gp__png_out_finish(p);
}
