/* SPDX-License-Identifier: MIT */
/*
 * Declarations shared by the optimization's files (targets.c, nearest.c, metrics.c,
 * optimize.c, optimize_paper.c, report.c, inkmap.c); never installed.
 */
#ifndef GP_OPTIMIZE_INTERNAL_H
#define GP_OPTIMIZE_INTERNAL_H

#include "internal.h"

#define GP__MAX_FRAMES GP_MAX_FRAMES
/* Two HDR luminances are in a definite order when they differ by more than this fraction of
 * the larger (docs/design.md, "Measures"): metrics.c counts such pairs, optimize.c repairs them. */
#define GP__ORDER_THRESHOLD 0.05
#define GP__MAX_NEIGHBOURS 16
/* The sweep's schedule (docs/seen.md): consecutive frames at least this many stops apart (its
 * span at least this times T - 1), a margin above the 0.25 stop at which gp_seen counts two
 * exposures as distinct. */
#define GP__SWEEP_GAP 0.26
/* Exposures are kept in [-GP__EXPOSURE_LIMIT, GP__EXPOSURE_LIMIT] stops: beyond it 2^s leaves
 * the range where a target can be told apart from 0 or 1 in float. */
#define GP__EXPOSURE_LIMIT 100.0

struct gp_inkmap {
    gp_ctx *ctx;
    int32_t width;
    int32_t height;
    uint8_t *data; /* width * height * 4 */
};

/* ---- the realized model (metrics.c) ---- */

/* An appearance table over its gamut's grid: how any ink, between samples too, looks. */
typedef struct gp__model {
    const float *table; /* samples * dims, index k * dims + t * 3 + ch */
    size_t samples;
    int frames;
    int dims; /* 3 T */
    int count[4];
    const float *level[4];
    size_t stride[4];
    float lo[4], hi[4]; /* the ink box of the grid */
    int qlo[4], qhi[4]; /* the 8-bit inks inside it */
} gp__model;

gp_status gp__model_init(gp_ctx *ctx, const gp_gamut *gamut, const gp_appearance *appearance,
                         gp__model *model);
/* The appearance of a (clamped) ink: the multilinear blend of the 16 surrounding samples'
 * rows, dims floats into out; with jac != NULL also d out / d ink, jac[i * dims + d]. */
void gp__model_eval(const gp__model *model, const float ink[4], float *out, float *jac);
void gp__model_eval_u8(const gp__model *model, const uint8_t ink[4], float *out);
/* The appearances of the 16 8-bit inks with channel c at lo[c] or hi[c] (lo[c] <= hi[c] <=
 * lo[c] + 1): corner k (channel c at hi where bit c of k is set) in out[k * dims ..], as
 * gp__model_eval_u8 of each but from one shared blend. scratch: 16 * dims floats. */
void gp__model_eval_box(const gp__model *model, const int lo[4], const int hi[4], float *out,
                        float *scratch);

/* The exact least-squares exposure of one frame with the clamp (docs/method.md): minimizes
 * sum_i w_i (a_i - min(u h_i, 1))^2 over u = 2^s, s in [smin, smax]. `order` lists the n
 * samples with h > 0 by decreasing h; w may be NULL (all 1). Returns s. */
double gp__exposure_fit(size_t n, const uint32_t *order, const float *h, const double *w,
                        const float *a, double smin, double smax);

/* ---- the print as seen (seen.c) ---- */

/* distinct_exposures and monotone of a schedule. */
void gp__seen_schedule(const double *s, int frames, gp_seen *out);

/* ---- colours adjacent in the image, for the order repair (optimize_order.c) ---- */

typedef struct gp__pairs gp__pairs;
gp_status gp__pairs_create(gp_ctx *ctx, gp__pairs **out);
void gp__pairs_destroy(gp__pairs *pairs);
/* One 4-neighbour pixel pair whose HDR luminances are in a definite order. */
gp_status gp__pairs_add(gp__pairs *pairs, uint32_t darker, uint32_t brighter);

/* ---- targets and the colour table (targets.c) ---- */

/* The targets of Eq. 3 for one colour: y[t * 3 + ch] = min(u[t] h[ch], 1), h = I_h / key. */
void gp__targets(const float h[3], const double *u, int frames, float *y);

/* The colours the optimization solves: each pixel maps to one. */
typedef struct gp__colors {
    size_t count;
    size_t pixels;
    float *h;       /* count * 3: I_h / key, the mean over the colour's pixels */
    float *mean;    /* count * 3: the mean itself, I_h (NULL where not needed) */
    double *weight; /* count: pixels per colour */
} gp__colors;

void gp__colors_free(gp_ctx *ctx, gp__colors *colors);
/* The n samples (colour * 3 + ch) with h > 0 by decreasing h, for gp__exposure_fit. */
gp_status gp__colors_order(gp_ctx *ctx, const gp__colors *colors, uint32_t **order, size_t *n);

/* ---- nearest neighbours (nearest.c) ---- */

typedef struct gp__nn gp__nn;
/* An exact k-nearest-neighbour index over `count` points of `dims` floats (copied). */
gp_status gp__nn_build(gp_ctx *ctx, const float *points, size_t count, int dims, gp__nn **out);
void gp__nn_destroy(gp__nn *nn);
/* The k (<= GP__MAX_NEIGHBOURS) nearest points to q by Euclidean distance, nearest first;
 * returns how many were found (min(k, count)). Thread-safe. */
int gp__nn_query(const gp__nn *nn, const float *q, int k, uint32_t *idx, double *d2);

/* ---- the solution and the iteration (optimize.c) ---- */

struct gp_solution {
    gp_ctx *ctx;
    gp_inkmap *inkmap; /* NULL when the inks went out in rows */
    int32_t width, height;
    int frames;
    double exposures[GP__MAX_FRAMES];
    double key;
    gp_metrics metrics;
    gp_timing timing;
    const char *method;
    gp_optimize_config config;
    int exposures_given;
    int iter_count;
    int best;
    double *iter_objective; /* iterations cap */
    double *iter_rmse;
    double *iter_exposures; /* cap * frames */
};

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
} gp__job;

/* Eq. 1 on the colours: sum over colours (weighted by pixels), frames and channels. */
double gp__job_objective(const gp__job *job, const double *s);
/* The paper's ink step and its exposure step (Eq. 7). */
gp_status gp__paper_ink_step(gp__job *job);
void gp__paper_exposure_step(gp__job *job);

/* Seconds on a monotonic clock. */
double gp__seconds(void);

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

/* optimize_order.c: after the last iteration, colours take a just-darker colour's ink when it
 * costs them little (q: the colours' 8-bit inks, s: the exposures)... */
gp_status gp__share_inks(gp__job *job, uint8_t *q, const double *s);
/* ...then a local search keeps the HDR luminance order of image-neighbour colours. */
gp_status gp__repair_order(gp__job *job, const gp__pairs *pairs, uint8_t *q, const double *s);

#endif /* GP_OPTIMIZE_INTERNAL_H */
