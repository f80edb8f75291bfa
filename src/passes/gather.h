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

/* For a sweep measured before pass 2 (optimize/frames_moved.c): the image averaged over the
 * blocks of `factor` x `factor` pixels of the shown measure's small copies (measure/shown.h),
 * and in each block the groups of up to `per` x `per` pixels, `step` apart from step / 2. */
typedef struct gp__samples {
    int32_t width, height; /* the image's */
    int32_t factor, step, per;
    int32_t bw, bh; /* blocks across and down */
    double *image;  /* bw * bh * 3: the blocks' sums, then (gp__gather's end) their means */
    uint32_t *ids;  /* (bh * per) rows of (bw * per): UINT32_MAX where no pixel is */
} gp__samples;

/* What pass 1 found. */
typedef struct gp__gathered {
    gp_image_stats stats;
    uint64_t *hist; /* GP__LUMA_BINS counts of the non-zero luminances */
    uint64_t hist_total;
    gp__groups *groups;
    gp__pairs *pairs;    /* the adjacent colour pairs, if asked */
    gp__samples samples; /* if asked (samples_per > 0); else all 0 */
} gp__gathered;

/* Reads every row once: statistics, histogram, groups (by ink if inks.read), with want_pairs
 * the 4-neighbour colour pairs of the order repair, and with samples_per > 0 the samples of
 * at most that many pixels per block side. */
gp_status gp__gather(gp_ctx *ctx, const gp__row_source *rows, const gp__ink_source *inks,
                     double bin_stops, bool want_pairs, int32_t samples_per, int frames,
                     gp__gathered *out);
void gp__gathered_free(gp_ctx *ctx, gp__gathered *g);

#endif /* GP_PASSES_GATHER_H */
