/* SPDX-License-Identifier: MIT */
/*
 * Pass 2's measures as the rows go by (measure.c).
 */
#ifndef GP_MEASURE_MEASURE_H
#define GP_MEASURE_MEASURE_H

#include "internal.h"
#include "image/colors.h"
#include "measure/shown.h"

/* Two HDR luminances are in a definite order when they differ by more than this fraction of
 * the larger (docs/design.md, "Measures"): the inversion rate (measure.c) counts
 * the pixel pairs it contradicts, pass 1 (gather.c) collects them for the order repair. */
#define GP__ORDER_THRESHOLD 0.05

typedef struct gp__measure gp__measure;

/* What the measures need before the rows: the groups' colours and their inks' appearances
 * (count * 3 frames floats), the exposures and the key. */
typedef struct gp__measure_setup {
    int32_t width, height;
    int frames;
    double key;
    const double *exposures;
    const gp__colors *colors;         /* h, weight per group */
    const float *real;                /* count * 3 frames: each group's printed appearance */
    bool shown_exhaustive;            /* the shown exposures over every candidate (tests) */
    gp__shown_targets *shown_targets; /* the candidates' targets to take where they serve
                                         (gp__shown_use_targets), or NULL; borrowed */
    const float *shown_frames;        /* the image's and the frames' small copies made before
                                         the rows (gp__shown_use_frames), or NULL; borrowed */
} gp__measure_setup;

gp_status gp__measure_begin(gp_ctx *ctx, const gp__measure_setup *setup, gp__measure **out);

/* The next `rows` rows: their pixels and their group ids. */
gp_status gp__measure_rows(gp__measure *m, int32_t rows, const float *rgb, const uint32_t *ids);

/* After the last row: the measures (image_range_stops is the caller's); frees m. */
gp_status gp__measure_end(gp__measure *m, gp_metrics *out);
void gp__measure_abort(gp__measure *m);

#endif /* GP_MEASURE_MEASURE_H */
