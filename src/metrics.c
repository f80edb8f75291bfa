/* SPDX-License-Identifier: MIT */
/*
 * What is really printed and how far it is from the target: the realized appearance of any ink
 * (the multilinear blend of the 16 surrounding gamut samples' rows of the appearance table,
 * docs/design.md, "The model"), the exact least-squares exposure fit with the clamp, and the
 * measures of docs/design.md ("Measures") of an ink map against an HDR image.
 */
#include "optimize_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

static int
find_cell(const float *level, int count, float v, float *f, float *df)
{
    int lo = 0, hi = count - 2;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (level[mid] <= v)
            lo = mid;
        else
            hi = mid - 1;
    }
    float span = level[lo + 1] - level[lo];
    *f = (v - level[lo]) / span;
    *df = 1.0f / span;
    return lo;
}

gp_status
gp__model_init(gp_ctx *ctx, const gp_gamut *gamut, const gp_appearance *appearance,
               gp__model *model)
{
    memset(model, 0, sizeof *model);
    if (!gamut || !appearance)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "no gamut or no appearance table");
    const gp_gamut_levels *lv = gp_gamut_get_levels(gamut);
    size_t samples = gp_gamut_sample_count(gamut);
    if (gp_appearance_samples(appearance) != samples)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "the appearance table has %zu samples, the gamut %zu: not its table",
                        gp_appearance_samples(appearance), samples);
    int frames = gp_appearance_frames(appearance);
    if (frames < 1 || frames > GP__MAX_FRAMES)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "%d frames (limit 1..%d)", frames,
                        GP__MAX_FRAMES);
    model->table = gp_appearance_table(appearance);
    model->samples = samples;
    model->frames = frames;
    model->dims = 3 * frames;
    size_t stride = 1;
    for (int c = 3; c >= 0; c--) {
        model->count[c] = lv->count[c];
        model->level[c] = lv->value[c];
        model->stride[c] = stride;
        stride *= (size_t)lv->count[c];
        model->lo[c] = lv->value[c][0];
        model->hi[c] = lv->value[c][lv->count[c] - 1];
        double qlo = ceil((double)model->lo[c]), qhi = floor((double)model->hi[c]);
        model->qlo[c] = qlo < 0 ? 0 : (int)qlo;
        model->qhi[c] = qhi > 255 ? 255 : (int)qhi;
        if (model->qlo[c] > model->qhi[c])
            return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                            "ink channel %d spans %g..%g: no 8-bit value inside", c,
                            (double)model->lo[c], (double)model->hi[c]);
    }
    return GP_OK;
}

void
gp__model_eval(const gp__model *m, const float ink[4], float *out, float *jac)
{
    int dims = m->dims, cell[4];
    float f[4], df[4];
    for (int c = 0; c < 4; c++) {
        float v = ink[c] < m->lo[c] ? m->lo[c] : (ink[c] > m->hi[c] ? m->hi[c] : ink[c]);
        cell[c] = find_cell(m->level[c], m->count[c], v, &f[c], &df[c]);
    }
    size_t base = 0;
    for (int c = 0; c < 4; c++)
        base += (size_t)cell[c] * m->stride[c];
    memset(out, 0, (size_t)dims * sizeof(float));
    if (jac)
        memset(jac, 0, 4 * (size_t)dims * sizeof(float));
    for (int corner = 0; corner < 16; corner++) {
        float w = 1, g[4];
        size_t k = base;
        for (int c = 0; c < 4; c++) {
            int bit = (corner >> (3 - c)) & 1;
            w *= bit ? f[c] : 1 - f[c];
            k += bit ? m->stride[c] : 0;
        }
        if (!jac && w == 0)
            continue;
        const float *row = m->table + k * (size_t)dims;
        for (int d = 0; d < dims; d++)
            out[d] += w * row[d];
        if (!jac)
            continue;
        for (int c = 0; c < 4; c++) {
            /* d w / d ink_c: the other three factors times +-1 / (cell width) */
            float p = (corner >> (3 - c)) & 1 ? df[c] : -df[c];
            for (int o = 0; o < 4; o++)
                if (o != c)
                    p *= (corner >> (3 - o)) & 1 ? f[o] : 1 - f[o];
            g[c] = p;
        }
        for (int c = 0; c < 4; c++) {
            float *jc = jac + (size_t)c * (size_t)dims;
            for (int d = 0; d < dims; d++)
                jc[d] += g[c] * row[d];
        }
    }
    /* The display clips at 1 (glare, docs/seen.md): there the ink's appearance no longer
     * changes with the ink. */
    for (int d = 0; d < dims; d++)
        if (out[d] > 1.0f) {
            out[d] = 1.0f;
            for (int c = 0; jac && c < 4; c++)
                jac[(size_t)c * (size_t)dims + (size_t)d] = 0;
        }
}

void
gp__model_eval_u8(const gp__model *m, const uint8_t ink[4], float *out)
{
    float v[4] = {ink[0], ink[1], ink[2], ink[3]};
    gp__model_eval(m, v, out, NULL);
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

gp_status
gp_metrics_compute(gp_ctx *ctx, const gp_image *image, const gp_gamut *gamut,
                   const gp_appearance *appearance, const gp_inkmap *inkmap,
                   const double *exposures, gp_metrics *out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!image || !inkmap || !exposures || !out)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_metrics_compute: bad arguments");
    /* one definition of the measures: those of an evaluation at the given exposures */
    gp_solution *sol = NULL;
    gp_status st = gp_evaluate(ctx, image, gamut, appearance, inkmap, exposures, &sol);
    if (st != GP_OK)
        return st;
    *out = sol->metrics;
    gp_solution_destroy(sol);
    return GP_OK;
}
