/* SPDX-License-Identifier: MIT */
/*
 * The targets of Dong 2012, Eq. 3, the colour table they are computed for, the initial
 * exposures and the exact exposure fit (targets.c). Private to the library; never installed.
 */
#ifndef GP_TARGETS_H
#define GP_TARGETS_H

#include "internal.h"

/* Exposures are kept in [-GP__EXPOSURE_LIMIT, GP__EXPOSURE_LIMIT] stops: beyond it 2^s leaves
 * the range where a target can be told apart from 0 or 1 in float. */
#define GP__EXPOSURE_LIMIT 100.0
/* The sweep's schedule (docs/seen.md): consecutive frames at least this many stops apart (its
 * span at least this times T - 1), a margin above the 0.25 stop at which gp_seen counts two
 * exposures as distinct. Measured by what the frames show (docs/seen.md, candidates 1/16 stop
 * apart): over the eight photographs of the test data 0.28 showed 153 frames at their own
 * exposure, 116 distinct, five photographs meeting the floors; 0.30 150 and 118, six; 0.32
 * 135 and 114, five. */
#define GP__SWEEP_GAP 0.30

/* The targets of Eq. 3 for one colour: y[t * 3 + ch] = min(u[t] h[ch], 1), h = I_h / key. */
void gp__targets(const float h[3], const double *u, int frames, float *y);

/* The initial exposures of gp_init_rule from pass 1's statistics and luminance histogram
 * (hist: GP__LUMA_BINS counts, passes.h). */
void gp__exposures_from(gp_ctx *ctx, const gp_image_stats *stats, const uint64_t *hist,
                        uint64_t hist_total, int frames, gp_init_rule rule, double percentile,
                        double *exposures);

/* The exact least-squares exposure of one frame with the clamp (docs/method.md): minimizes
 * sum_i w_i (a_i - min(u h_i, 1))^2 over u = 2^s, s in [smin, smax]. `order` lists the n
 * samples with h > 0 by decreasing h; w may be NULL (all 1). Returns s. */
double gp__exposure_fit(size_t n, const uint32_t *order, const float *h, const double *w,
                        const float *a, double smin, double smax);

#endif /* GP_TARGETS_H */
