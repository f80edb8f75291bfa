/* SPDX-License-Identifier: MIT */
/*
 * Radiance RGBE (fmt_rgbe.c reads, fmt_rgbe_write.c writes): the sniff, the decoder's open and the
 * row writer.
 */
#ifndef GP_FORMATS_FMT_RGBE_H
#define GP_FORMATS_FMT_RGBE_H

#include "internal.h"
#include "formats/decoder.h"
#include "formats/source.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

bool gp__rgbe_sniff(const uint8_t *data, size_t size);

/* Radiance RGBE (fmt_rgbe.c), run-length encoded where the width allows. */
typedef struct gp__rgbe_out gp__rgbe_out;
gp_status gp__rgbe_out_begin(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height,
                             double scale, gp__rgbe_out **out);
gp_status gp__rgbe_out_rows(gp__rgbe_out *r, int32_t rows, const float *rgb);
void gp__rgbe_out_destroy(gp__rgbe_out *r);
gp_status gp__rgbe_open(gp_ctx *ctx, const char *path, const gp__source *src, gp__decoder *out);

#endif /* GP_FORMATS_FMT_RGBE_H */
