/* SPDX-License-Identifier: MIT */
/*
 * The tables of the report's WebGL viewer: the diffuse and specular responses D(h) and
 * S(alpha, h) of the print's viewing on a dense sweep of half angles, divided by the
 * normalizer of the print's render, so that the shader's rho_d D + rho_s S per gamut sample,
 * blended per pixel, is gp_render_frame at any half angle (report_internal.h).
 */
#include "appearance/gamut.h"
#include "report/webgl_tables.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
/* Half-angle step of the dense sweep, as a fraction of the sharpest lobe's width: linear
 * interpolation between dense frames of a Gaussian lobe exp(-h^2/alpha^2) then errs by at most
 * (alpha/8)^2 / 8 * 2/alpha^2 = 0.4% of its peak. */
#define STEP_PER_ALPHA 0.125
/* The gamut's smallest and largest roughness over every sample and channel. */
static void
alpha_range(const gp_gamut *gamut, double *lo, double *hi)
{
    const gp_ward *w = gp_gamut_samples_const(gamut);
    size_t n = gp_gamut_sample_count(gamut);
    *lo = HUGE_VAL;
    *hi = 0;
    for (size_t k = 0; k < n; k++)
        for (int ch = 0; ch < 3; ch++) {
            double a = w[k].alpha[ch];
            if (a > 0 && isfinite(a)) {
                *lo = a < *lo ? a : *lo;
                *hi = a > *hi ? a : *hi;
            }
        }
    if (!(*hi > 0)) {
        *lo = 0.05;
        *hi = 0.05;
    }
}

/*
 * A 16-sample gamut with the real gamut's roughness range, used only to get an appearance of
 * the dense viewing: gp_appearance_of_ward then interpolates S on the same nodes in log(alpha)
 * as the print's table (the nodes depend only on that range).
 */
static gp_status
probe_gamut(gp_ctx *ctx, double alo, double ahi, gp_gamut **out)
{
    gp_gamut_levels lv;
    memset(&lv, 0, sizeof lv);
    for (int c = 0; c < 4; c++) {
        lv.count[c] = 2;
        lv.value[c][0] = 0;
        lv.value[c][1] = 255;
    }
    gp_status st = gp_gamut_create(ctx, &lv, out);
    if (st != GP_OK)
        return st;
    gp_ward *w = gp_gamut_samples(*out);
    for (size_t k = 0; k < gp_gamut_sample_count(*out); k++)
        for (int ch = 0; ch < 3; ch++) {
            w[k].rho_d[ch] = 0.5f;
            w[k].rho_s[ch] = 0.5f;
            w[k].alpha[ch] = (float)(k % 2 ? ahi : alo);
        }
    return GP_OK;
}

/* The raw (unnormalized) appearance of `ward` in every frame of `a`, frames * 3 into out. */
static void
raw_of_ward(const gp_appearance *a, const gp_ward *ward, float *scratch, double *out)
{
    int frames = gp_appearance_frames(a);
    gp_appearance_of_ward(a, ward, scratch);
    for (int t = 0; t < frames; t++)
        for (int ch = 0; ch < 3; ch++)
            out[t * 3 + ch] = (double)scratch[t * 3 + ch] * gp_appearance_normalizer(a, t);
}

/* Fills dense frames [f0, f0 + n) from one viewing of n frames (raw values; normalized later),
 * and under per-frame normalization their largest raw value over the real gamut in fmax. */
