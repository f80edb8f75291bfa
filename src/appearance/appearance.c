/* SPDX-License-Identifier: MIT */
/*
 * The appearance table A[k][t][ch]: how every gamut sample looks in every frame (Dong 2012,
 * Eq. 2), in the separable form of docs/design.md, "Rendering". Per frame and channel
 *
 *   I = E cos(theta_l) (rho_d / pi + rho_s lobe(alpha; l, v))      the directional light
 *     + rho_d D(t) / pi + rho_s S(alpha, t)                         the ambient
 *
 * where D is the cosine-weighted integral of the ambient (pi L for a uniform one) and S the
 * integral of the lobe times the ambient (L times the lobe's albedo for a uniform one). S is
 * tabulated once per frame on nodes uniform in log(alpha) over the gamut's roughness and
 * interpolated, so the table costs one exponential per sample, frame and channel.
 */
#include "internal.h"
#include "appearance/gamut.h"
#include "appearance/probe.h"
#include "appearance/viewing.h"
#include "appearance/ward.h"

#include <math.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define PI 3.14159265358979323846
/* Node spacing in log(alpha): S varies slowly enough that linear interpolation over 5% steps
 * is exact to about 0.1% (tests/test_appearance.c checks against brute force). */
#define LOG_STEP 0.05
#define MAX_NODES 256
/* Stratified samples (n x n) of the lobe's albedo under uniform ambient. */
#define ALBEDO_SAMPLES 64

struct gp_appearance {
    gp_ctx *ctx;
    size_t samples;
    int frames, capacity;        /* the table has room for capacity frames */
    float *table;                /* rows * frames * 3 */
    size_t rows;                 /* samples, or with row_of the samples computed */
    uint32_t *row_of;            /* NULL, or each sample's row (UINT32_MAX: none) */
    uint32_t *sample_of;         /* with row_of: each row's sample */
    const uint8_t *needed;       /* the samples needed the rows were chosen by (row_of) */
    double alpha_min, alpha_max; /* the gamut's roughness, over every sample and channel */
    double norm[GP_MAX_FRAMES];
    /* the frames' geometry and lighting */
    double l[GP_MAX_FRAMES][3], v[GP_MAX_FRAMES][3];
    double tilt[GP_MAX_FRAMES];
    double e_cos[GP_MAX_FRAMES][3];   /* directional irradiance on the print, E cos(theta_l) */
    double lobe_g[GP_MAX_FRAMES];     /* 1 / (4 pi sqrt(cos ti cos to)) */
    double lobe_tan2[GP_MAX_FRAMES];  /* tan^2 of the frame's half angle */
    double diffuse[GP_MAX_FRAMES][3]; /* D(t) */
    double ambient[3];                /* uniform ambient radiance (no probe) */
    gp__probe *probe;                 /* a copy, or NULL */
    /* S over alpha: node i at alpha = exp(log_a0 + i * log_step) */
    int nodes;
    double log_a0, log_step;
    double *spec; /* nodes * 3 * frames: S(node, ch, t) */
    /* S of one frame's ambient geometry kept from the table made before into this one (a few
     * frames at a time: the sweep's frames share their view, so S is the same in every chunk),
     * for a table of the same nodes and ambient light and no probe */
    double *kept; /* nodes * 3, or NULL */
    double kept_v[3], kept_tilt, kept_ambient[3], kept_a0, kept_step;
    int kept_nodes;
    /* per channel and frame, what rho_d and the lobe are multiplied by */
    double coef_d[3][GP_MAX_FRAMES]; /* (E cos(theta_l) + D(t)) / pi */
    double coef_l[3][GP_MAX_FRAMES]; /* E cos(theta_l) */
};

/* S(alpha, t) computed directly, for one frame. */
static void
spec_exact(const gp_appearance *a, double alpha, int t, double out[3])
{
    if (a->probe) {
        gp__probe_specular(a->probe, alpha, a->v[t], a->tilt[t], out);
        return;
    }
    double h = gp__ward_lobe_albedo(alpha, a->v[t], ALBEDO_SAMPLES);
    for (int c = 0; c < 3; c++)
        out[c] = a->ambient[c] * h;
}

