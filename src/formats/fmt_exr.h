/* SPDX-License-Identifier: MIT */
/*
 * OpenEXR (fmt_exr.c reads, fmt_exr_write.c writes): the sniff, the decoder's open and the row
 * writer.
 */
#ifndef GP_FORMATS_FMT_EXR_H
#define GP_FORMATS_FMT_EXR_H

#include "internal.h"
#include "formats/decoder.h"
#include "formats/source.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

bool gp__exr_sniff(const uint8_t *data, size_t size);

/* OpenEXR (fmt_exr_write.c): RGB, ZIP, half or float; `chromaticities` NULL for Rec.709, else
 * the RGB space the pixels are written in. Rows are linear Rec.709, scaled by `scale`. */
typedef struct gp__exr_out gp__exr_out;
gp_status gp__exr_out_begin(gp_ctx *ctx, const char *path, const char *tmp_path, int32_t width,
                            int32_t height, double scale, int half, const float *chromaticities,
                            gp__exr_out **out);
gp_status gp__exr_out_rows(gp__exr_out *x, int32_t rows, const float *rgb);
gp_status gp__exr_out_finish(gp__exr_out *x);
void gp__exr_out_destroy(gp__exr_out *x);

/* Each decoder reads its header from the source, checks it, and fills *out; the source must
 * outlive the rows. Errors are reported naming `path`. */
gp_status gp__exr_open(gp_ctx *ctx, const char *path, const gp__source *src, gp__decoder *out);

#endif /* GP_FORMATS_FMT_EXR_H */