static gp_status
fill_chunk(gp_ctx *ctx, const gp_gamut *gamut, const gp_gamut *pg, const gp_viewing_config *base,
           gp__viewer_tables *vt, int f0, int n, double *raw_d, double *raw_s, double *fmax)
{
    gp_viewing_config c = *base;
    c.frames = n;
    c.half_angles_listed = 1;
    memcpy(c.half_angles_deg, vt->half_deg + f0, (size_t)n * sizeof(double));
    /* One normalizer for the chunk: values are taken back to raw anyway. */
    c.normalize = GP_NORMALIZE_GLOBAL;
    gp_viewing *vw = NULL;
    gp_appearance *ap = NULL;
    float *scratch = NULL;
    double *raw = NULL;
    gp_status st = gp_viewing_create(ctx, &c, &vw);
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, pg, vw, &ap);
    if (st == GP_OK) {
        scratch = gp__alloc_array(ctx, (size_t)n, 3 * sizeof(float));
        raw = gp__alloc_array(ctx, (size_t)n, 3 * sizeof(double));
        if (!scratch || !raw)
            st = ctx->last_status;
    }
    if (st == GP_OK) {
        for (int t = 0; t < n; t++)
            gp_viewing_angles_deg(vw, t, &vt->light_deg[f0 + t], &vt->view_deg[f0 + t]);
        gp_ward w;
        memset(&w, 0, sizeof w);
        for (int ch = 0; ch < 3; ch++) {
            w.rho_d[ch] = 1;
            w.alpha[ch] = (float)exp(vt->log_a0);
        }
        raw_of_ward(ap, &w, scratch, raw);
        memcpy(raw_d + (size_t)f0 * 3, raw, (size_t)n * 3 * sizeof(double));
        for (int i = 0; i < vt->alphas; i++) {
            for (int ch = 0; ch < 3; ch++) {
                w.rho_d[ch] = 0;
                w.rho_s[ch] = 1;
                w.alpha[ch] = (float)exp(vt->log_a0 + i * vt->log_step);
            }
            raw_of_ward(ap, &w, scratch, raw);
            for (int t = 0; t < n; t++)
                for (int ch = 0; ch < 3; ch++)
                    raw_s[((size_t)(f0 + t) * (size_t)vt->alphas + (size_t)i) * 3 + (size_t)ch] =
                        raw[t * 3 + ch];
        }
        /* Per-frame normalization divides each half angle by the white's luminance or the
         * largest value any real sample reaches there, as gp_appearance_compute does for a
         * frame of its own. */
        if (fmax && base->normalize == GP_NORMALIZE_WHITE) {
            const gp_ward *white = gp_gamut_samples_const(gamut) + gp__gamut_white_sample(gamut);
            raw_of_ward(ap, white, scratch, raw);
            for (int t = 0; t < n; t++) {
                float v[3] = {(float)raw[t * 3], (float)raw[t * 3 + 1], (float)raw[t * 3 + 2]};
                fmax[f0 + t] = gp_luminance(v);
            }
        } else if (fmax) {
            const gp_ward *ws = gp_gamut_samples_const(gamut);
            for (size_t k = 0; k < gp_gamut_sample_count(gamut); k++) {
                raw_of_ward(ap, &ws[k], scratch, raw);
                for (int t = 0; t < n; t++)
                    for (int ch = 0; ch < 3; ch++)
                        if (raw[t * 3 + ch] > fmax[f0 + t])
                            fmax[f0 + t] = raw[t * 3 + ch];
            }
        }
    }
    gp__free(ctx, raw);
    gp__free(ctx, scratch);
    gp_appearance_destroy(ap);
    gp_viewing_destroy(vw);
    return st;
}

/* Chooses the dense sweep: every viewing frame on it, the same number of even steps between
 * each two, of at most STEP_PER_ALPHA of the sharpest lobe's width. */
static void
plan_sweep(const gp_viewing *viewing, double alo, gp__viewer_tables *vt)
{
    const int T = gp_viewing_frames(viewing);
    if (T == 1) {
        vt->frames = 1;
        vt->per_frame = 1;
        return;
    }
    double widest = 0;
    for (int t = 0; t + 1 < T; t++) {
        double d =
            gp_viewing_half_angle_deg(viewing, t + 1) - gp_viewing_half_angle_deg(viewing, t);
        widest = d > widest ? d : widest;
    }
    double want = alo * STEP_PER_ALPHA * 180 / PI;
    int m = (int)ceil(widest / want);
    if (m < 1)
        m = 1;
    int mmax = (GP__VIEWER_MAX_FRAMES - 1) / (T - 1);
    if (m > mmax)
        m = mmax;
    vt->per_frame = m;
    vt->frames = m * (T - 1) + 1;
}

/* The dense frames' half angles, once vt->half_deg holds vt->frames values. */
static void
dense_angles(const gp_viewing *viewing, gp__viewer_tables *vt)
{
    const int m = vt->per_frame;
    for (int f = 0; f < vt->frames; f++) {
        int t = f / m, i = f % m;
        double h0 = gp_viewing_half_angle_deg(viewing, t);
        vt->half_deg[f] =
            i == 0 ? h0 : h0 + (gp_viewing_half_angle_deg(viewing, t + 1) - h0) * i / m;
    }
}

