/* SPDX-License-Identifier: MIT */
/* The image's statistics and luminance histogram (image_stats.c). */
#ifndef GP_IMAGE_IMAGE_STATS_H
#define GP_IMAGE_IMAGE_STATS_H

#include "internal.h"

/* Running sums of gp_image_stats, per row and then in row order, so the result does not
 * depend on how the rows were split. */
typedef struct gp__stats_acc {
    double log_sum, ymax, ymin, sum[3];
    uint64_t pixels;
} gp__stats_acc;

void gp__stats_init(gp__stats_acc *acc);
/* One row's sums alone (`row` is initialized), so rows can be summed in parallel and then
 * merged in row order. */
void gp__stats_row(const float *p, int32_t width, gp__stats_acc *row);
void gp__stats_merge(gp__stats_acc *acc, const gp__stats_acc *row);
void gp__stats_add_rows(gp__stats_acc *acc, const float *rgb, int32_t width, int32_t rows);
void gp__stats_finish(const gp__stats_acc *acc, gp_image_stats *out);

/* The luminance histogram the percentiles come from: one bin per 2^-10 relative step of a
 * float's value (the top bits of its IEEE representation), so no logarithm per pixel and no
 * range known in advance. */
#define GP__LUMA_BINS (1u << 18)

uint32_t gp__luma_bin(double y);

/* The luminance (the bin's geometric middle) below which a fraction p of the counted pixels lie. */
double gp__luma_percentile(const uint64_t *hist, uint64_t total, double p);

#endif /* GP_IMAGE_IMAGE_STATS_H */
