/* SPDX-License-Identifier: MIT */
/*
 * Targets (Dong 2012, Eq. 3), the colours' samples in order of brightness and the exact
 * least-squares exposure fit with the clamp over them (docs/method.md), and the initial
 * exposures (Sec. 3.3, "Initialization") from the statistics of pass 1.
 */
#include "optimize/targets.h"
#include "image/image.h"
#include "image/image_stats.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void
gp__targets(const float h[3], const double *u, int frames, float *y)
{
    for (int t = 0; t < frames; t++)
        for (int c = 0; c < 3; c++) {
            double v = u[t] * (double)h[c];
            y[t * 3 + c] = (float)(v < 1 ? v : 1);
        }
}

double
gp__exposure_fit(size_t n, const uint32_t *order, const float *h, const double *w, const float *a,
                 double smin, double smax)
{
    double umin = exp2(smin), umax = exp2(smax);
    if (n == 0)
        return smin > 0 ? smin : (smax < 0 ? smax : 0.0);
    double saa = 0, sah = 0, shh = 0, clamped = 0;
    for (size_t i = 0; i < n; i++) {
        uint32_t j = order[i];
        double wi = w ? w[j / 3] : 1, hi = h[j], ai = a[j];
        saa += wi * ai * ai;
        sah += wi * ai * hi;
        shh += wi * hi * hi;
    }
    double best_cost = DBL_MAX, best_u = umin;
    /* With the k samples of largest h clamped (u h >= 1), the cost is the quadratic
     * clamped + saa - 2 u sah + u^2 shh on u in [1 / h_(k-1), 1 / h_k]: try each piece's
     * minimizer, clamped into the piece and the bounds. */
    for (size_t k = 0; k <= n; k++) {
        double lo = k == 0 ? 0 : 1.0 / (double)h[order[k - 1]];
        double hi = k == n ? DBL_MAX : 1.0 / (double)h[order[k]];
        lo = lo > umin ? lo : umin;
        hi = hi < umax ? hi : umax;
        if (lo <= hi) {
            double u = shh > 0 ? sah / shh : lo;
            u = u < lo ? lo : (u > hi ? hi : u);
            double cost = clamped + saa - 2 * u * sah + u * u * shh;
            if (cost < best_cost) {
                best_cost = cost;
                best_u = u;
            }
        }
        if (k < n) {
            uint32_t j = order[k];
            double wi = w ? w[j / 3] : 1, hj = h[j], aj = a[j];
            clamped += wi * (aj - 1) * (aj - 1);
            saa -= wi * aj * aj;
            sah -= wi * aj * hj;
            shh -= wi * hj * hj;
            if (shh < 0)
                shh = 0;
        }
    }
    return log2(best_u);
}

/* The sweep's ends: the dark percentile's target in the first frame and the bright one's in the
 * last (linear), the fewest stops a frame and the most stops in all (measured on the eight
 * photographs of the test data, docs/seen.md: with the frames placed where the press changes,
 * the virtual press shows about 4 to 6 stops; courtyard asks for 6.74 and shows 20 of its 20
 * frames at their own exposure under a 6-stop cap, 19 under 6.5 or 7; interior, which asks
 * for more, 12 under 6, 11 under 6.5, 13 under 7 with median CIEDE2000 rising from 5.8 to
 * 7.2; the others ask for less than 5 and get the floor of GP__SWEEP_GAP a frame). */
#define SWEEP_DARK 0.05
#define SWEEP_LIGHT 0.9
#define SWEEP_MAX_SPAN 6.0

/* The sweep (docs/seen.md): the dark percentile at SWEEP_DARK in the first frame, the bright one
 * at SWEEP_LIGHT in the last, the span between kept within [GP__SWEEP_GAP (T - 1),
 * SWEEP_MAX_SPAN] stops about its middle, so that every frame is its own exposure and the press
 * is not asked for more than it can show. */
