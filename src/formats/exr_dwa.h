/* SPDX-License-Identifier: MIT */
/* DWAA/DWAB parts through the C wrapper of OpenEXR's RGBA interface (exr_dwa.c). */
#ifndef GP_FORMATS_EXR_DWA_H
#define GP_FORMATS_EXR_DWA_H

#include "formats/exr_source.h"

typedef struct gp__exr_dwa gp__exr_dwa;
/* Opens the file for the C++ reader: a regular file in place, memory through a temporary file.
 * `width` sizes the decoder's headroom check. */
gp_status gp__exr_dwa_open(gp_ctx *ctx, const char *path, gp__exr_source *s, int64_t width,
                           gp__exr_dwa **out);
/* Decodes rows [y0, y0 + rows) of the data window (from its top, 0-based) into rgb, RGB
 * interleaved, `width` pixels a row; the data window starts at (min_x, min_y). */
gp_status gp__exr_dwa_read(gp__exr_dwa *dwa, const char *path, int32_t min_x, int32_t min_y,
                           int64_t width, int64_t y0, int64_t rows, float *rgb);
void gp__exr_dwa_close(gp__exr_dwa *dwa);

#endif /* GP_FORMATS_EXR_DWA_H */
