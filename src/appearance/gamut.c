/* SPDX-License-Identifier: MIT */
/*
 * The ink gamut: a full grid of ink combinations (r, g, b, w) with a Ward BRDF per sample
 * (Dong 2012, Sec. 3.1), and the multilinear blend that gives the BRDF of any ink inside it.
 */
#include "internal.h"
#include "appearance/gamut.h"
#include "checked.h"

#include <math.h>
#include <string.h>

struct gp_gamut {
    gp_ctx *ctx;
    gp_gamut_levels levels;
    size_t count;     /* product of the four level counts */
    gp_ward *samples; /* count entries, index ((ir * nG + ig) * nB + ib) * nW + iw */
};

static gp_status
check_levels(gp_ctx *ctx, const char *path, const gp_gamut_levels *levels)
{
    static const char names[4] = {'r', 'g', 'b', 'w'};
    for (int c = 0; c < 4; c++) {
        int n = levels->count[c];
        if (n < 2 || n > 256)
            return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                            "ink %c has %d levels (a gamut needs 2 to 256 per ink)", names[c], n);
        for (int i = 0; i < n; i++) {
            float x = levels->value[c][i];
            if (!isfinite(x) || x < 0 || x > 255)
                return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                                "ink %c level %d is %g (levels must be in 0-255)", names[c], i,
                                (double)x);
            if (i > 0 && !(x > levels->value[c][i - 1]))
                return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                                "ink %c levels are not strictly increasing (%g after %g)", names[c],
                                (double)x, (double)levels->value[c][i - 1]);
        }
    }
    return GP_OK;
}

gp_status
gp_gamut_create(gp_ctx *ctx, const gp_gamut_levels *levels, gp_gamut **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !levels || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_gamut_create: bad arguments")
                   : GP_ERR_INVALID_ARG;
    gp_status st = check_levels(ctx, "gamut", levels);
    if (st != GP_OK)
        return st;
    size_t count = 1;
    for (int c = 0; c < 4; c++)
        if (!gp__size_mul(count, (size_t)levels->count[c], &count))
            return gp__fail(ctx, GP_ERR_LIMIT, "gamut", "too many samples");
    gp_gamut *g = gp__calloc_array(ctx, 1, sizeof *g);
    if (!g)
        return ctx->last_status;
    g->ctx = ctx;
    g->levels = *levels;
    /* Values past each count are unused; zero them so a copy compares equal. */
    for (int c = 0; c < 4; c++)
        for (int i = levels->count[c]; i < 256; i++)
            g->levels.value[c][i] = 0;
    g->count = count;
    g->samples = gp__calloc_array(ctx, count, sizeof *g->samples);
    if (!g->samples) {
        gp__free(ctx, g);
        return ctx->last_status;
    }
    *out = g;
    return GP_OK;
}

void
gp_gamut_destroy(gp_gamut *gamut)
{
    if (!gamut)
        return;
    gp_ctx *ctx = gamut->ctx;
    gp__free(ctx, gamut->samples);
    gp__free(ctx, gamut);
}

const gp_gamut_levels *
gp_gamut_get_levels(const gp_gamut *gamut)
{
    return &gamut->levels;
}

size_t
gp_gamut_sample_count(const gp_gamut *gamut)
{
    return gamut->count;
}

gp_ward *
gp_gamut_samples(gp_gamut *gamut)
{
    return gamut->samples;
}

const gp_ward *
gp_gamut_samples_const(const gp_gamut *gamut)
{
    return gamut->samples;
}

void
gp_gamut_sample_ink(const gp_gamut *gamut, size_t k, float ink[4])
{
    const gp_gamut_levels *lv = &gamut->levels;
    for (int c = 3; c >= 0; c--) {
        size_t n = (size_t)lv->count[c];
        ink[c] = lv->value[c][k % n];
        k /= n;
    }
}

size_t
gp__gamut_white_sample(const gp_gamut *gamut)
{
    return gp_gamut_sample_count(gamut) - 1;
}

/* The cell [i, i+1] of one axis holding x (clamped into the levels) and the weight of i+1. */
static void
locate(const float *value, int n, float x, int *i, double *t)
{
    if (!(x > value[0])) { /* also catches NaN */
        *i = 0;
        *t = 0;
        return;
    }
    if (x >= value[n - 1]) {
        *i = n - 2;
        *t = 1;
        return;
    }
    int lo = 0, hi = n - 1; /* value[lo] <= x < value[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (value[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    *i = lo;
    *t = ((double)x - value[lo]) / ((double)value[lo + 1] - value[lo]);
}

void
gp_gamut_blend(const gp_gamut *gamut, const float ink[4], gp_blend *out)
{
    const gp_gamut_levels *lv = &gamut->levels;
    int base[4], nodes[4];
    double w[4][2];
    for (int c = 0; c < 4; c++) {
        double t;
        locate(lv->value[c], lv->count[c], ink[c], &base[c], &t);
        /* On a node the axis contributes one sample, so the blend has fewer than 16. */
        if (t <= 0) {
            nodes[c] = 1;
            w[c][0] = 1;
        } else if (t >= 1) {
            base[c] += 1;
            nodes[c] = 1;
            w[c][0] = 1;
        } else {
            nodes[c] = 2;
            w[c][0] = 1 - t;
            w[c][1] = t;
        }
    }
    const size_t nG = (size_t)lv->count[1], nB = (size_t)lv->count[2], nW = (size_t)lv->count[3];
    int count = 0;
    for (int a = 0; a < nodes[0]; a++)
        for (int b = 0; b < nodes[1]; b++)
            for (int c = 0; c < nodes[2]; c++)
                for (int d = 0; d < nodes[3]; d++) {
                    size_t k = (((size_t)(base[0] + a) * nG + (size_t)(base[1] + b)) * nB +
                                (size_t)(base[2] + c)) *
                                   nW +
                               (size_t)(base[3] + d);
                    out->index[count] = (uint32_t)k;
                    out->weight[count] = (float)(w[0][a] * w[1][b] * w[2][c] * w[3][d]);
                    count++;
                }
    out->count = count;
    for (int i = count; i < 16; i++) {
        out->index[i] = 0;
        out->weight[i] = 0;
    }
}