/* The frame whose ambient geometry (view and tilt) frame t repeats, or t itself. */
static int
same_ambient_as(const gp_appearance *a, int t)
{
    for (int u = 0; u < t; u++)
        if (a->tilt[u] == a->tilt[t] && a->v[u][0] == a->v[t][0] && a->v[u][2] == a->v[t][2])
            return u;
    return t;
}

static gp_status
build_spec_table(gp_ctx *ctx, gp_appearance *a, double alpha_min, double alpha_max)
{
    double lo = log(alpha_min), hi = log(alpha_max);
    if (hi - lo < 1e-6) {
        lo -= 1e-3;
        hi += 1e-3;
    }
    int nodes = (int)ceil((hi - lo) / LOG_STEP) + 1;
    if (nodes > MAX_NODES)
        nodes = MAX_NODES;
    a->nodes = nodes;
    a->log_a0 = lo;
    a->log_step = (hi - lo) / (nodes - 1);
    a->spec = gp__alloc_array(ctx, (size_t)nodes * (size_t)a->frames, 3 * sizeof(double));
    if (!a->spec)
        return ctx->last_status;
    int source[GP_MAX_FRAMES], distinct = 0, which[GP_MAX_FRAMES];
    const bool keeps = !a->probe && a->kept && a->kept_nodes == nodes && a->kept_a0 == lo &&
                       a->kept_step == a->log_step &&
                       memcmp(a->kept_ambient, a->ambient, sizeof a->ambient) == 0;
    for (int t = 0; t < a->frames; t++) {
        source[t] = same_ambient_as(a, t);
        const bool kept = keeps && a->tilt[t] == a->kept_tilt && a->v[t][0] == a->kept_v[0] &&
                          a->v[t][2] == a->kept_v[2];
        if (source[t] == t && kept)
            for (int i = 0; i < nodes; i++)
                for (int ch = 0; ch < 3; ch++)
                    a->spec[((size_t)i * 3 + (size_t)ch) * (size_t)a->frames + (size_t)t] =
                        a->kept[(size_t)i * 3 + (size_t)ch];
        else if (source[t] == t)
            which[distinct++] = t;
    }
    const long jobs = (long)nodes * distinct;
#pragma omp parallel for schedule(dynamic, 1) num_threads(gp__threads(ctx))
    for (long job = 0; job < jobs; job++) {
        int i = (int)(job / distinct), t = which[job % distinct];
        double s[3];
        spec_exact(a, exp(a->log_a0 + i * a->log_step), t, s);
        for (int ch = 0; ch < 3; ch++)
            a->spec[((size_t)i * 3 + (size_t)ch) * (size_t)a->frames + (size_t)t] = s[ch];
    }
    for (int i = 0; i < nodes; i++)
        for (int ch = 0; ch < 3; ch++) {
            double *row = a->spec + ((size_t)i * 3 + (size_t)ch) * (size_t)a->frames;
            for (int t = 0; t < a->frames; t++)
                row[t] = row[source[t]];
        }
    /* frame 0's S kept for the next table made into this one */
    if (!a->probe) {
        gp__free(ctx, a->kept);
        a->kept = gp__alloc_array(ctx, (size_t)nodes, 3 * sizeof(double));
        if (!a->kept)
            return ctx->last_status;
        for (int i = 0; i < nodes; i++)
            for (int ch = 0; ch < 3; ch++)
                a->kept[(size_t)i * 3 + (size_t)ch] =
                    a->spec[((size_t)i * 3 + (size_t)ch) * (size_t)a->frames];
        memcpy(a->kept_v, a->v[0], sizeof a->kept_v);
        memcpy(a->kept_ambient, a->ambient, sizeof a->kept_ambient);
        a->kept_tilt = a->tilt[0];
        a->kept_nodes = nodes;
        a->kept_a0 = lo;
        a->kept_step = a->log_step;
    }
    return GP_OK;
}

/* What rho_s multiplies in every frame for a lobe of roughness alpha in channel ch:
 * E cos(theta_l) lobe(alpha; l, v) + S(alpha, t). `spec_direct` (frames values) replaces the
 * node table's S when given. */
