/* SPDX-License-Identifier: MIT */
/*
 * What each frame of a print shows (docs/seen.md): a print that is one picture shows one
 * exposure in every frame, whatever its schedule says. For every candidate exposure e on a
 * grid GP__SHOWN_STEP apart, the frame is adapted to the target at e (the viewer's capped
 * least-squares gain, measured against that target) and scored by SSIM of the display
 * luminance; the shown exposure is the best e. Computed on box-filtered copies at most
 * GP__SHOWN_SIZE pixels on their longer side: the linear image and the linear frames are
 * averaged (the photograph and the print seen from further away), so the measure costs the
 * same at any size.
 */
#include "seen.h"
#include "shown.h"

#include <math.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

struct gp__shown {
    gp_ctx *ctx;
    int32_t width, height, factor, sw, sh;
    int frames;
    const float *real;
    int32_t y_next;
    float *acc;   /* sw * (3 + 3 frames): the block row being summed, image then frames */
    float *small; /* sw * sh * (3 + 3 frames): the blocks' means, per pixel image then frames */
};

void
gp__shown_abort(gp__shown *sh)
{
    if (!sh)
        return;
    gp__free(sh->ctx, sh->acc);
    gp__free(sh->ctx, sh->small);
    gp__free(sh->ctx, sh);
}

gp_status
gp__shown_begin(gp_ctx *ctx, int32_t width, int32_t height, int frames, const float *real,
                gp__shown **out)
{
    *out = NULL;
    gp__shown *sh = gp__calloc_array(ctx, 1, sizeof *sh);
    if (!sh)
        return ctx->last_status;
    sh->ctx = ctx;
    sh->width = width;
    sh->height = height;
    sh->frames = frames;
    sh->real = real;
    int32_t longer = width > height ? width : height;
    sh->factor = (longer + GP__SHOWN_SIZE - 1) / GP__SHOWN_SIZE;
    sh->sw = (width + sh->factor - 1) / sh->factor;
    sh->sh = (height + sh->factor - 1) / sh->factor;
    const size_t per = 3 + 3 * (size_t)frames;
    sh->acc = gp__calloc_array(ctx, (size_t)sh->sw, per * sizeof(float));
    sh->small = gp__alloc_array(ctx, (size_t)sh->sw * (size_t)sh->sh, per * sizeof(float));
    if (!sh->acc || !sh->small) {
        gp__shown_abort(sh);
        return ctx->last_status;
    }
    *out = sh;
    return GP_OK;
}

/* The block row `by` complete: its means into the small copy, the sums cleared. */
static void
flush_row(gp__shown *sh, int32_t by)
{
    const size_t per = 3 + 3 * (size_t)sh->frames;
    const int32_t rows_in = sh->height - by * sh->factor < sh->factor
                                ? sh->height - by * sh->factor
                                : sh->factor;
    for (int32_t bx = 0; bx < sh->sw; bx++) {
        const int32_t cols_in = sh->width - bx * sh->factor < sh->factor
                                    ? sh->width - bx * sh->factor
                                    : sh->factor;
        const float inv = 1.0f / ((float)rows_in * (float)cols_in);
        float *a = sh->acc + (size_t)bx * per;
        float *s = sh->small + ((size_t)by * (size_t)sh->sw + (size_t)bx) * per;
        for (size_t i = 0; i < per; i++)
            s[i] = a[i] * inv;
    }
    memset(sh->acc, 0, (size_t)sh->sw * per * sizeof(float));
}

