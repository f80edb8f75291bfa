/* SPDX-License-Identifier: MIT */
/*
 * Exact k-nearest-neighbour search over appearance vectors (nearest.c), the paper's "ANN
 * search". Private to the library; never installed.
 */
#ifndef GP_NEAREST_H
#define GP_NEAREST_H

#include "internal.h"

/* The most neighbours one query returns. */
#define GP__MAX_NEIGHBOURS 16

typedef struct gp__nn gp__nn;
/* An exact k-nearest-neighbour index over `count` points of `dims` floats (copied). */
gp_status gp__nn_build(gp_ctx *ctx, const float *points, size_t count, int dims, gp__nn **out);
void gp__nn_destroy(gp__nn *nn);
/* The k (<= GP__MAX_NEIGHBOURS) nearest points to q by Euclidean distance, nearest first;
 * returns how many were found (min(k, count)). Thread-safe. */
int gp__nn_query(const gp__nn *nn, const float *q, int k, uint32_t *idx, double *d2);

#endif /* GP_NEAREST_H */
