/* SPDX-License-Identifier: MIT */
/*
 * The optimization's job: what the driver (optimize.c), our method's steps (ink_step.c,
 * exposure_step.c), the paper's method (optimize_paper.c) and the order passes
 * (optimize_order.c) work on, and Eq. 1 on it.
 */
#ifndef GP_OPTIMIZE_JOB_H
#define GP_OPTIMIZE_JOB_H

#include "internal.h"
#include "optimize/linalg.h"
#include "optimize/model.h"
#include "optimize/nearest.h"
#include "optimize/srgb_table.h"
#include "image/colors.h"

/* The paper's seed fits its weights to all the neighbours (gp__lstsq). */
_Static_assert(GP__MAX_NEIGHBOURS <= GP__LSTSQ_MAX, "the neighbours exceed gp__lstsq's columns");

/* What one optimization works on. */
typedef struct gp__job {
    gp_ctx *ctx;
    gp__model model;
    gp__colors colors;
    gp__nn *nn;
    int frames, dims, neighbours;
    double key;
    double s[GP__MAX_FRAMES];      /* current exposures */
    double s_init[GP__MAX_FRAMES]; /* the initial ones */
    double s_inks[GP__MAX_FRAMES]; /* those the inks were last solved for (ours) */
    float *ink;                    /* colours * 4: continuous inks (ours) */
    uint8_t *q;                    /* colours * 4: the printed inks */
    float *real;                   /* colours * dims: the printed inks' appearance */
    uint32_t *order;               /* samples by decreasing h (gp__colors_order) */
    size_t order_n;
    float *scratch;       /* colours * 3 floats for the exposure fits */
    float *coarse;        /* coarse_count * dims: a sub-grid's appearance (ours) */
    uint32_t *coarse_idx; /* its samples */
    size_t coarse_count;
    int iteration;    /* 0-based, of the step running */
    double sweep_gap; /* > 0: the sweep's schedule, its ends held, frames this far apart */
    /* fit_shares * colours * 3 floats: the exposure fits of several frames at once (ours) */
    float *fit_scratch;
    int fit_shares;
    /* set by our ink step when the exposures are those it last solved for: nothing changed */
    bool inks_unchanged;
    /* set by our exposure step on the sweep: the error as displayed at the exposures it kept,
     * which it computed to choose them */
    double shown;
} gp__job;

/* Eq. 1 on the colours: sum over colours (weighted by pixels), frames and channels; and the
 * same sum as displayed (sRGB-encoded), what the sweep's inks minimize. */
double gp__job_objective(const gp__job *job, const double *s);
double gp__job_objective_displayed(const gp__job *job, const double *s);

/* The squared distance of two appearance vectors of `dims` values (Eq. 1 of one colour). */
static inline double
gp__sq_error(const float *a, const float *y, int dims)
{
    double e = 0;
    for (int d = 0; d < dims; d++) {
        double v = (double)a[d] - (double)y[d];
        e += v * v;
    }
    return e;
}

/* The squared error as displayed of one colour over its frames: its appearance a encoded here,
 * its targets ey already encoded (each once per solve, not once per candidate ink). */
static inline double
gp__display_error(const gp__srgb_table *tab, const float *a, const float *ey, int dims)
{
    float e = 0;
#pragma omp simd reduction(+ : e)
    for (int d = 0; d < dims; d++) {
        float v = gp__srgb_fast(tab, a[d]) - ey[d];
        e += v * v;
    }
    return (double)e;
}

#endif /* GP_OPTIMIZE_JOB_H */
