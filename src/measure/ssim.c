/* SPDX-License-Identifier: MIT */
/*
 * The structural similarity index (Wang, Bovik, Sheikh and Simoncelli, "Image quality
 * assessment: from error visibility to structural similarity", IEEE TIP 13(4), 2004) with its
 * Gaussian window, as separable filters of the five local moments: along rows, then along
 * columns, each loop over the taps outermost so that the inner loop vectorizes.
 */
#include "measure/ssim.h"

#include <math.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define TAPS (2 * GP__SSIM_RADIUS + 1)
#if GP__SSIM_RADIUS != 5
#error "gp__ssim_map_row names the window's five pairs of rows"
#endif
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

/* One padded row (width + 2 radius values, mirrored at its ends) filtered by the window. The
 * window is symmetric: taps k and TAPS - 1 - k share a weight; the taps innermost (unrolled), so
 * that each output is summed in registers, in the order of the taps. */
static inline void
row_taps(const float *row, int32_t width, const float *w, float *o)
{
    const float wc = w[GP__SSIM_RADIUS];
    for (int32_t c = 0; c < width; c++) {
        float sum = wc * row[c + GP__SSIM_RADIUS];
        for (int k = 0; k < GP__SSIM_RADIUS; k++)
            sum += w[k] * (row[c + k] + row[c + TAPS - 1 - k]);
        o[c] = sum;
    }
}

GP__WIDE_VECTORS void
gp__ssim_filter_row(const float *xr, const float *yr, int32_t width, const float *w, float *buf,
                    float *out, size_t plane)
{
    const int32_t padded = width + 2 * GP__SSIM_RADIUS;
    float *p[MOMENTS];
    for (int m = 0; m < MOMENTS; m++)
        p[m] = buf + (size_t)m * (size_t)padded;
    /* the row itself in the middle, a loop that vectorizes; mirrored columns at either end */
    for (int32_t j = 0; j < width; j++) {
        float a = xr[j], b = yr[j];
        const int32_t c = j + GP__SSIM_RADIUS;
        p[0][c] = a;
        p[1][c] = b;
        p[2][c] = a * a;
        p[3][c] = b * b;
        p[4][c] = a * b;
    }
    for (int32_t e = 0; e < 2 * GP__SSIM_RADIUS; e++) {
        const int32_t c = e < GP__SSIM_RADIUS ? e : width + e;
        const int32_t j = gp__ssim_mirror(c - GP__SSIM_RADIUS, width);
        float a = xr[j], b = yr[j];
        p[0][c] = a;
        p[1][c] = b;
        p[2][c] = a * a;
        p[3][c] = b * b;
        p[4][c] = a * b;
    }
    for (int m = 0; m < MOMENTS; m++)
        row_taps(p[m], width, w, out + (size_t)m * plane);
}

#define C1 (0.01f * 0.01f)
#define C2 (0.03f * 0.03f)

/* SSIM at a pixel from its five filtered moments: the means of x and y, of x^2, y^2 and x y. */
static inline float
combine(float ux, float uy, float xx, float yy, float xy, float c1, float c2)
{
    float vx = xx - ux * ux, vy = yy - uy * uy;
    float vxy = xy - ux * uy;
    return ((2 * ux * uy + c1) * (2 * vxy + c2)) / ((ux * ux + uy * uy + c1) * (vx + vy + c2));
}

/* One moment along the columns: the window's centre row and its five pairs of rows, summed in
 * the taps' order in registers (as separate restrict pointers the loop vectorizes; an array of
 * them it does not). */
GP__WIDE_VECTORS static void
column_taps(float *restrict out, const float *restrict mid, const float *restrict u0,
            const float *restrict d0, const float *restrict u1, const float *restrict d1,
            const float *restrict u2, const float *restrict d2, const float *restrict u3,
            const float *restrict d3, const float *restrict u4, const float *restrict d4,
            const float *w, int32_t width)
{
    const float wc = w[GP__SSIM_RADIUS], w0 = w[0], w1 = w[1], w2 = w[2], w3 = w[3], w4 = w[4];
    for (int32_t c = 0; c < width; c++) {
        float sum = wc * mid[c];
        sum += w0 * (u0[c] + d0[c]);
        sum += w1 * (u1[c] + d1[c]);
        sum += w2 * (u2[c] + d2[c]);
        sum += w3 * (u3[c] + d3[c]);
        sum += w4 * (u4[c] + d4[c]);
        out[c] = sum;
    }
}

GP__WIDE_VECTORS void
gp__ssim_map_row(const float *const rows[TAPS], size_t plane, int32_t width, const float *w,
                 float *accbuf, float *out)
{
    const float c1 = C1, c2 = C2;
    float *acc[MOMENTS];
    for (int m = 0; m < MOMENTS; m++) {
        const float *r[TAPS];
        for (int k = 0; k < TAPS; k++)
            r[k] = rows[k] + (size_t)m * plane;
        acc[m] = accbuf + (size_t)m * (size_t)width;
        column_taps(acc[m], r[5], r[0], r[10], r[1], r[9], r[2], r[8], r[3], r[7], r[4], r[6], w,
                    width);
    }
    for (int32_t c = 0; c < width; c++)
        out[c] = combine(acc[0][c], acc[1][c], acc[2][c], acc[3][c], acc[4][c], c1, c2);
}