void
gp__shown_rows(gp__shown *sh, int32_t rows, const float *rgb, const uint32_t *ids)
{
    const size_t per = 3 + 3 * (size_t)sh->frames, dims = 3 * (size_t)sh->frames;
    const int32_t f = sh->factor, width = sh->width;
    for (int32_t r = 0; r < rows; r++) {
        const int32_t y = sh->y_next + r;
        const float *row = rgb + (size_t)r * (size_t)width * 3;
        const uint32_t *row_ids = ids + (size_t)r * (size_t)width;
        /* each block its own sums, added in column order: the same on any number of threads */
#pragma omp parallel for schedule(static) num_threads(gp__threads(sh->ctx)) if (width >= 4096)
        for (int32_t bx = 0; bx < sh->sw; bx++) {
            float *a = sh->acc + (size_t)bx * per;
            const int32_t x1 = (bx + 1) * f < width ? (bx + 1) * f : width;
            for (int32_t x = bx * f; x < x1; x++) {
                const float *p = row + (size_t)x * 3;
                const float *q = sh->real + (size_t)row_ids[x] * dims;
                a[0] += p[0];
                a[1] += p[1];
                a[2] += p[2];
                for (size_t i = 0; i < dims; i++)
                    a[3 + i] += q[i];
            }
        }
        if ((y + 1) % f == 0 || y + 1 == sh->height)
            flush_row(sh, y / f);
    }
    sh->y_next += rows;
}

/* A thread's working memory for scoring candidates of one frame. */
typedef struct scorer {
    const gp__shown *sh;
    const gp__encode_table *tab;
    gp__ssim_scratch ssim;
    float *yt, *yp, *map, *target; /* n, n, n and 3 n floats */
} scorer;

/* The SSIM of frame t adapted to the target at exposure e; -1 when that target is not
 * informative (too few of its pixels are neither black nor white). */
GP__WIDE_VECTORS static double
score(scorer *sc, int t, double e, double key, double gain_cap)
{
    const gp__shown *sh = sc->sh;
    const size_t n = (size_t)sh->sw * (size_t)sh->sh, per = 3 + 3 * (size_t)sh->frames;
    const float u = (float)(exp2(e) / key);
    double pt = 0, pp = 0, middle = 0;
    for (size_t i = 0; i < n; i++) {
        const float *p = sh->small + i * per, *a = p + 3 + (size_t)t * 3;
        float *y = sc->target + i * 3;
        for (int c = 0; c < 3; c++) {
            float v = u * p[c];
            y[c] = v < 1.0f ? v : 1.0f;
        }
        pt += (double)a[0] * y[0] + (double)a[1] * y[1] + (double)a[2] * y[2];
        pp += (double)a[0] * a[0] + (double)a[1] * a[1] + (double)a[2] * a[2];
        sc->yt[i] = gp__display_luminance(sc->tab, y);
        middle += sc->yt[i] > GP__INFORMATIVE_DARK && sc->yt[i] < GP__INFORMATIVE_LIGHT;
    }
    if (middle < GP__INFORMATIVE_SHARE * (double)n)
        return -1;
    double gain = pp > 0 && pt > 0 ? pt / pp : 1.0;
    gain = gain > gain_cap ? gain_cap : gain;
    const float g = (float)gain;
    for (size_t i = 0; i < n; i++) {
        const float *a = sh->small + i * per + 3 + (size_t)t * 3;
        const float shown[3] = {g * a[0], g * a[1], g * a[2]};
        sc->yp[i] = gp__display_luminance(sc->tab, shown);
    }
    return gp__ssim_with(&sc->ssim, sc->yt, sc->yp, sh->sw, sh->sh, sc->map);
}

/* Candidate k of the grid, scored once: memo holds NAN for candidates not yet scored. */
static double
candidate(scorer *sc, double *memo, int k, double first, int t, const gp__shown_frames *fr)
{
    if (isnan(memo[k]))
        memo[k] = score(sc, t, first + k * GP__SHOWN_STEP, fr->key, fr->gain_cap[t]);
    return memo[k];
}

/* The best candidate of frame t: every one, or a grid of every fourth (1/2 stop) and then the
 * neighbours 2 and 1 steps either side of the best. */
static int
search(scorer *sc, double *memo, int count, double first, int t, const gp__shown_frames *fr)
{
    for (int k = 0; k < count; k++)
        memo[k] = NAN;
    const int coarse = fr->exhaustive ? 1 : 4;
    int best = -1;
    double best_v = -1;
    for (int k = 0; k < count; k += coarse) {
        double v = candidate(sc, memo, k, first, t, fr);
        if (v > best_v) {
            best_v = v;
            best = k;
        }
    }
    if (best < 0)
        return -1;
    for (int step = coarse / 2; step >= 1; step /= 2) {
        int centre = best;
        for (int d = -step; d <= step; d += 2 * step) {
            int k = centre + d;
            if (k < 0 || k >= count)
                continue;
            double v = candidate(sc, memo, k, first, t, fr);
            if (v > best_v) {
                best_v = v;
                best = k;
            }
        }
    }
    return best;
}