static void
spec_frames(const gp_appearance *a, double alpha, int ch, const double *spec_direct, double *m)
{
    const int frames = a->frames;
    if (spec_direct) {
        memcpy(m, spec_direct, (size_t)frames * sizeof(double));
    } else {
        double x = (log(alpha) - a->log_a0) / a->log_step;
        if (x < 0)
            x = 0;
        if (x > a->nodes - 1)
            x = a->nodes - 1;
        int i = (int)x;
        if (i > a->nodes - 2)
            i = a->nodes - 2;
        double f = x - i;
        const double *s0 = a->spec + ((size_t)i * 3 + (size_t)ch) * (size_t)frames;
        const double *s1 = s0 + 3 * (size_t)frames;
        for (int t = 0; t < frames; t++)
            m[t] = s0[t] + (s1[t] - s0[t]) * f;
    }
    const double inv_a2 = 1 / (alpha * alpha);
    const double *cl = a->coef_l[ch];
    for (int t = 0; t < frames; t++) {
        /* Below e^-80 the lobe adds nothing a float can hold. A float exponential is as
         * exact as the float table and several times cheaper than a double one. */
        double x = a->lobe_tan2[t] * inv_a2;
        if (x < 80)
            m[t] += cl[t] * a->lobe_g[t] * (double)expf((float)-x) * inv_a2;
    }
}

/* The un-normalized appearance of channel ch in every frame, into out[t * stride], from the
 * multipliers of spec_frames. */
static void
combine_frames(const gp_appearance *a, double rho_d, double rho_s, int ch, const double *m,
               float *out, size_t stride, double *frame_max)
{
    const double *cd = a->coef_d[ch];
    for (int t = 0; t < a->frames; t++) {
        double v = rho_d * cd[t] + rho_s * m[t];
        out[(size_t)t * stride] = (float)v;
        if (frame_max && v > frame_max[t])
            frame_max[t] = v;
    }
}

/* A small direct-mapped cache of spec_frames per thread: gamuts repeat their roughness (the
 * virtual press's depends on the white level only), and a hit saves every exponential. */
#define CACHE_SLOTS 256
typedef struct spec_cache {
    uint32_t key[CACHE_SLOTS]; /* the float's bits, 0 for an empty slot (alpha > 0) */
    uint8_t ch[CACHE_SLOTS];
    double *m; /* CACHE_SLOTS * frames */
} spec_cache;

static const double *
cached_spec(const gp_appearance *a, spec_cache *c, float alpha, int ch)
{
    uint32_t bits;
    memcpy(&bits, &alpha, sizeof bits);
    uint32_t slot = ((bits * 2654435761u) >> 24 ^ (uint32_t)ch * 97u) & (CACHE_SLOTS - 1);
    double *m = c->m + (size_t)slot * (size_t)a->frames;
    if (c->key[slot] != bits || c->ch[slot] != ch) {
        spec_frames(a, alpha, ch, NULL, m);
        c->key[slot] = bits;
        c->ch[slot] = (uint8_t)ch;
    }
    return m;
}

static gp_status
setup_frames(gp_ctx *ctx, gp_appearance *a, const gp_viewing *viewing)
{
    const gp_viewing_config *c = gp_viewing_get_config(viewing);
    for (int t = 0; t < a->frames; t++) {
        double tl, tv;
        gp_viewing_angles_deg(viewing, t, &tl, &tv);
        tl *= PI / 180;
        tv *= PI / 180;
        a->l[t][0] = sin(tl);
        a->l[t][1] = 0;
        a->l[t][2] = cos(tl);
        a->v[t][0] = sin(tv);
        a->v[t][1] = 0;
        a->v[t][2] = cos(tv);
        a->tilt[t] = gp__viewing_tilt(viewing, t);
        for (int ch = 0; ch < 3; ch++)
            a->e_cos[t][ch] = c->light_rgb[ch] * a->l[t][2];
        double ci = a->l[t][2], co = a->v[t][2];
        a->lobe_g[t] = ci > 0 && co > 0 ? 1 / (4 * PI * sqrt(ci * co)) : 0;
        /* In the plane the half vector's polar angle is the mean of the two angles. */
        double th = 0.5 * (tl + tv);
        a->lobe_tan2[t] = tan(th) * tan(th);
    }
    const gp__probe *probe = gp__viewing_probe(viewing);
    if (!probe) {
        for (int ch = 0; ch < 3; ch++)
            a->ambient[ch] = c->ambient_ratio * c->ambient_rgb[ch];
        for (int t = 0; t < a->frames; t++)
            for (int ch = 0; ch < 3; ch++)
                a->diffuse[t][ch] = PI * a->ambient[ch];
    } else {
        gp_status st = gp__probe_copy(ctx, probe, &a->probe);
        /* D(t) depends on the tilt only: once per distinct tilt (one in the light scenario). */
        double tilts[GP_MAX_FRAMES], d[GP_MAX_FRAMES][3];
        int which[GP_MAX_FRAMES], distinct = 0;
        for (int t = 0; t < a->frames; t++) {
            int u = 0;
            while (u < distinct && tilts[u] != a->tilt[t])
                u++;
            if (u == distinct)
                tilts[distinct++] = a->tilt[t];
            which[t] = u;
        }
        if (st == GP_OK)
            st = gp__probe_diffuse(a->probe, tilts, distinct, d);
        if (st != GP_OK)
            return st;
        for (int t = 0; t < a->frames; t++)
            memcpy(a->diffuse[t], d[which[t]], sizeof d[0]);
    }
    for (int t = 0; t < a->frames; t++)
        for (int ch = 0; ch < 3; ch++) {
            a->coef_d[ch][t] = (a->e_cos[t][ch] + a->diffuse[t][ch]) / PI;
            a->coef_l[ch][t] = a->e_cos[t][ch];
        }
    return GP_OK;
}

