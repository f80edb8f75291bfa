/* SPDX-License-Identifier: MIT */
/*
 * An image's means over square blocks, summed a row at a time (block_means.c): pass 1's for
 * the sweep's small copies (passes/gather.c) and the shown measure's (measure/shown.c) are the
 * same sums in the same order, so the two copies of the image are the same to the bit.
 */
#ifndef GP_IMAGE_BLOCK_MEANS_H
#define GP_IMAGE_BLOCK_MEANS_H

#include "internal.h"

/* One row of width pixels (3 floats each) added to the sums of its blocks of `factor` pixels
 * across (sum: 3 doubles a block, the row's blocks in order): each block's part of the row
 * summed first, in double, then added. */
void gp__block_sums_add_row(const float *rgb, int32_t width, int32_t factor, double *sum);

/* The sums of every block of a width x height image (blocks of factor x factor pixels, fewer at
 * the right and bottom edges; row after row of blocks) into their means. */
void gp__block_sums_to_means(double *sum, int32_t width, int32_t height, int32_t factor);

#endif /* GP_IMAGE_BLOCK_MEANS_H */