gp_status
gp__viewer_tables_compute(gp_ctx *ctx, const gp_gamut *gamut, const gp_viewing *viewing,
                          const gp_appearance *appearance, gp__viewer_tables *out)
{
    memset(out, 0, sizeof *out);
    if (!gamut || !viewing || !appearance ||
        gp_appearance_frames(appearance) != gp_viewing_frames(viewing) ||
        gp_appearance_samples(appearance) != gp_gamut_sample_count(gamut))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "viewer: the appearance table is not of this gamut and viewing");
    double alo, ahi;
    alpha_range(gamut, &alo, &ahi);
    plan_sweep(viewing, alo, out);
    out->alphas = GP__VIEWER_ALPHAS;
    double lo = log(alo), hi = log(ahi);
    if (hi - lo < 1e-6) {
        lo -= 1e-3;
        hi += 1e-3;
    }
    out->log_a0 = lo;
    out->log_step = (hi - lo) / (out->alphas - 1);
    const size_t F = (size_t)out->frames, A = (size_t)out->alphas;
    const gp_viewing_config *base = gp_viewing_get_config(viewing);
    const bool per_frame = base->normalize != GP_NORMALIZE_GLOBAL;
    double *raw_d = gp__alloc_array(ctx, F, 3 * sizeof(double));
    double *raw_s = gp__alloc_array(ctx, F * A, 3 * sizeof(double));
    double *fmax = per_frame ? gp__calloc_array(ctx, F, sizeof(double)) : NULL;
    out->diffuse = gp__alloc_array(ctx, F, 3 * sizeof(float));
    out->spec = gp__alloc_array(ctx, F * A, 3 * sizeof(float));
    out->half_deg = gp__alloc_array(ctx, F, sizeof(double));
    out->light_deg = gp__alloc_array(ctx, F, sizeof(double));
    out->view_deg = gp__alloc_array(ctx, F, sizeof(double));
    gp_gamut *pg = NULL;
    gp_status st = GP_OK;
    if (!raw_d || !raw_s || (per_frame && !fmax) || !out->diffuse || !out->spec ||
        !out->light_deg || !out->view_deg || !out->half_deg)
        st = ctx->last_status;
    if (st == GP_OK)
        dense_angles(viewing, out);
    if (st == GP_OK)
        st = probe_gamut(ctx, alo, ahi, &pg);
    /* A gp_viewing has at most GP_MAX_FRAMES frames, so a long sweep goes in chunks. */
    for (int f0 = 0; st == GP_OK && f0 < out->frames; f0 += GP_MAX_FRAMES) {
        int n = out->frames - f0 < GP_MAX_FRAMES ? out->frames - f0 : GP_MAX_FRAMES;
        st = fill_chunk(ctx, gamut, pg, base, out, f0, n, raw_d, raw_s, fmax);
    }
    if (st == GP_OK) {
        const double global = gp_appearance_normalizer(appearance, 0);
        for (size_t f = 0; f < F; f++) {
            double norm = per_frame ? fmax[f] : global;
            double inv = norm > 0 ? 1.0 / norm : 0;
            for (int ch = 0; ch < 3; ch++)
                out->diffuse[f * 3 + (size_t)ch] = (float)(raw_d[f * 3 + (size_t)ch] * inv);
            for (size_t i = 0; i < A * 3; i++)
                out->spec[f * A * 3 + i] = (float)(raw_s[f * A * 3 + i] * inv);
        }
    }
    gp_gamut_destroy(pg);
    gp__free(ctx, raw_d);
    gp__free(ctx, raw_s);
    gp__free(ctx, fmax);
    if (st != GP_OK)
        gp__viewer_tables_free(ctx, out);
    return st;
}

void
gp__viewer_tables_free(gp_ctx *ctx, gp__viewer_tables *tables)
{
    gp__free(ctx, tables->diffuse);
    gp__free(ctx, tables->spec);
    gp__free(ctx, tables->half_deg);
    gp__free(ctx, tables->light_deg);
    gp__free(ctx, tables->view_deg);
    memset(tables, 0, sizeof *tables);
}

void
gp__viewer_eval(const gp__viewer_tables *vt, const gp_ward *ward, int f, float out[3])
{
    for (int ch = 0; ch < 3; ch++) {
        /* The shader's arithmetic: float, linear in log(alpha) between nodes. */
        float x = (logf(ward->alpha[ch]) - (float)vt->log_a0) / (float)vt->log_step;
        x = x < 0 ? 0 : (x > (float)(vt->alphas - 1) ? (float)(vt->alphas - 1) : x);
        int i = (int)x;
        if (i > vt->alphas - 2)
            i = vt->alphas - 2;
        float u = x - (float)i;
        const float *s0 = vt->spec + ((size_t)f * (size_t)vt->alphas + (size_t)i) * 3;
        float s = s0[ch] * (1 - u) + s0[3 + ch] * u;
        out[ch] = ward->rho_d[ch] * vt->diffuse[(size_t)f * 3 + (size_t)ch] + ward->rho_s[ch] * s;
    }
}