gp_status
gp_appearance_compute(gp_ctx *ctx, const gp_gamut *gamut, const gp_viewing *viewing,
                      gp_appearance **out)
{
    if (out)
        *out = NULL;
    gp_status st = gp__appearance_compute_some(ctx, gamut, viewing, NULL, out);
    if (st != GP_OK && out) {
        gp_appearance_destroy(*out);
        *out = NULL;
    }
    return st;
}

/* The rows of the samples needed[k] set and the white's, numbered in order (row_of NULL: every
 * sample's), and each row's sample (sample_of, with row_of); their count. */
static size_t
rows_of(const uint8_t *needed, size_t samples, size_t white_k, uint32_t *row_of,
        uint32_t *sample_of)
{
    size_t rows = 0;
    for (size_t k = 0; k < samples; k++) {
        const bool kept = !needed || needed[k] || k == white_k;
        if (row_of)
            row_of[k] = kept ? (uint32_t)rows : UINT32_MAX;
        if (row_of && kept)
            sample_of[rows] = (uint32_t)k;
        rows += kept;
    }
    return rows;
}

/* The gamut's range of roughness, every sample's checked (> 0 and finite). */
static gp_status
alpha_range(gp_ctx *ctx, const gp_gamut *gamut, double *amin, double *amax)
{
    const gp_ward *w = gp_gamut_samples_const(gamut);
    const size_t samples = gp_gamut_sample_count(gamut);
    *amin = HUGE_VAL;
    *amax = 0;
    for (size_t k = 0; k < samples; k++)
        for (int ch = 0; ch < 3; ch++) {
            double x = w[k].alpha[ch];
            if (!(x > 0) || !isfinite(x))
                return gp__fail(ctx, GP_ERR_INVALID_ARG, "gamut",
                                "sample %zu has roughness %g (must be > 0)", k, x);
            *amin = x < *amin ? x : *amin;
            *amax = x > *amax ? x : *amax;
        }
    return GP_OK;
}

/* *out's table for the frames of `viewing`: a new one (the gamut's roughness checked), or the
 * one it has when it has room (of the same samples; the gamut's roughness as it was then); its
 * frames' geometry and lobe table anew. With `needed`, the table holds the rows of the samples
 * needed and the white's only (row_of). */
