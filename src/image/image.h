/* SPDX-License-Identifier: MIT */
/*
 * The image in memory (image.c): its struct, creation under the limits, the repair of non-finite
 * and negative samples, its rows as a row callback.
 */
#ifndef GP_IMAGE_IMAGE_H
#define GP_IMAGE_IMAGE_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

struct gp_image {
    gp_ctx *ctx;
    int32_t width;
    int32_t height;
    float *rgb; /* width * height * 3 */
    gp_image_info info;
};

/* Rows [y0, y0 + rows) of an image in memory, as a gp_read_rows_fn (image: the gp_image). */
gp_status gp__image_rows(void *image, int32_t y0, int32_t rows, float *rgb);

/* As gp_image_create, with `path` named in any error. */
gp_status gp__image_new(gp_ctx *ctx, const char *path, int64_t width, int64_t height,
                        gp_image **out);

/* Repairs NaN, +Inf and negative samples, counts them in the info and warns once. */
void gp__image_repair(gp_image *image, const char *path);

/* Raises max[c] to the largest finite sample of channel c among `pixels` RGB pixels. */
void gp__channel_max(const float *p, size_t pixels, float max[3]);

/* True if some sample is +Inf. */
bool gp__has_posinf(const float *p, size_t pixels);

/* Sets NaN and negative samples (and -Inf) to 0 and +Inf to max[c], adding each kind to
 * counts[0] (NaN), counts[1] (+Inf), counts[2] (negative). */
void gp__repair_samples(float *p, size_t pixels, const float max[3], uint64_t counts[3]);

/* The rows a strip holds: as many as keep a strip of float RGB near STRIP_BYTES (image.c), at least
 * STRIP_MIN; the same for every path, so the passes do not depend on where rows come from. */
int32_t gp__strip_rows(int32_t width, int32_t height, int frames);

#endif /* GP_IMAGE_IMAGE_H */
