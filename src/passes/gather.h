/* SPDX-License-Identifier: MIT */
/*
 * Pass 1 (gather.c): the rows a pass reads, the strip height, the image's statistics and luminance
 * histogram, and what pass 1 finds.
 */
#ifndef GP_PASSES_GATHER_H
#define GP_PASSES_GATHER_H

#include "internal.h"
#include "passes/groups.h"
#include "passes/pairs.h"

/* Rows of an HDR image, top to bottom: rows [y0, y0 + rows) as linear Rec.709 float RGB. */
typedef struct gp__row_source {
    int32_t width, height;
    gp_read_rows_fn read;
    void *user;
} gp__row_source;

/* Rows of an ink map, top to bottom (NULL read: none). */
typedef struct gp__ink_source {
    gp_read_inks_fn read;
    void *user;
} gp__ink_source;

/* What pass 1 found. */
typedef struct gp__gathered {
    gp_image_stats stats;
    uint64_t *hist; /* GP__LUMA_BINS counts of the non-zero luminances */
    uint64_t hist_total;
    gp__groups *groups;
    gp__pairs *pairs; /* the adjacent colour pairs, if asked */
} gp__gathered;

/* Reads every row once: statistics, histogram, groups (by ink if inks.read), and with
 * want_pairs the 4-neighbour colour pairs of the order repair. */
gp_status gp__gather(gp_ctx *ctx, const gp__row_source *rows, const gp__ink_source *inks,
                     double bin_stops, bool want_pairs, int frames, gp__gathered *out);
void gp__gathered_free(gp_ctx *ctx, gp__gathered *g);

#endif /* GP_PASSES_GATHER_H */
