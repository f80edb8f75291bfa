/* SPDX-License-Identifier: MIT */
/*
 * The patch sampler of the fit: a page rectangle's pixels in a photo (through the markers'
 * homography), clipped and saturated pixels left out and counted, and a robust mean per channel
 * (the trimmed mean: dust, a scratch or a hot pixel moves it little) with its standard error.
 */
#include "calibration/fit_internal.h"

#include <math.h>
#include <stdlib.h>

int
gp__fit_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The trimmed mean of v[0 .. n) (sorted here) and the standard error of a trimmed mean
 * (Tukey and McLaughlin 1963: the winsorized variance over (1 - 2 trim)^2 n). */
static void
trimmed(double *v, size_t n, double *mean, double *se)
{
    qsort(v, n, sizeof *v, gp__fit_cmp_double);
    size_t cut = (size_t)((double)n * GP__FIT_TRIM);
    if (2 * cut >= n)
        cut = 0;
    double sum = 0;
    for (size_t i = cut; i < n - cut; i++)
        sum += v[i];
    double m = sum / (double)(n - 2 * cut);
    double lo = v[cut], hi = v[n - 1 - cut], ss = 0, wsum = 0;
    for (size_t i = 0; i < n; i++) {
        double w = v[i] < lo ? lo : v[i] > hi ? hi : v[i];
        wsum += w;
    }
    double wmean = wsum / (double)n;
    for (size_t i = 0; i < n; i++) {
        double w = v[i] < lo ? lo : v[i] > hi ? hi : v[i];
        ss += (w - wmean) * (w - wmean);
    }
    double keep = (double)(n - 2 * cut) / (double)n;
    double var = n > 1 ? ss / (double)(n - 1) : 0;
    *mean = m;
    *se = sqrt(var / (keep * keep * (double)n));
}

double
gp__fit_clip_level(const gp_image *photo)
{
    size_t n = (size_t)photo->width * (size_t)photo->height * 3;
    float mx = 0;
    for (size_t i = 0; i < n; i++)
        if (photo->rgb[i] > mx)
            mx = photo->rgb[i];
    return mx > 0 ? (double)mx * (1.0 - 1e-6) : INFINITY;
}

void
gp__fit_sample_rect(const gp_image *photo, const double h[9], const double h_inv[9], double x0,
                    double y0, double x1, double y1, double clip_level, gp__fit_scratch *scratch,
                    gp__fit_sample *out)
{
    out->used = out->clipped = 0;
    for (int c = 0; c < 3; c++)
        out->mean[c] = out->stderr_[c] = NAN;
    /* The rectangle's bounding box in the photo. */
    double cx[4] = {x0, x1, x1, x0}, cy[4] = {y0, y0, y1, y1};
    double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    for (int k = 0; k < 4; k++) {
        double u, v;
        if (!gp__homography_apply(h, cx[k], cy[k], &u, &v))
            return;
        umin = fmin(umin, u);
        umax = fmax(umax, u);
        vmin = fmin(vmin, v);
        vmax = fmax(vmax, v);
    }
    if (!(umax > 0) || !(vmax > 0) || !(umin < photo->width) || !(vmin < photo->height))
        return;
    int32_t i0 = umin < 0 ? 0 : (int32_t)floor(umin), j0 = vmin < 0 ? 0 : (int32_t)floor(vmin);
    int32_t i1 = umax >= photo->width ? photo->width - 1 : (int32_t)floor(umax);
    int32_t j1 = vmax >= photo->height ? photo->height - 1 : (int32_t)floor(vmax);
    /* A regular subset where the box holds more pixels than the scratch. */
    size_t box = (size_t)(i1 - i0 + 1) * (size_t)(j1 - j0 + 1);
    int32_t step = 1;
    while (box / ((size_t)step * (size_t)step) > scratch->capacity)
        step++;
    size_t n = 0;
    for (int32_t j = j0; j <= j1; j += step) {
        for (int32_t i = i0; i <= i1; i += step) {
            double x, y;
            if (!gp__homography_apply(h_inv, i + 0.5, j + 0.5, &x, &y))
                continue;
            if (!(x >= x0 && x < x1 && y >= y0 && y < y1))
                continue;
            const float *px = photo->rgb + ((size_t)j * (size_t)photo->width + (size_t)i) * 3;
            if (px[0] >= clip_level || px[1] >= clip_level || px[2] >= clip_level ||
                !isfinite(px[0]) || !isfinite(px[1]) || !isfinite(px[2])) {
                out->clipped++;
                continue;
            }
            if (n >= scratch->capacity)
                continue;
            for (int c = 0; c < 3; c++)
                scratch->v[c][n] = px[c];
            n++;
        }
    }
    out->used = (int)n;
    if (n == 0)
        return;
    for (int c = 0; c < 3; c++)
        trimmed(scratch->v[c], n, &out->mean[c], &out->stderr_[c]);
}