static gp_status
appearance_for(gp_ctx *ctx, const gp_gamut *gamut, const gp_viewing *viewing, const uint8_t *needed,
               size_t white_k, gp_appearance **out)
{
    gp_appearance *a = *out;
    const int frames = gp_viewing_frames(viewing);
    const size_t samples = gp_gamut_sample_count(gamut);
    /* the same needed samples: the same array (its rows counted again otherwise) */
    if (a && (a->samples != samples || frames > a->capacity || !needed != !a->row_of ||
              (needed != a->needed && rows_of(needed, samples, white_k, NULL, NULL) != a->rows)))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp__appearance_compute_some: a table of %zu samples (%zu rows) and %d "
                        "frames for %zu and %d",
                        a->samples, a->rows, a->capacity, samples, frames);
    if (!a) {
        double amin, amax;
        gp_status st = alpha_range(ctx, gamut, &amin, &amax);
        if (st != GP_OK)
            return st;
        a = gp__calloc_array(ctx, 1, sizeof *a);
        if (!a)
            return ctx->last_status;
        *out = a;
        a->ctx = ctx;
        a->samples = samples;
        a->capacity = frames;
        a->alpha_min = amin;
        a->alpha_max = amax;
        a->needed = needed;
        if (needed) {
            a->row_of = gp__alloc_array(ctx, samples, sizeof(uint32_t));
            a->sample_of = gp__alloc_array(ctx, samples, sizeof(uint32_t));
            if (!a->row_of || !a->sample_of)
                return ctx->last_status;
        }
        a->rows = rows_of(needed, samples, white_k, a->row_of, a->sample_of);
        a->table = gp__alloc_array(ctx, a->rows, (size_t)frames * 3 * sizeof(float));
        if (!a->table)
            return ctx->last_status;
    } else {
        gp__free(ctx, a->spec);
        a->spec = NULL;
        gp__probe_destroy(a->probe);
        a->probe = NULL;
    }
    a->frames = frames;
    return GP_OK;
}

gp_status
gp__appearance_compute_some(gp_ctx *ctx, const gp_gamut *gamut, const gp_viewing *viewing,
                            const uint8_t *needed, gp_appearance **inout)
{
    if (!ctx || !gamut || !viewing || !inout)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_appearance_compute: bad arguments")
                   : GP_ERR_INVALID_ARG;
    const gp_ward *w = gp_gamut_samples_const(gamut);
    const gp_viewing_config *c = gp_viewing_get_config(viewing);
    if (c->normalize != GP_NORMALIZE_WHITE)
        needed = NULL;
    const size_t white_k = gp__gamut_white_sample(gamut);
    gp_status st = appearance_for(ctx, gamut, viewing, needed, white_k, inout);
    gp_appearance *a = *inout;
    if (st == GP_OK)
        st = setup_frames(ctx, a, viewing);
    if (st == GP_OK)
        st = build_spec_table(ctx, a, a->alpha_min, a->alpha_max);
    if (st != GP_OK)
        return st;
    const long rows = (long)a->rows;
    const int frames = a->frames;
    double frame_max[GP_MAX_FRAMES];
    for (int t = 0; t < frames; t++)
        frame_max[t] = 0;
    const int threads = gp__threads(ctx);
    spec_cache *caches = gp__calloc_array(ctx, (size_t)threads, sizeof *caches);
    double *cache_m = caches ? gp__alloc_array(ctx, (size_t)threads * CACHE_SLOTS * (size_t)frames,
                                               sizeof(double))
                             : NULL;
    if (!cache_m) {
        gp__free(ctx, caches);
        return ctx->last_status;
    }
    for (int i = 0; i < threads; i++)
        caches[i].m = cache_m + (size_t)i * CACHE_SLOTS * (size_t)frames;
    const long per_thread = rows / (8L * threads);
    const long chunk = per_thread > 1024 ? 1024 : (per_thread < 16 ? 16 : per_thread);
#pragma omp parallel num_threads(threads)
    {
        double local[GP_MAX_FRAMES];
        for (int t = 0; t < frames; t++)
            local[t] = 0;
        int me = 0;
#ifdef _OPENMP
        me = omp_get_thread_num();
#endif
        spec_cache *cache = &caches[me < threads ? me : 0];
        /* Chunks rather than halves: on a shared machine a thread that loses its core does
         * not hold up the others; at least 8 a thread (the viewing fit's tables have 128 and
         * 1,024 rows, which one chunk of 1,024 left to one thread). */
#pragma omp for schedule(dynamic, chunk)
        for (long r = 0; r < rows; r++) {
            const size_t k = a->sample_of ? a->sample_of[r] : (size_t)r;
            float *row = a->table + (size_t)r * (size_t)frames * 3;
            for (int ch = 0; ch < 3; ch++)
                combine_frames(a, w[k].rho_d[ch], w[k].rho_s[ch], ch,
                               cached_spec(a, cache, w[k].alpha[ch], ch), row + ch, 3, local);
        }
#pragma omp critical
        for (int t = 0; t < frames; t++)
            if (local[t] > frame_max[t])
                frame_max[t] = local[t];
    }
    gp__free(ctx, cache_m);
    gp__free(ctx, caches);
    /* Dong 2012, Sec. 3.3: normalize by the largest radiance the gamut can reach; or, as a
     * viewer adapts, per frame by the white's luminance (docs/seen.md). */
    double global = 0;
    for (int t = 0; t < frames; t++)
        global = frame_max[t] > global ? frame_max[t] : global;
    const float *white = a->table + (a->row_of ? a->row_of[white_k] : white_k) * (size_t)frames * 3;
    for (int t = 0; t < frames; t++) {
        a->norm[t] = c->normalize == GP_NORMALIZE_FRAME ? frame_max[t] : global;
        if (c->normalize == GP_NORMALIZE_WHITE)
            a->norm[t] = gp_luminance(white + t * 3);
        if (!isfinite(a->norm[t]))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, "gamut",
                            "frame %d: a sample's appearance is not finite (a roughness of %g is "
                            "too sharp for floating point)",
                            t, a->alpha_min);
        if (!(a->norm[t] > 0))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, "viewing",
                            "frame %d: no gamut sample reflects any light (largest value %g), so "
                            "the table cannot be normalized",
                            t, frame_max[t]);
    }
    float inv[GP_MAX_FRAMES];
    for (int t = 0; t < frames; t++)
        inv[t] = (float)(1.0 / a->norm[t]);
