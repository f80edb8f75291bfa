/* SPDX-License-Identifier: MIT */
/*
 * Colours adjacent in the image whose HDR luminances are in a definite order: what pass 1
 * (gather.c) collects for the order repair (optimize_order.c) and what the inversion rate
 * (measure.c) counts (pairs.c).
 */
#ifndef GP_PASSES_PAIRS_H
#define GP_PASSES_PAIRS_H

#include "core/index_table.h"
#include "internal.h"

/* Colour pairs adjacent in the image: key = darker << 32 | brighter (by the pixels' HDR
 * luminance), value = how many 4-neighbour pixel pairs. Filled by pass 1 (gather.c) as the rows
 * go by. */
typedef struct gp__pairs {
    gp_ctx *ctx;
    gp__map map;
} gp__pairs;

gp_status gp__pairs_create(gp_ctx *ctx, gp__pairs **out);
void gp__pairs_destroy(gp__pairs *pairs);
/* One 4-neighbour pixel pair whose HDR luminances are in a definite order. */
gp_status gp__pairs_add(gp__pairs *pairs, uint32_t darker, uint32_t brighter);

#endif /* GP_PASSES_PAIRS_H */
