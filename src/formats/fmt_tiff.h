/* SPDX-License-Identifier: MIT */
/*
 * TIFF RGB(+extra sample) (fmt_tiff.c): the row writer and the row reader.
 */
#ifndef GP_FORMATS_FMT_TIFF_H
#define GP_FORMATS_FMT_TIFF_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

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

#endif /* GP_FORMATS_FMT_TIFF_H */
