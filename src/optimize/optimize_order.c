/* SPDX-License-Identifier: MIT */
/*
 * The order passes of our default method, run once after the last iteration (docs/method.md,
 * "Inversions"): near-equal neighbours in colour take one ink (share_inks), then a local search
 * over 8-bit inks keeps the HDR luminance order of image-neighbour colours (repair_order).
 * Every move is judged on the printed 8-bit ink.
 */
#include "core/index_table.h"
#include "optimize/job.h"
#include "optimize/model.h"
#include "optimize/optimize_order.h"
#include "optimize/targets.h"
#include "passes/pairs.h"

#include <math.h>
#include <string.h>

/* The final ink sharing (share_inks): how many darker colours a colour may take its ink from,
 * and how much more Eq. 1 (relative) it may cost that colour (measured: docs/method.md). */
#define SHARE_WINDOW 32
#define SHARE_TOLERANCE 0.02
/* The order repair (repair_order): how much more Eq. 1 (relative) a colour may pay to keep the
 * luminance order of its image neighbours, the 8-bit steps it tries (1, 2, 4, 8 per channel,
 * both ways), how many passes over the colours, and which pixel pairs count (those of
 * inversion_rate, src/measure/measure.c). Measured: docs/method.md, "Inversions". */
#define REPAIR_TOLERANCE 0.1
#define REPAIR_STEPS 4
#define REPAIR_SWEEPS 3

/* The final ink sharing (docs/method.md, "Inversions"): in order of HDR luminance, a colour
 * takes the ink of one of the SHARE_WINDOW colours just darker than it when that ink's Eq. 1
 * for it is within SHARE_TOLERANCE (relative) of its own ink's; neighbours that the error can
 * hardly tell apart then print one ink (a tie) instead of two in an arbitrary order. */
gp_status
gp__share_inks(gp__job *job, uint8_t *q, const double *s)
{
    size_t count = job->colors.count;
    int dims = job->dims;
    uint32_t *idx = gp__alloc_array(job->ctx, count, sizeof(uint32_t));
    uint32_t *tmp = gp__alloc_array(job->ctx, count, sizeof(uint32_t));
    float *key = gp__alloc_array(job->ctx, count, sizeof(float));
    gp_status st = idx && tmp && key ? GP_OK : job->ctx->last_status;
    if (st == GP_OK) {
        double u[GP__MAX_FRAMES];
        for (int t = 0; t < job->frames; t++)
            u[t] = exp2(s[t]);
        for (size_t c = 0; c < count; c++) {
            idx[c] = (uint32_t)c;
            key[c] = (float)gp_luminance(job->colors.h + c * 3);
        }
        gp__sort_indices(idx, tmp, count, key, false);
        for (size_t r = 1; r < count; r++) {
            size_t c = idx[r];
            float y[3 * GP__MAX_FRAMES], a[3 * GP__MAX_FRAMES];
            gp__targets(job->colors.h + c * 3, u, job->frames, y);
            gp__model_eval_u8(&job->model, q + c * 4, a);
            double own = gp__sq_error(a, y, dims), best = own * (1 + SHARE_TOLERANCE) + 1e-12;
            size_t pick = SIZE_MAX;
            for (size_t k = r > SHARE_WINDOW ? r - SHARE_WINDOW : 0; k < r; k++) {
                const uint8_t *qk = q + (size_t)idx[k] * 4;
                if (memcmp(qk, q + c * 4, 4) == 0) {
                    pick = SIZE_MAX;
                    break;
                }
                gp__model_eval_u8(&job->model, qk, a);
                double e = gp__sq_error(a, y, dims);
                if (e <= best) {
                    best = e;
                    pick = idx[k];
                }
            }
            if (pick != SIZE_MAX)
                memcpy(q + c * 4, q + pick * 4, 4);
        }
    }
    gp__free(job->ctx, idx);
    gp__free(job->ctx, tmp);
    gp__free(job->ctx, key);
    return st;
}

/* One order relation of a colour: `other` should print darker (sign +1) or brighter (-1). */
typedef struct order_edge {
    uint32_t other;
    int32_t sign;
    double weight;
} order_edge;

/* The (pixel pair, frame)s in which a colour printing luminances l[t] contradicts its relations
 * to the colours' current inks (luminances lum). */
static double
order_cost(const float *l, const order_edge *e, size_t ne, const float *lum, int frames)
{
    double cost = 0;
    for (size_t k = 0; k < ne; k++) {
        const float *lo = lum + (size_t)e[k].other * (size_t)frames;
        int bad = 0;
        for (int t = 0; t < frames; t++)
            bad += e[k].sign > 0 ? l[t] < lo[t] : l[t] > lo[t];
        cost += e[k].weight * bad;
    }
    return cost;
}

/* The order repair (docs/method.md, "Inversions"): a local search on exactly what
 * inversion_rate counts. The pairs of colours that are 4-neighbours in the image with HDR
 * luminances more than GP__ORDER_THRESHOLD apart are the relations (weighted by pixel pairs); the
 * colours are visited by increasing HDR luminance, REPAIR_SWEEPS times, and each takes, among
 * its current 8-bit ink, single-channel steps of 1, 2, 4 and 8 from it and its neighbours'
 * inks, the one whose realized luminances contradict the fewest (pixel pair, frame)s against
 * its neighbours' current inks, the lowest Eq. 1 among equals, never more than
 * REPAIR_TOLERANCE (relative) above the Eq. 1 of its ink before the repair. A move is taken
 * only if it lowers the count (or, at an equal count, the colour's Eq. 1), so the inversion
 * count never rises. (A greedy version that looked only at darker, already visited neighbours
 * raised the count twenty-fold: a colour brightened for its darker neighbours inverted against
 * its brighter ones.) */