static void
sweep_ends(double key, double ylo, double yhi, int frames, double *first, double *last)
{
    double f = log2(SWEEP_DARK * key / ylo), l = log2(SWEEP_LIGHT * key / yhi);
    double span = f - l, mid = 0.5 * (f + l);
    double lo = GP__SWEEP_GAP * (frames - 1), hi = SWEEP_MAX_SPAN > lo ? SWEEP_MAX_SPAN : lo;
    span = span < lo ? lo : (span > hi ? hi : span);
    *first = mid + 0.5 * span;
    *last = mid - 0.5 * span;
}

void
gp__exposures_from(gp_ctx *ctx, const gp_image_stats *stats, const uint64_t *hist,
                   uint64_t hist_total, int frames, gp_init_rule rule, double percentile,
                   double *exposures)
{
    if (!(stats->y_max > 0) || !(stats->y_min_nonzero > 0)) {
        gp__warn(ctx, NULL, "the image has no pixel above 0: every exposure is 0 stops");
        for (int t = 0; t < frames; t++)
            exposures[t] = 0;
        return;
    }
    double ymin = stats->y_min_nonzero, ymax = stats->y_max;
    if (rule != GP_INIT_MINMAX && ymax > ymin) {
        double p = percentile / 100.0;
        double pmin = gp__luma_percentile(hist, hist_total, p);
        double pmax = gp__luma_percentile(hist, hist_total, 1 - p);
        if (pmax > pmin) {
            ymin = pmin > ymin ? pmin : ymin;
            ymax = pmax < ymax ? pmax : ymax;
        }
    }
    /* Dong 2012, Sec. 3.3: s_min maps the darkest pixel to 0.1, s_max the brightest to 0.9;
     * frame 0 (the mirror direction, the brightest print) gets s_min, the exposure that shows
     * the dark end. The ends are held exactly: s(t) = s_min + t / (T - 1) (s_max - s_min)
     * (the paper's t / T would never reach s_max); one frame gets their mean. */
    double s_first = log2(0.1 * stats->key / ymin), s_last = log2(0.9 * stats->key / ymax);
    if (rule == GP_INIT_SWEEP)
        sweep_ends(stats->key, ymin, ymax, frames, &s_first, &s_last);
    for (int t = 0; t < frames; t++) {
        double f = frames > 1 ? (double)t / (double)(frames - 1) : 0.5;
        double s = s_first + f * (s_last - s_first);
        if (s > GP__EXPOSURE_LIMIT)
            s = GP__EXPOSURE_LIMIT;
        if (s < -GP__EXPOSURE_LIMIT)
            s = -GP__EXPOSURE_LIMIT;
        exposures[t] = s;
    }
}

gp_status
gp_exposures_initial(gp_ctx *ctx, const gp_image *image, int frames, gp_init_rule rule,
                     double percentile, double *exposures, double *key)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!image || !exposures || frames < 1 || frames > GP__MAX_FRAMES)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_exposures_initial: bad arguments (frames %d, limit 1..%d)", frames,
                        GP__MAX_FRAMES);
    if (rule != GP_INIT_MINMAX && rule != GP_INIT_PERCENTILE && rule != GP_INIT_SWEEP)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "unknown initial-exposure rule %d",
                        (int)rule);
    if (rule != GP_INIT_MINMAX && !(percentile > 0 && percentile < 50))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "percentile %g is outside (0, 50)",
                        percentile);
    /* the statistics and histogram of pass 1 (gather.c), so a print's exposures equal these */
    uint64_t *hist = gp__calloc_array(ctx, GP__LUMA_BINS, sizeof(uint64_t));
    if (!hist)
        return ctx->last_status;
    gp__stats_acc acc;
    gp__stats_init(&acc);
    uint64_t total = 0;
    gp__stats_add_rows(&acc, image->rgb, image->width, image->height);
    size_t n = (size_t)image->width * (size_t)image->height;
    for (size_t i = 0; i < n; i++) {
        double y = gp_luminance(image->rgb + i * 3);
        if (y > 0) {
            hist[gp__luma_bin(y)]++;
            total++;
        }
    }
    gp_image_stats stats;
    gp__stats_finish(&acc, &stats);
    if (key)
        *key = stats.key;
    gp__exposures_from(ctx, &stats, hist, total, frames, rule, percentile, exposures);
    gp__free(ctx, hist);
    return GP_OK;
}
