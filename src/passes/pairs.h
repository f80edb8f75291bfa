/* SPDX-License-Identifier: MIT */
/*
 * Colours adjacent in the image whose HDR luminances are in a definite order: what pass 1
 * (gather.c) collects for the order repair (optimize_order.c) and what the inversion rate
 * (measure.c) counts. Private to the library; never installed.
 */
#ifndef GP_PASSES_PAIRS_H
#define GP_PASSES_PAIRS_H

#include "internal.h"

/* Two HDR luminances are in a definite order when they differ by more than this fraction of
 * the larger (docs/design.md, "Measures"): measure.c counts such pairs, optimize_order.c
 * repairs them. */
#define GP__ORDER_THRESHOLD 0.05

typedef struct gp__pairs gp__pairs;
gp_status gp__pairs_create(gp_ctx *ctx, gp__pairs **out);
void gp__pairs_destroy(gp__pairs *pairs);
/* One 4-neighbour pixel pair whose HDR luminances are in a definite order. */
gp_status gp__pairs_add(gp__pairs *pairs, uint32_t darker, uint32_t brighter);

#endif /* GP_PASSES_PAIRS_H */
