/* SPDX-License-Identifier: MIT */
/*
 * PNG (fmt_png.c): the row writer.
 */
#ifndef GP_FORMATS_FMT_PNG_H
#define GP_FORMATS_FMT_PNG_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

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

#endif /* GP_FORMATS_FMT_PNG_H */