gp_status
gp__shown_end(gp__shown *sh, const gp__shown_frames *fr, gp_seen *out)
{
    gp_ctx *ctx = sh->ctx;
    const int frames = sh->frames;
    if (sh->y_next != sh->height) {
        gp__shown_abort(sh);
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp__shown_end: rows missing");
    }
    double lo = fr->exposures[0], hi = fr->exposures[0];
    for (int t = 1; t < frames; t++) {
        lo = fr->exposures[t] < lo ? fr->exposures[t] : lo;
        hi = fr->exposures[t] > hi ? fr->exposures[t] : hi;
    }
    const double first = floor((lo - GP__SHOWN_REACH) / GP__SHOWN_STEP) * GP__SHOWN_STEP;
    const int count = (int)ceil((hi + GP__SHOWN_REACH - first) / GP__SHOWN_STEP) + 1;
    const int tasks = gp__threads(ctx) < frames ? gp__threads(ctx) : frames;
    const size_t n = (size_t)sh->sw * (size_t)sh->sh;
    gp__encode_table *tab = gp__alloc_array(ctx, 1, sizeof *tab);
    scorer *sc = gp__calloc_array(ctx, (size_t)tasks, sizeof *sc);
    double *memo = gp__alloc_array(ctx, (size_t)tasks * (size_t)count, sizeof(double));
    gp_status st = tab && sc && memo ? GP_OK : ctx->last_status;
    if (tab)
        gp__encode_table_init(tab);
    for (int i = 0; i < tasks && st == GP_OK; i++) {
        sc[i].sh = sh;
        sc[i].tab = tab;
        st = gp__ssim_scratch_create(ctx, sh->sw, sh->sh, &sc[i].ssim);
        /* one task per frame: each frame's SSIM on its own thread */
        sc[i].ssim.threads = 1;
        sc[i].yt = gp__alloc_array(ctx, n, 6 * sizeof(float));
        if (st == GP_OK && !sc[i].yt)
            st = ctx->last_status;
        if (sc[i].yt) {
            sc[i].yp = sc[i].yt + n;
            sc[i].map = sc[i].yp + n;
            sc[i].target = sc[i].map + n;
        }
    }
    if (st == GP_OK) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(tasks)
        for (int t = 0; t < frames; t++) {
            int me = 0;
#ifdef _OPENMP
            me = omp_get_thread_num();
#endif
            double *mine = memo + (size_t)me * (size_t)count;
            int best = search(&sc[me], mine, count, first, t, fr);
            out->shown_exposure_per_frame[t] =
                best < 0 ? fr->exposures[t] : first + best * GP__SHOWN_STEP;
            out->shown_ssim_per_frame[t] = best < 0 ? 0 : mine[best];
        }
        gp__shown_summary(fr->exposures, frames, out);
    }
    for (int i = 0; sc && i < tasks; i++) {
        gp__ssim_scratch_free(ctx, &sc[i].ssim);
        gp__free(ctx, sc[i].yt);
    }
    gp__free(ctx, sc);
    gp__free(ctx, memo);
    gp__free(ctx, tab);
    gp__shown_abort(sh);
    return st;
}

void
gp__shown_summary(const double *exposures, int frames, gp_seen *out)
{
    int shown = 0, distinct = 1;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int t = 0; t < frames; t++) {
        if (!out->informative_per_frame[t])
            continue;
        const double e = out->shown_exposure_per_frame[t];
        if (fabs(e - exposures[t]) <= GP__SHOWN_TOLERANCE) {
            shown++;
            lo = e < lo ? e : lo;
            hi = e > hi ? e : hi;
        }
        if (t > 0 && out->informative_per_frame[t - 1] &&
            fabs(e - out->shown_exposure_per_frame[t - 1]) >= GP__DISTINCT_STOPS)
            distinct++;
    }
    out->frames_shown = shown;
    out->shown_span_stops = shown ? hi - lo : 0;
    out->shown_distinct = distinct;
}
