/* SPDX-License-Identifier: MIT */
/*
 * The realized model: how any ink, between the gamut's samples too, looks in every frame. The
 * multilinear blend of the 16 surrounding gamut samples' rows of the appearance table
 * (docs/design.md, "The model"), clipped at the display's 1, with its derivative along the four
 * inks for the refinement and a shared blend of the 16 roundings of a continuous ink.
 */
#include "optimize/model.h"
#include "appearance/gamut.h"

#include <math.h>
#include <string.h>

/* The cell of a channel's levels holding v: its lower level's index, where v lies in it (f)
 * and df = d f / d v. */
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
    model->row_of = gp__appearance_rows(appearance);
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

/* Values per run of gp__model_eval's blend (its scratch stays on the stack). */
#define EVAL_BLOCK 32

/* v = a + f (b - a) over n values. */
static void
lerp(const float *restrict a, const float *restrict b, float f, float *restrict v, int n)
{
    for (int i = 0; i < n; i++)
        v[i] = a[i] + f * (b[i] - a[i]);
}

/* As lerp, and g = (b - a) df: the derivative along the channel lerped. */
static void
lerp_diff(const float *restrict a, const float *restrict b, float f, float df, float *restrict v,
          float *restrict g, int n)
{
    for (int i = 0; i < n; i++) {
        float diff = b[i] - a[i];
        v[i] = a[i] + f * diff;
        g[i] = diff * df;
    }
}

/* The 16 samples surrounding an ink (clamped to the grid), corner bit 3 - c channel c's upper
 * level, and where the ink lies in its cell along each channel (f, df as find_cell's). */
static void
cell_corners(const gp__model *m, const float ink[4], size_t sample[16], float f[4], float df[4])
{
    int cell[4];
    for (int c = 0; c < 4; c++) {
        float v = ink[c] < m->lo[c] ? m->lo[c] : (ink[c] > m->hi[c] ? m->hi[c] : ink[c]);
        cell[c] = find_cell(m->level[c], m->count[c], v, &f[c], &df[c]);
    }
    size_t base = 0;
    for (int c = 0; c < 4; c++)
        base += (size_t)cell[c] * m->stride[c];
    for (int corner = 0; corner < 16; corner++) {
        size_t k = base;
        for (int c = 0; c < 4; c++)
            k += (corner >> (3 - c)) & 1 ? m->stride[c] : 0;
        sample[corner] = k;
    }
}

void
gp__model_mark_u8(const gp__model *m, const uint8_t ink[4], uint8_t *needed)
{
    const float v[4] = {ink[0], ink[1], ink[2], ink[3]};
    size_t sample[16];
    float f[4], df[4];
    cell_corners(m, v, sample, f, df);
    for (int corner = 0; corner < 16; corner++)
        needed[sample[corner]] = 1;
}

GP__WIDE_VECTORS void
gp__model_eval(const gp__model *m, const float ink[4], float *out, float *jac)
{
    int dims = m->dims;
    float f[4], df[4];
    size_t sample[16];
    cell_corners(m, ink, sample, f, df);
    /* the 16 surrounding rows */
    const float *row[16];
    for (int corner = 0; corner < 16; corner++)
        row[corner] =
            m->table + (m->row_of ? m->row_of[sample[corner]] : sample[corner]) * (size_t)dims;
    /* The blend is separable: lerp along channel 3, then 2, 1, 0 (15 lerps instead of 16
     * weighted sums). The derivative along a channel is the difference at its own lerp times
     * 1 / (cell width), lerped along the channels reduced after it. Whole runs of values at a
     * time, so that each step is one plain loop the compiler vectorizes. */
    float f0 = f[0], f1 = f[1], f2 = f[2], f3 = f[3];
    for (int d0 = 0; d0 < dims; d0 += EVAL_BLOCK) {
        int n = dims - d0 < EVAL_BLOCK ? dims - d0 : EVAL_BLOCK;
        float v3[8][EVAL_BLOCK], d3[8][EVAL_BLOCK], v2[4][EVAL_BLOCK], d2[4][EVAL_BLOCK];
        float e3[4][EVAL_BLOCK], v1[2][EVAL_BLOCK], d1[2][EVAL_BLOCK], e2[2][EVAL_BLOCK];
        float g3[2][EVAL_BLOCK];
        float *o = out + d0;
        if (!jac) {
            for (int j = 0; j < 8; j++)
                lerp(row[2 * j] + d0, row[2 * j + 1] + d0, f3, v3[j], n);
            for (int j = 0; j < 4; j++)
                lerp(v3[2 * j], v3[2 * j + 1], f2, v2[j], n);
            for (int j = 0; j < 2; j++)
                lerp(v2[2 * j], v2[2 * j + 1], f1, v1[j], n);
            lerp(v1[0], v1[1], f0, o, n);
            /* The display clips at 1 (glare, docs/seen.md) */
            for (int i = 0; i < n; i++)
                o[i] = o[i] > 1.0f ? 1.0f : o[i];
            continue;
        }
        for (int j = 0; j < 8; j++)
            lerp_diff(row[2 * j] + d0, row[2 * j + 1] + d0, f3, df[3], v3[j], d3[j], n);
        for (int j = 0; j < 4; j++) {
            lerp_diff(v3[2 * j], v3[2 * j + 1], f2, df[2], v2[j], d2[j], n);
            lerp(d3[2 * j], d3[2 * j + 1], f2, e3[j], n);
        }
        for (int j = 0; j < 2; j++) {
            lerp_diff(v2[2 * j], v2[2 * j + 1], f1, df[1], v1[j], d1[j], n);
            lerp(d2[2 * j], d2[2 * j + 1], f1, e2[j], n);
            lerp(e3[2 * j], e3[2 * j + 1], f1, g3[j], n);
        }
        float *j0 = jac + d0, *j1 = j0 + dims, *j2 = j1 + dims, *j3 = j2 + dims;
        lerp_diff(v1[0], v1[1], f0, df[0], o, j0, n);
        lerp(d1[0], d1[1], f0, j1, n);
        lerp(e2[0], e2[1], f0, j2, n);
        lerp(g3[0], g3[1], f0, j3, n);
        /* The display clips at 1 (glare, docs/seen.md): there the ink's appearance no longer
         * changes with the ink. */
        for (int i = 0; i < n; i++)
            if (o[i] > 1.0f) {
                o[i] = 1.0f;
                j0[i] = j1[i] = j2[i] = j3[i] = 0;
            }
    }
}

