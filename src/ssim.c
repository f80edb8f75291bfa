/* SPDX-License-Identifier: MIT */
/*
 * The structural similarity index (Wang, Bovik, Sheikh and Simoncelli, "Image quality
 * assessment: from error visibility to structural similarity", IEEE TIP 13(4), 2004) with its
 * Gaussian window, as separable filters of the five local moments: along rows, then along
 * columns, each loop over the taps outermost so that the inner loop vectorizes.
 */
#include "perceptual.h"

#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define TAPS (2 * GP__SSIM_RADIUS + 1)
#define MOMENTS 5

int32_t
gp__ssim_mirror(int32_t i, int32_t n)
{
    while (i < 0 || i >= n) {
        if (i < 0)
            i = -i - 1;
        if (i >= n)
            i = 2 * n - i - 1;
    }
    return i;
}

void
gp__ssim_window(float w[TAPS])
{
    double sum = 0, v[TAPS];
    for (int k = 0; k < TAPS; k++) {
        double d = k - GP__SSIM_RADIUS;
        v[k] = exp(-0.5 * d * d / (1.5 * 1.5));
        sum += v[k];
    }
    for (int k = 0; k < TAPS; k++)
        w[k] = (float)(v[k] / sum);
}

void
gp__ssim_filter_row(const float *xr, const float *yr, int32_t width, const float *w, float *buf,
                    float *out, size_t plane)
{
    const int32_t padded = width + 2 * GP__SSIM_RADIUS;
    float *p[MOMENTS];
    for (int m = 0; m < MOMENTS; m++)
        p[m] = buf + (size_t)m * (size_t)padded;
    for (int32_t c = 0; c < padded; c++) {
        int32_t j = gp__ssim_mirror(c - GP__SSIM_RADIUS, width);
        float a = xr[j], b = yr[j];
        p[0][c] = a;
        p[1][c] = b;
        p[2][c] = a * a;
        p[3][c] = b * b;
        p[4][c] = a * b;
    }
    /* the window is symmetric: taps k and TAPS - 1 - k share a weight */
    for (int m = 0; m < MOMENTS; m++) {
        float *o = out + (size_t)m * plane;
        const float wc = w[GP__SSIM_RADIUS], *mid = p[m] + GP__SSIM_RADIUS;
        for (int32_t c = 0; c < width; c++)
            o[c] = wc * mid[c];
        for (int k = 0; k < GP__SSIM_RADIUS; k++) {
            const float wk = w[k], *lo = p[m] + k, *hi = p[m] + TAPS - 1 - k;
            for (int32_t c = 0; c < width; c++)
                o[c] += wk * (lo[c] + hi[c]);
        }
    }
}

void
gp__ssim_map_row(const float *const rows[TAPS], size_t plane, int32_t width, const float *w,
                 float *accbuf, float *out)
{
    const float c1 = 0.01f * 0.01f, c2 = 0.03f * 0.03f;
    float *acc[MOMENTS];
    const float wc = w[GP__SSIM_RADIUS];
    for (int m = 0; m < MOMENTS; m++) {
        acc[m] = accbuf + (size_t)m * (size_t)width;
        const float *s = rows[GP__SSIM_RADIUS] + (size_t)m * plane;
        for (int32_t c = 0; c < width; c++)
            acc[m][c] = wc * s[c];
    }
    for (int k = 0; k < GP__SSIM_RADIUS; k++) {
        const float wk = w[k];
        for (int m = 0; m < MOMENTS; m++) {
            const float *su = rows[k] + (size_t)m * plane;
            const float *sd = rows[TAPS - 1 - k] + (size_t)m * plane;
            float *a = acc[m];
            for (int32_t c = 0; c < width; c++)
                a[c] += wk * (su[c] + sd[c]);
        }
    }
    for (int32_t c = 0; c < width; c++) {
        float ux = acc[0][c], uy = acc[1][c];
        float vx = acc[2][c] - ux * ux, vy = acc[3][c] - uy * uy;
        float vxy = acc[4][c] - ux * uy;
        out[c] =
            ((2 * ux * uy + c1) * (2 * vxy + c2)) / ((ux * ux + uy * uy + c1) * (vx + vy + c2));
    }
}

gp_status
gp__ssim_scratch_create(gp_ctx *ctx, int32_t width, int32_t height, gp__ssim_scratch *out)
{
    out->threads = gp__threads(ctx);
    out->per_thread = (size_t)MOMENTS * ((size_t)width + 2 * GP__SSIM_RADIUS);
    out->rows = gp__alloc_array(ctx, (size_t)width * (size_t)height, MOMENTS * sizeof(float));
    out->bufs = gp__alloc_array(ctx, (size_t)out->threads, out->per_thread * sizeof(float));
    if (!out->rows || !out->bufs) {
        gp__ssim_scratch_free(ctx, out);
        return ctx->last_status;
    }
    return GP_OK;
}

void
gp__ssim_scratch_free(gp_ctx *ctx, gp__ssim_scratch *scratch)
{
    gp__free(ctx, scratch->rows);
    gp__free(ctx, scratch->bufs);
    scratch->rows = NULL;
    scratch->bufs = NULL;
}

gp_status
gp__ssim(gp_ctx *ctx, const float *x, const float *y, int32_t width, int32_t height, float *map,
         double *mean)
{
    gp__ssim_scratch scratch;
    gp_status st = gp__ssim_scratch_create(ctx, width, height, &scratch);
    if (st != GP_OK)
        return st;
    *mean = gp__ssim_with(&scratch, x, y, width, height, map);
    gp__ssim_scratch_free(ctx, &scratch);
    return GP_OK;
}

double
gp__ssim_with(const gp__ssim_scratch *scratch, const float *x, const float *y, int32_t width,
              int32_t height, float *map)
{
    const size_t n = (size_t)width * (size_t)height;
    const int threads = scratch->threads;
    const size_t per_thread = scratch->per_thread;
    float *rows = scratch->rows, *bufs = scratch->bufs;
    float w[TAPS];
    gp__ssim_window(w);
    const int32_t h = height, wd = width;
    const bool crop = width > 2 * GP__SSIM_RADIUS && height > 2 * GP__SSIM_RADIUS;
    const int32_t pad = crop ? GP__SSIM_RADIUS : 0;
    double total = 0;
#pragma omp parallel num_threads(threads) reduction(+ : total)
    {
        int me = 0;
#ifdef _OPENMP
        me = omp_get_thread_num();
#endif
        float *buf = bufs + (size_t)me * per_thread;
#pragma omp for schedule(static)
        for (int32_t r = 0; r < h; r++)
            gp__ssim_filter_row(x + (size_t)r * (size_t)wd, y + (size_t)r * (size_t)wd, wd, w, buf,
                                rows + (size_t)r * (size_t)wd, n);
            /* the implicit barrier: every row is filtered before any column is */
#pragma omp for schedule(static)
        for (int32_t r = 0; r < h; r++) {
            const float *around[TAPS];
            for (int k = 0; k < TAPS; k++)
                around[k] = rows + (size_t)gp__ssim_mirror(r + k - GP__SSIM_RADIUS, h) * (size_t)wd;
            float *out = map + (size_t)r * (size_t)wd;
            gp__ssim_map_row(around, n, wd, w, buf, out);
            if (r >= pad && r < h - pad) {
                double row = 0;
                for (int32_t c = pad; c < wd - pad; c++)
                    row += (double)out[c];
                total += row;
            }
        }
    }
    return total / ((double)(wd - 2 * pad) * (double)(h - 2 * pad));
}