/* The sum of a row of the map in double, in SUM_LANES sums side by side: with one sum each
 * addition waits for the one before (the shown search of courtyard's print took 0.035 s on
 * one thread with one sum, 0.021 s with these; bench/RESULTS.md). */
#define SUM_LANES 8
GP__WIDE_VECTORS static double
row_sum(const float *v, int32_t count)
{
    double lane[SUM_LANES] = {0};
    int32_t c = 0;
    for (; c + SUM_LANES <= count; c += SUM_LANES)
        for (int l = 0; l < SUM_LANES; l++)
            lane[l] += (double)v[c + l];
    for (; c < count; c++)
        lane[0] += (double)v[c];
    double sum = 0;
    for (int l = 0; l < SUM_LANES; l++)
        sum += lane[l];
    return sum;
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
            if (r >= pad && r < h - pad)
                total += row_sum(out + pad, wd - 2 * pad);
        }
    }
    return total / ((double)(wd - 2 * pad) * (double)(h - 2 * pad));
}

/* One image filtered by the window along its rows into tmp, mirrored at the edges, with the
 * arithmetic of gp__ssim_filter_row (the same bits); `row` holds width + 2 radius floats. */
GP__WIDE_VECTORS static void
filter_rows(const float *in, int32_t width, int32_t height, const float *w, float *row, float *tmp)
{
    for (int32_t r = 0; r < height; r++) {
        const float *src = in + (size_t)r * (size_t)width;
        memcpy(row + GP__SSIM_RADIUS, src, (size_t)width * sizeof(float));
        for (int32_t e = 0; e < 2 * GP__SSIM_RADIUS; e++) {
            const int32_t c = e < GP__SSIM_RADIUS ? e : width + e;
            row[c] = src[gp__ssim_mirror(c - GP__SSIM_RADIUS, width)];
        }
        row_taps(row, width, w, tmp + (size_t)r * (size_t)width);
    }
}

/* Row r of rows filtered along the rows (filter_rows), filtered along the columns, with the
 * arithmetic of gp__ssim_map_row (the same bits). */
static void
filter_column_row(const float *rows, int32_t width, int32_t height, int32_t r, const float *w,
                  float *out)
{
    const float *t[TAPS];
    for (int k = 0; k < TAPS; k++)
        t[k] = rows + (size_t)gp__ssim_mirror(r + k - GP__SSIM_RADIUS, height) * (size_t)width;
    column_taps(out, t[5], t[0], t[10], t[1], t[9], t[2], t[8], t[3], t[7], t[4], t[6], w, width);
}

size_t
gp__ssim_reference_floats(int32_t width, int32_t height)
{
    return 2 * (size_t)width * (size_t)height;
}

size_t
gp__ssim_between_floats(int32_t width, int32_t height)
{
    /* the products, their rows filtered, a padded row and a row filtered along the columns;
     * the reference's work is the first three */
    const size_t n = (size_t)width * (size_t)height, w = (size_t)width;
    return 2 * n + 2 * w + 2 * GP__SSIM_RADIUS;
}

void
gp__ssim_reference(const float *x, int32_t width, int32_t height, float *work, float *ref)
{
    const size_t n = (size_t)width * (size_t)height;
    float w[TAPS];
    gp__ssim_window(w);
    float *prod = work, *tmp = prod + n, *row = tmp + n;
    for (int i = 0; i < 2; i++) {
        if (i == 1)
            for (size_t j = 0; j < n; j++)
                prod[j] = x[j] * x[j];
        filter_rows(i == 0 ? x : prod, width, height, w, row, tmp);
        for (int32_t r = 0; r < height; r++)
            filter_column_row(tmp, width, height, r, w,
                              ref + (size_t)i * n + (size_t)r * (size_t)width);
    }
}

GP__WIDE_VECTORS double
gp__ssim_between(const float *xref, const float *x, const float *yref, const float *y,
                 int32_t width, int32_t height, float *work)
{
    const size_t n = (size_t)width * (size_t)height, wd = (size_t)width;
    float w[TAPS];
    gp__ssim_window(w);
    /* the one moment the two do not have alone, x y, filtered along the rows, then a row at a
     * time along the columns and combined with the references' */
    float *prod = work, *tmp = prod + n, *row = tmp + n, *acc = row + wd + 2 * GP__SSIM_RADIUS;
    for (size_t i = 0; i < n; i++)
        prod[i] = x[i] * y[i];
    filter_rows(prod, width, height, w, row, tmp);
    const bool crop = width > 2 * GP__SSIM_RADIUS && height > 2 * GP__SSIM_RADIUS;
    const int32_t pad = crop ? GP__SSIM_RADIUS : 0;
    double total = 0;
    for (int32_t r = pad; r < height - pad; r++) {
        filter_column_row(tmp, width, height, r, w, acc);
        const size_t at = (size_t)r * wd;
        const float *ux = xref + at, *xx = xref + n + at, *uy = yref + at, *yy = yref + n + at;
        for (int32_t c = pad; c < width - pad; c++)
            acc[c] = combine(ux[c], uy[c], xx[c], yy[c], acc[c], C1, C2);
        total += row_sum(acc + pad, width - 2 * pad);
    }
    return total / ((double)(width - 2 * pad) * (double)(height - 2 * pad));
}
