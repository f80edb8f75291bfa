/* SPDX-License-Identifier: MIT */
/*
 * PFM (fmt_pfm.c): the sniff, the decoder's open and the row writer.
 */
#ifndef GP_FORMATS_FMT_PFM_H
#define GP_FORMATS_FMT_PFM_H

#include "internal.h"
#include "formats/decoder.h"
#include "formats/source.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

bool gp__pfm_sniff(const uint8_t *data, size_t size);

/* PFM (fmt_pfm.c): rows are stored bottom to top, so each is written at its offset: `fp` must
 * seek (the atomic temporary always does). */
typedef struct gp__pfm_out gp__pfm_out;
gp_status gp__pfm_out_begin(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height,
                            double scale, gp__pfm_out **out);
gp_status gp__pfm_out_rows(gp__pfm_out *p, int32_t rows, const float *rgb);
void gp__pfm_out_destroy(gp__pfm_out *p);
gp_status gp__pfm_open(gp_ctx *ctx, const char *path, const gp__source *src, gp__decoder *out);

#endif /* GP_FORMATS_FMT_PFM_H */
