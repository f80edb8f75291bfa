/* SPDX-License-Identifier: MIT */
/*
 * Our method's exposure step (docs/method.md): the exact least-squares fit with the clamp per
 * frame, made a monotone schedule between its two ends (pool-adjacent-violators); the sweep holds
 * its ends and keeps what lowers the error as displayed, the other rules move both ends together
 * by the shift that lowers Eq. 1 most (docs/design.md, "Known pitfalls").
 */
#include "optimize/job.h"
#include "optimize/exposure_step.h"
#include "optimize/targets.h"
#include "image/colors.h"

#include <float.h>
#include <math.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Our exposure step's search for the shift of the whole schedule, in stops. */
#define SHIFT_RANGE 3.0
#define SHIFT_STEP 0.5
#define GOLDEN_STEPS 10
/* The ends move at most this far from the initial rule's (stops): the darkest pixel stays at
 * 0.1 / 4 or more in the first frame, the brightest at 0.9 / 4 or more in the last. */
#define MAX_SHIFT 2.0
/* Pool-adjacent-violators: the non-increasing sequence nearest to v[0..n) in least squares. */
static void
isotonic_decreasing(double *v, int n)
{
    double val[GP__MAX_FRAMES], wt[GP__MAX_FRAMES];
    int len[GP__MAX_FRAMES], nb = 0;
    for (int i = 0; i < n; i++) {
        val[nb] = v[i];
        wt[nb] = 1;
        len[nb] = 1;
        nb++;
        while (nb > 1 && val[nb - 2] < val[nb - 1]) {
            double w = wt[nb - 2] + wt[nb - 1];
            val[nb - 2] = (val[nb - 2] * wt[nb - 2] + val[nb - 1] * wt[nb - 1]) / w;
            wt[nb - 2] = w;
            len[nb - 2] += len[nb - 1];
            nb--;
        }
    }
    for (int b = 0, i = 0; b < nb; b++)
        for (int k = 0; k < len[b]; k++)
            v[i++] = val[b];
}

/* The schedule with ends (first, last): the interior frames' fitted exposures made monotone
 * with consecutive frames at least `gap` stops apart (pool-adjacent-violators on s(t) + gap t,
 * which must not rise) and clamped between the ends. The ends must be gap (T - 1) apart. */
static void
schedule(int frames, const double *fit, double first, double last, double gap, double *s)
{
    double sign = first >= last ? 1 : -1;
    /* in sign * s + gap * t the schedule must not rise, from sign * first to hi */
    double top = sign * first, bottom = sign * last + gap * (frames - 1);
    for (int t = 0; t < frames; t++)
        s[t] = sign * fit[t] + gap * t;
    if (frames > 2)
        isotonic_decreasing(s + 1, frames - 2);
    for (int t = 0; t < frames; t++) {
        s[t] = s[t] < bottom ? bottom : (s[t] > top ? top : s[t]);
        s[t] = sign * (s[t] - gap * t);
    }
    s[0] = first;
    s[frames - 1] = last;
}

/* Our exposure step: the exact least-squares fit with the clamp per frame, the schedule made
 * monotone between its two ends, and the ends moved together (the span s(0) - s(T-1) stays
 * the initial one) by the shift that lowers Eq. 1 most, within MAX_SHIFT of the initial ends:
 * a grid of shifts, then a golden-section refinement. Kept only if Eq. 1 does not rise. */
void
gp__exposure_step(gp__job *job)
{
    int frames = job->frames, dims = job->dims;
    const gp__colors *col = &job->colors;
    double fit[GP__MAX_FRAMES];
    /* the frames' fits are independent: with the ink step's shares, several at once */
    int shares = job->fit_scratch ? job->fit_shares : 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(shares) if (shares > 1)
    for (int t = 0; t < frames; t++) {
#ifdef _OPENMP
        int share = omp_get_thread_num();
#else
        int share = 0;
#endif
        float *a = shares > 1 ? job->fit_scratch + (size_t)share * col->count * 3 : job->scratch;
        for (size_t c = 0; c < col->count; c++)
            for (int ch = 0; ch < 3; ch++)
                a[c * 3 + (size_t)ch] = job->real[c * (size_t)dims + (size_t)t * 3 + (size_t)ch];
        fit[t] = gp__exposure_fit(job->order_n, job->order, col->h, col->weight, a,
                                  -GP__EXPOSURE_LIMIT, GP__EXPOSURE_LIMIT);
    }
    double first = job->s[0], last = job->s[frames - 1];
    if (job->sweep_gap > 0) {
        /* the sweep: its ends held, every frame its own exposure */
        double s[GP__MAX_FRAMES];
        schedule(frames, fit, job->s_init[0], job->s_init[frames - 1], job->sweep_gap, s);
        double moved = gp__job_objective_displayed(job, s);
        double stayed = gp__job_objective_displayed(job, job->s);
        if (moved <= stayed)
            memcpy(job->s, s, (size_t)frames * sizeof(double));
        job->shown = moved <= stayed ? moved : stayed;
        return;
    }
    double hi_end = first > last ? first : last, lo_end = first > last ? last : first;
    double s[GP__MAX_FRAMES], best_s[GP__MAX_FRAMES];
    double best = gp__job_objective(job, job->s), best_shift = 0;
    memcpy(best_s, job->s, (size_t)frames * sizeof(double));
    for (int pass = 0; pass < 2; pass++) {
        /* pass 0: shifts of -SHIFT_RANGE..SHIFT_RANGE stops; pass 1: golden section around
         * the best one */
        double a = best_shift - SHIFT_STEP, b = best_shift + SHIFT_STEP;
        int steps = pass == 0 ? 2 * (int)(SHIFT_RANGE / SHIFT_STEP) + 1 : GOLDEN_STEPS;
        double g = 0.5 * (sqrt(5.0) - 1), x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = 0,
               f2 = 0;
        for (int k = 0; k < steps; k++) {
            double d;
            if (pass == 0)
                d = -SHIFT_RANGE + SHIFT_STEP * k;
            else
                d = k == 0 ? x1 : (k == 1 ? x2 : (f1 < f2 ? x1 : x2));
            double total = first + d - job->s_init[0];
            if (hi_end + d > GP__EXPOSURE_LIMIT || lo_end + d < -GP__EXPOSURE_LIMIT ||
                fabs(total) > MAX_SHIFT)
                continue;
            schedule(frames, fit, first + d, last + d, 0, s);
            double f = gp__job_objective(job, s);
            if (f < best) {
                best = f;
                best_shift = d;
                memcpy(best_s, s, (size_t)frames * sizeof(double));
            }
            if (pass == 1) {
                if (k == 0)
                    f1 = f;
                else if (k == 1)
                    f2 = f;
                else if (d == x1) {
                    /* f(x1) < f(x2) was known: the minimum is in [a, x2] */
                    b = x2;
                    x2 = x1;
                    f2 = f;
                    x1 = b - g * (b - a);
                    f1 = DBL_MAX;
                } else {
                    a = x1;
                    x1 = x2;
                    f1 = f;
                    x2 = a + g * (b - a);
                    f2 = DBL_MAX;
                }
            }
        }
    }
    memcpy(job->s, best_s, (size_t)frames * sizeof(double));
}