gp_status
gp__repair_order(gp__job *job, const gp__pairs *pairs, uint8_t *q, const double *s)
{
    gp_ctx *ctx = job->ctx;
    size_t count = job->colors.count;
    int frames = job->frames, dims = job->dims;
    const gp__map pt = pairs->map;
    gp_status st = GP_OK;
    size_t *start = NULL;
    order_edge *edge = NULL;
    uint32_t *idx = NULL, *tmp = NULL;
    float *key = NULL, *lum = NULL;
    uint8_t *q0 = NULL;
    if (st == GP_OK) {
        start = gp__calloc_array(ctx, count + 1, sizeof(size_t));
        edge = gp__alloc_array(ctx, pt.used * 2 + 1, sizeof(order_edge));
        idx = gp__alloc_array(ctx, count, sizeof(uint32_t));
        tmp = gp__alloc_array(ctx, count, sizeof(uint32_t));
        key = gp__alloc_array(ctx, count, sizeof(float));
        lum = gp__alloc_array(ctx, count, (size_t)frames * sizeof(float));
        q0 = gp__alloc_array(ctx, count, 4);
        if (!start || !edge || !idx || !tmp || !key || !lum || !q0)
            st = ctx->last_status;
    }
    if (st == GP_OK) {
        /* the relations of each colour, both ends of every pair */
        for (size_t i = 0; i <= pt.mask; i++)
            if (pt.key[i] != GP__MAP_EMPTY) {
                start[(size_t)(pt.key[i] >> 32) + 1]++;
                start[(size_t)(pt.key[i] & 0xFFFFFFFFu) + 1]++;
            }
        for (size_t c = 0; c < count; c++)
            start[c + 1] += start[c];
        for (size_t i = 0; i <= pt.mask; i++)
            if (pt.key[i] != GP__MAP_EMPTY) {
                uint32_t d = (uint32_t)(pt.key[i] >> 32), b = (uint32_t)(pt.key[i] & 0xFFFFFFFFu);
                edge[start[d]++] = (order_edge){b, -1, (double)pt.value[i]};
                edge[start[b]++] = (order_edge){d, 1, (double)pt.value[i]};
            }
        for (size_t c = count; c > 0; c--)
            start[c] = start[c - 1];
        start[0] = 0;
        float a[3 * GP__MAX_FRAMES];
        for (size_t c = 0; c < count; c++) {
            idx[c] = (uint32_t)c;
            key[c] = (float)gp_luminance(job->colors.h + c * 3);
            gp__model_eval_u8(&job->model, q + c * 4, a);
            for (int t = 0; t < frames; t++)
                lum[c * (size_t)frames + (size_t)t] = (float)gp_luminance(a + t * 3);
        }
        gp__sort_indices(idx, tmp, count, key, false);
        memcpy(q0, q, count * 4); /* the tolerance is against the inks before the repair */
        double u[GP__MAX_FRAMES];
        for (int t = 0; t < frames; t++)
            u[t] = exp2(s[t]);
        const gp__model *m = &job->model;
        for (size_t r = 0; r < count * REPAIR_SWEEPS; r++) {
            size_t c = idx[r % count];
            const order_edge *e = edge + start[c];
            size_t ne = start[c + 1] - start[c];
            float *lc = lum + c * (size_t)frames;
            double cost = order_cost(lc, e, ne, lum, frames);
            if (cost == 0)
                continue;
            float y[3 * GP__MAX_FRAMES], l[GP__MAX_FRAMES];
            gp__targets(job->colors.h + c * 3, u, frames, y);
            gp__model_eval_u8(m, q0 + c * 4, a);
            double limit = gp__sq_error(a, y, dims) * (1 + REPAIR_TOLERANCE) + 1e-12;
            gp__model_eval_u8(m, q + c * 4, a);
            double best_cost = cost, best_err = gp__sq_error(a, y, dims);
            uint8_t best[4], cand[4];
            memcpy(best, q + c * 4, 4);
            size_t steps = 4 * 2 * REPAIR_STEPS;
            for (size_t k = 0; k < steps + ne; k++) {
                if (k < steps) {
                    int ch = (int)(k / (2 * REPAIR_STEPS)), sgn = k % 2 ? -1 : 1;
                    int v = q[c * 4 + (size_t)ch] + sgn * (1 << ((k / 2) % REPAIR_STEPS));
                    if (v < m->qlo[ch] || v > m->qhi[ch])
                        continue;
                    memcpy(cand, q + c * 4, 4);
                    cand[ch] = (uint8_t)v;
                } else {
                    memcpy(cand, q + (size_t)e[k - steps].other * 4, 4);
                }
                gp__model_eval_u8(m, cand, a);
                double err = gp__sq_error(a, y, dims);
                if (err > limit)
                    continue;
                for (int t = 0; t < frames; t++)
                    l[t] = (float)gp_luminance(a + t * 3);
                double cc = order_cost(l, e, ne, lum, frames);
                if (cc < best_cost || (cc == best_cost && err < best_err)) {
                    best_cost = cc;
                    best_err = err;
                    memcpy(best, cand, 4);
                }
            }
            if (memcmp(best, q + c * 4, 4) != 0) {
                memcpy(q + c * 4, best, 4);
                gp__model_eval_u8(m, best, a);
                for (int t = 0; t < frames; t++)
                    lc[t] = (float)gp_luminance(a + t * 3);
            }
        }
    }
    gp__free(ctx, start);
    gp__free(ctx, edge);
    gp__free(ctx, idx);
    gp__free(ctx, tmp);
    gp__free(ctx, key);
    gp__free(ctx, lum);
    gp__free(ctx, q0);
    return st;
}
