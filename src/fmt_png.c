/* SPDX-License-Identifier: MIT */
/* PNG output through libpng: 8 or 16 bits, sRGB-encoded samples with the sRGB chunk. */
#include "internal.h"

#include <png.h>
#include <setjmp.h>
#include <string.h>

/* What libpng's callbacks need to route its messages into our context. */
typedef struct png_sink {
    gp_ctx *ctx;
    const char *path;
    char reason[256];
} png_sink;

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

gp_status
gp__png_write(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height, int samples,
              int bits, const void *pixels)
{
    if ((bits != 8 && bits != 16) || (samples != 3 && samples != 4) || width <= 0 || height <= 0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "PNG: unsupported layout");
    size_t row_bytes;
    if (!gp__size_mul3((size_t)width, (size_t)samples, (size_t)(bits / 8), &row_bytes))
        return gp__fail(ctx, GP_ERR_LIMIT, path, "PNG: row size overflows");
    png_sink sink = {ctx, path, ""};
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
    if (!png)
        return gp__fail(ctx, GP_ERR_NOMEM, path, "PNG: cannot create the writer");
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return gp__fail(ctx, GP_ERR_NOMEM, path, "PNG: cannot create the writer");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return gp__fail(ctx, GP_ERR_IO, path, "PNG: %s", sink.reason);
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, bits,
                 samples == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    if (bits == 16)
        png_set_swap(png); /* our samples are native little-endian; PNG is big-endian */
    const uint8_t *bytes = pixels;
    for (int32_t y = 0; y < height; y++)
        png_write_row(png, bytes + (size_t)y * row_bytes);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return GP_OK;
}
