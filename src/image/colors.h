/* SPDX-License-Identifier: MIT */
/* The colour table (colors.c): what the optimizer and the measures work on instead of pixels. */
#ifndef GP_IMAGE_COLORS_H
#define GP_IMAGE_COLORS_H

#include "internal.h"

/* The colours the optimization solves: each pixel maps to one. */
typedef struct gp__colors {
    size_t count;
    size_t pixels;
    float *h;       /* count * 3: I_h / key, the mean over the colour's pixels */
    float *mean;    /* count * 3: the mean itself, I_h (NULL where not needed) */
    double *weight; /* count: pixels per colour */
} gp__colors;

void gp__colors_free(gp_ctx *ctx, gp__colors *colors);
/* The n samples (colour * 3 + ch) with h > 0 by decreasing h, for gp__exposure_fit. */
gp_status gp__colors_order(gp_ctx *ctx, const gp__colors *colors, uint32_t **order, size_t *n);

#endif /* GP_IMAGE_COLORS_H */