void
gp__model_eval_u8(const gp__model *m, const uint8_t ink[4], float *out)
{
    float v[4] = {ink[0], ink[1], ink[2], ink[3]};
    gp__model_eval(m, v, out, NULL);
}

GP__WIDE_VECTORS void
gp__model_eval_box(const gp__model *m, const int lo[4], const int hi[4], float *out, float *scratch)
{
    int dims = m->dims, cell[4];
    float f[4][2];
    bool one_cell = true;
    for (int c = 0; c < 4; c++) {
        float vl = (float)lo[c], vh = (float)hi[c], df;
        vl = vl < m->lo[c] ? m->lo[c] : (vl > m->hi[c] ? m->hi[c] : vl);
        vh = vh < m->lo[c] ? m->lo[c] : (vh > m->hi[c] ? m->hi[c] : vh);
        cell[c] = find_cell(m->level[c], m->count[c], vl, &f[c][0], &df);
        const float *lv = m->level[c] + cell[c];
        if (vh > lv[1])
            one_cell = false;
        f[c][1] = (vh - lv[0]) / (lv[1] - lv[0]);
    }
    if (!one_cell || m->row_of) {
        /* the two roundings of a channel straddle a grid level (a gamut whose levels are not
         * whole inks), or the table has some samples' rows only: each corner on its own */
        for (int corner = 0; corner < 16; corner++) {
            uint8_t v[4];
            for (int c = 0; c < 4; c++)
                v[c] = (uint8_t)((corner >> c) & 1 ? hi[c] : lo[c]);
            gp__model_eval_u8(m, v, out + (size_t)corner * (size_t)dims);
        }
        return;
    }
    size_t base = 0;
    for (int c = 0; c < 4; c++)
        base += (size_t)cell[c] * m->stride[c];
    /* The multilinear blend is separable: reduce one channel at a time, from the last. With
     * channels 0..n-1 still to reduce, entry (cb << (4 - n)) | qb holds the blend over the
     * reduced channels, cb the cell corner of channels 0..n-1 (channel n-1 its lowest bit) and
     * qb which rounding of channels n..3 (channel n its lowest bit). 16 x 8 differences and
     * 16 x 16 multiply-adds per value, against 16 x 16 x 16 for 16 separate blends. */
    /* four passes: scratch, out, scratch, out */
    float *src = out, *dst = scratch;
    for (int n = 4; n > 0; n--) {
        int c = n - 1, qn = 1 << (4 - n);
        float f0 = f[c][0], f1 = f[c][1];
        for (int cb = 0; cb < 1 << c; cb++)
            for (int qb = 0; qb < qn; qb++) {
                const float *a, *b;
                if (n == 4) {
                    size_t k = base;
                    for (int o = 0; o < 3; o++)
                        k += (cb >> (2 - o)) & 1 ? m->stride[o] : 0;
                    a = m->table + k * (size_t)dims;
                    b = m->table + (k + m->stride[3]) * (size_t)dims;
                } else {
                    a = src + (size_t)((2 * cb) * qn + qb) * (size_t)dims;
                    b = src + (size_t)((2 * cb + 1) * qn + qb) * (size_t)dims;
                }
                float *d0 = dst + (size_t)(cb * 2 * qn + 2 * qb) * (size_t)dims;
                float *d1 = d0 + dims;
#pragma omp simd
                for (int d = 0; d < dims; d++) {
                    float diff = b[d] - a[d];
                    d0[d] = a[d] + f0 * diff;
                    d1[d] = a[d] + f1 * diff;
                }
            }
        float *sw = src;
        src = dst;
        dst = sw;
    }
    /* the display clips at 1, as in gp__model_eval */
    for (size_t i = 0; i < 16 * (size_t)dims; i++)
        out[i] = out[i] > 1.0f ? 1.0f : out[i];
}