#pragma omp parallel for schedule(dynamic, chunk) num_threads(gp__threads(ctx))
    for (long r = 0; r < rows; r++) {
        float *row = a->table + (size_t)r * (size_t)frames * 3;
        for (int t = 0; t < frames; t++)
            for (int ch = 0; ch < 3; ch++)
                row[t * 3 + ch] *= inv[t];
    }
    return GP_OK;
}

void
gp_appearance_destroy(gp_appearance *appearance)
{
    if (!appearance)
        return;
    gp_ctx *ctx = appearance->ctx;
    gp__free(ctx, appearance->table);
    gp__free(ctx, appearance->row_of);
    gp__free(ctx, appearance->sample_of);
    gp__free(ctx, appearance->spec);
    gp__free(ctx, appearance->kept);
    gp__probe_destroy(appearance->probe);
    gp__free(ctx, appearance);
}

size_t
gp_appearance_samples(const gp_appearance *appearance)
{
    return appearance->samples;
}

int
gp_appearance_frames(const gp_appearance *appearance)
{
    return appearance->frames;
}

const float *
gp_appearance_table(const gp_appearance *appearance)
{
    return appearance->table;
}

const uint32_t *
gp__appearance_rows(const gp_appearance *appearance)
{
    return appearance->row_of;
}

double
gp_appearance_normalizer(const gp_appearance *appearance, int t)
{
    if (t < 0 || t >= appearance->frames)
        return NAN;
    return appearance->norm[t];
}

void
gp_appearance_of_ward(const gp_appearance *appearance, const gp_ward *ward, float *out)
{
    const gp_appearance *a = appearance;
    double *direct = NULL;
    for (int ch = 0; ch < 3; ch++) {
        double al = ward->alpha[ch];
        if (!(al > 0) || !isfinite(al)) {
            for (int t = 0; t < a->frames; t++)
                out[t * 3 + ch] = NAN;
            continue;
        }
        double x = (log(al) - a->log_a0) / a->log_step;
        /* Inside the nodes: the table's interpolation, so a sample gives its own row back.
         * Outside: S computed directly rather than clamped. */
        bool inside = x >= -1e-9 && x <= a->nodes - 1 + 1e-9;
        double s[GP_MAX_FRAMES];
        if (!inside)
            for (int t = 0; t < a->frames; t++) {
                double s3[3];
                spec_exact(a, al, t, s3);
                s[t] = s3[ch];
            }
        direct = inside ? NULL : s;
        double m[GP_MAX_FRAMES];
        spec_frames(a, al, ch, direct, m);
        combine_frames(a, ward->rho_d[ch], ward->rho_s[ch], ch, m, out + ch, 3, NULL);
        for (int t = 0; t < a->frames; t++)
            out[t * 3 + ch] = (float)(out[t * 3 + ch] / a->norm[t]);
    }
}
