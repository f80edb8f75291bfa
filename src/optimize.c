/* SPDX-License-Identifier: MIT */
/*
 * The optimization driver (Dong 2012, Sec. 3.3: ink step, exposure step, until Eq. 1 no longer
 * falls) and our default method (docs/method.md): a monotone exposure schedule that keeps its
 * initial span, its ends moving only together (docs/design.md, "Known pitfalls"), each ink seeded
 * by affine (sum-to-one) weights of its M nearest sub-grid samples and refined by box-constrained
 * Levenberg-Marquardt on the realized multilinear model, rounded to the best 8-bit neighbour, and
 * the exact least-squares exposure fit with the clamp; colours with equal targets solved once,
 * the luminance error weighed beside Eq. 1, and, at the end, the order passes of
 * optimize_order.c (docs/method.md, "Inversions"). Also
 * gp_evaluate and the solution's accessors.
 */
#include "linalg.h"
#include "optimize_internal.h"
#include "srgb_table.h"
#include "stream.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* What gp_optimize and gp_evaluate return (the accessors are at the end of this file). */
struct gp_solution {
    gp_ctx *ctx;
    gp_inkmap *inkmap; /* NULL when the inks went out in rows */
    int32_t width, height;
    int frames;
    double exposures[GP__MAX_FRAMES];
    double key;
    gp_metrics metrics;
    gp_timing timing;
    const char *method;
    gp_optimize_config config;
    int exposures_given;
    int iter_count;
    int best;
    double *iter_objective; /* iterations cap */
    double *iter_rmse;
    double *iter_exposures; /* cap * frames */
};

/* Levenberg-Marquardt: iterations per seed; the step (ink units) that counts as converged; a
 * rejected step shorter than LM_REJECTED_STEP also ends it (the optimum is within that of the
 * ink, which is rounded to whole units; what is left is float noise and the kinks of the
 * multilinear model, on which it would spend its remaining iterations raising lambda); and the
 * relative fall that no longer counts. */
#define LM_ITERATIONS 12
#define LM_MIN_STEP 0.05
#define LM_REJECTED_STEP 0.5
#define LM_MIN_GAIN 1e-6
/* Our method stops when an iteration lowers Eq. 1 by less than this fraction. */
#define CONVERGED 1e-3
/* The weight of the luminance error beside Eq. 1 in the refinement and the rounding (not in
 * any reported error): it ranks inks that Eq. 1 finds nearly equal by how well they keep the
 * image's luminance, so neighbours keep their order (measured, docs/method.md). */
#define LUMA_WEIGHT 30.0
/* Our exposure step's search for the shift of the whole schedule, in stops. */
#define SHIFT_RANGE 3.0
#define SHIFT_STEP 0.5
#define GOLDEN_STEPS 10
/* The ends move at most this far from the initial rule's (stops): the darkest pixel stays at
 * 0.1 / 4 or more in the first frame, the brightest at 0.9 / 4 or more in the last. */
#define MAX_SHIFT 2.0
/* Below this many colours a parallel region costs more than it saves (each colour is 3T
 * targets and errors, a few microseconds as displayed). */
#define PARALLEL_MIN 1024
/* The exposure step fits this many frames at once at most, each in its own scratch. */
#define FIT_SHARES 4
/* Levels per channel of the sub-grid our seeds are searched in (exhaustively). */
#define COARSE_LEVELS 6
/* Colours whose targets agree to half this in every frame and channel share one solve and one
 * ink (docs/method.md, "Inversions"); at most TARGET_STEP / 2 of target error, below the
 * 1/255 of an 8-bit ink step. */
#define TARGET_STEP (1.0f / 512)

/* The squared error as displayed of one colour over its frames: its appearance a encoded here,
 * its targets ey already encoded (each once per solve, not once per candidate ink). */
static double
display_error(const gp__srgb_table *tab, const float *a, const float *ey, int dims)
{
    float e = 0;
#pragma omp simd reduction(+ : e)
    for (int d = 0; d < dims; d++) {
        float v = gp__srgb_fast(tab, a[d]) - ey[d];
        e += v * v;
    }
    return (double)e;
}

/* Colours per block of job_objective: the blocks' sums are added in order, so the objective is
 * the same bit for bit whatever the threads. */
#define OBJECTIVE_BLOCK 1024

/* Eq. 1, or with `displayed` the same sum of squares as displayed (sRGB-encoded): what the
 * sweep's inks minimize, so what its iterations keep and stop on. */
static double
job_objective(const gp__job *job, const double *s, bool displayed)
{
    const gp__colors *col = &job->colors;
    int frames = job->frames, dims = job->dims;
    double u[GP__MAX_FRAMES], block[256], total = 0;
    for (int t = 0; t < frames; t++)
        u[t] = exp2(s[t]);
    gp__srgb_table tab;
    if (displayed)
        gp__srgb_table_init(&tab);
    size_t count = col->count;
    for (size_t base = 0; base < count; base += 256 * (size_t)OBJECTIVE_BLOCK) {
        size_t left = count - base;
        int64_t blocks = (int64_t)((left + OBJECTIVE_BLOCK - 1) / OBJECTIVE_BLOCK);
        if (blocks > 256)
            blocks = 256;
#pragma omp parallel for schedule(dynamic, 1)                                                      \
    num_threads(gp__threads(job->ctx)) if (count > PARALLEL_MIN)
        for (int64_t b = 0; b < blocks; b++) {
            size_t c0 = base + (size_t)b * OBJECTIVE_BLOCK;
            size_t c1 = c0 + OBJECTIVE_BLOCK < count ? c0 + OBJECTIVE_BLOCK : count;
            double sum = 0;
            for (size_t c = c0; c < c1; c++) {
                float y[3 * GP__MAX_FRAMES];
                gp__targets(col->h + c * 3, u, frames, y);
                const float *a = job->real + c * (size_t)dims;
                if (displayed)
                    for (int d = 0; d < dims; d++)
                        y[d] = gp__srgb_fast(&tab, y[d]);
                sum += col->weight[c] *
                       (displayed ? display_error(&tab, a, y, dims) : gp__sq_error(a, y, dims));
            }
            block[b] = sum;
        }
        for (int64_t b = 0; b < blocks; b++)
            total += block[b];
    }
    return total;
}

double
gp__job_objective(const gp__job *job, const double *s)
{
    return job_objective(job, s, false);
}

/* What one colour's refinement works with (per thread). */
typedef struct lm_state {
    float c[4];
    float a[3 * GP__MAX_FRAMES];
    float jac[4 * 3 * GP__MAX_FRAMES];
    float r[3 * GP__MAX_FRAMES];     /* as displayed: E(a) - E(y) */
    float slope[3 * GP__MAX_FRAMES]; /* as displayed: E'(a) */
    double err;
} lm_state;

/* What one colour is solved for. */
typedef struct lm_goal {
    int dims;
    bool displayed;            /* the error as displayed, else Eq. 1 and the luminance error */
    const float *y;            /* the targets */
    const float *ey;           /* displayed: their encoding */
    const gp__srgb_table *tab; /* displayed: the encoding */
} lm_goal;

static float
clampf(float v, float lo, float hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

static double
luma3(const float *v)
{
    return 0.2126 * (double)v[0] + 0.7152 * (double)v[1] + 0.0722 * (double)v[2];
}

/* The squared error of the luminance alone, over the frames (Rec. 709 weights). */
static double
luma_error(const float *a, const float *y, int dims)
{
    double e = 0;
    for (int d = 0; d < dims; d += 3) {
        double v = luma3(a + d) - luma3(y + d);
        e += v * v;
    }
    return e;
}

/* What the refinement and the rounding minimize: for the sweep, the error as displayed (what
 * the viewer compares, docs/seen.md); otherwise Eq. 1 of one colour plus the luminance error
 * weighted by LUMA_WEIGHT (docs/method.md, "Inversions"). */
static double
lm_error(const lm_goal *g, const float *a)
{
    if (g->displayed)
        return display_error(g->tab, a, g->ey, g->dims);
    return gp__sq_error(a, g->y, g->dims) + LUMA_WEIGHT * luma_error(a, g->y, g->dims);
}

/* st->err for st->a; as displayed also the residuals and the encoding's slopes, which the next
 * step's Jacobian reuses. */
static void
state_error(const lm_goal *g, lm_state *st)
{
    if (!g->displayed) {
        st->err = lm_error(g, st->a);
        return;
    }
    float e = 0;
    for (int d = 0; d < g->dims; d++) {
        float v = gp__srgb_fast_slope(g->tab, st->a[d], &st->slope[d]) - g->ey[d];
        st->r[d] = v;
        e += v * v;
    }
    st->err = (double)e;
}

/* The normal equations of 4 unknowns, g = J^T r and h = J^T J, summed in float: 3T <= 768
 * terms of at most a few units each, far inside float's 24 bits for a step that is clamped
 * and then rounded to 8 bits. */
static void
normal_equations(const float *jac, const float *r, int dims, double g[4], double h[16])
{
    for (int i = 0; i < 4; i++) {
        const float *ji = jac + (size_t)i * (size_t)dims;
        float gi = 0;
#pragma omp simd reduction(+ : gi)
        for (int d = 0; d < dims; d++)
            gi += ji[d] * r[d];
        g[i] = (double)gi;
        for (int j = 0; j <= i; j++) {
            const float *jj = jac + (size_t)j * (size_t)dims;
            float sum = 0;
#pragma omp simd reduction(+ : sum)
            for (int d = 0; d < dims; d++)
                sum += ji[d] * jj[d];
            h[i * 4 + j] = h[j * 4 + i] = (double)sum;
        }
    }
}

/* Box-constrained Levenberg-Marquardt on the realized multilinear model from (*stp)->c: 4
 * unknowns, 3T residuals. Inks on a bound whose gradient points outward are held there
 * (a projected step would only stall against the wall). The result is left in *stp; the two
 * states trade places instead of copying an accepted step. */
static void
refine(const gp__model *m, const lm_goal *goal, lm_state **stp, lm_state **tmpp)
{
    lm_state *st = *stp, *tmp = *tmpp;
    int dims = m->dims;
    const float *y = goal->y;
    gp__model_eval(m, st->c, st->a, st->jac);
    state_error(goal, st);
    double lambda = 1e-4;
    float jd[4 * 3 * GP__MAX_FRAMES];
    for (int it = 0; it < LM_ITERATIONS && st->err > 0; it++) {
        double g[4] = {0}, h[16] = {0};
        if (goal->displayed) {
            /* the residuals as displayed: E(a) - E(y), Jacobian E'(a) da/dink */
            for (int i = 0; i < 4; i++)
                for (int d = 0; d < dims; d++)
                    jd[(size_t)i * (size_t)dims + (size_t)d] =
                        st->slope[d] * st->jac[(size_t)i * (size_t)dims + (size_t)d];
            normal_equations(jd, st->r, dims, g, h);
        } else {
            for (int i = 0; i < 4; i++) {
                const float *ji = st->jac + (size_t)i * (size_t)dims;
                for (int d = 0; d < dims; d++)
                    g[i] += (double)ji[d] * ((double)st->a[d] - (double)y[d]);
                for (int j = 0; j <= i; j++) {
                    const float *jj = st->jac + (size_t)j * (size_t)dims;
                    double sum = 0;
                    for (int d = 0; d < dims; d++)
                        sum += (double)ji[d] * (double)jj[d];
                    h[i * 4 + j] = h[j * 4 + i] = sum;
                }
            }
            /* the luminance residuals, LUMA_WEIGHT * (L(a) - L(y))^2 per frame */
            for (int d = 0; d < dims; d += 3) {
                double r = luma3(st->a + d) - luma3(y + d), jl[4];
                for (int i = 0; i < 4; i++)
                    jl[i] = luma3(st->jac + (size_t)i * (size_t)dims + (size_t)d);
                for (int i = 0; i < 4; i++) {
                    g[i] += LUMA_WEIGHT * jl[i] * r;
                    for (int j = 0; j < 4; j++)
                        h[i * 4 + j] += LUMA_WEIGHT * jl[i] * jl[j];
                }
            }
        }
        int free_idx[4], nf = 0;
        for (int i = 0; i < 4; i++) {
            bool at_lo = st->c[i] <= m->lo[i] && g[i] > 0;
            bool at_hi = st->c[i] >= m->hi[i] && g[i] < 0;
            if (!at_lo && !at_hi && h[i * 4 + i] > 0)
                free_idx[nf++] = i;
        }
        if (nf == 0)
            break;
        double a[16], b[4], x[4];
        for (int i = 0; i < nf; i++) {
            b[i] = -g[free_idx[i]];
            for (int j = 0; j < nf; j++)
                a[i * 4 + j] = h[free_idx[i] * 4 + free_idx[j]];
            a[i * 4 + i] *= 1 + lambda;
        }
        if (!gp__cholesky_solve(nf, a, b, x)) {
            lambda *= 10;
            continue;
        }
        memcpy(tmp->c, st->c, sizeof st->c);
        double step = 0;
        for (int i = 0; i < nf; i++) {
            int k = free_idx[i];
            tmp->c[k] = clampf(st->c[k] + (float)x[i], m->lo[k], m->hi[k]);
            double dk = fabs((double)tmp->c[k] - (double)st->c[k]);
            step = dk > step ? dk : step;
        }
        if (step < LM_MIN_STEP)
            break;
        gp__model_eval(m, tmp->c, tmp->a, tmp->jac);
        state_error(goal, tmp);
        if (tmp->err < st->err) {
            double gain = st->err - tmp->err;
            lm_state *sw = st;
            st = tmp;
            tmp = sw;
            lambda = lambda * 0.2 > 1e-7 ? lambda * 0.2 : 1e-7;
            if (gain < LM_MIN_GAIN * (st->err + 1e-12))
                break;
        } else {
            lambda *= 8;
            if (lambda > 1e6 || step < LM_REJECTED_STEP)
                break;
        }
    }
    *stp = st;
    *tmpp = tmp;
}

/* The 8-bit ink printed for a continuous optimum: the best of the up to 16 roundings down or
 * up per channel, each evaluated exactly on the model (all of them: the best two by the
 * linearized error left twice the inversions on city.exr, docs/method.md "Inversions"), their
 * appearances from one shared blend. box: 32 * dims floats. Returns the best one's error. */
static double
round_ink(const gp__model *m, const lm_goal *goal, const lm_state *st, uint8_t q[4], float *a,
          float *box)
{
    int dims = m->dims, lo[4], hi[4];
    for (int i = 0; i < 4; i++) {
        int f = (int)floorf(st->c[i]);
        f = f < m->qlo[i] ? m->qlo[i] : (f > m->qhi[i] ? m->qhi[i] : f);
        lo[i] = f;
        hi[i] = f + 1 <= m->qhi[i] ? f + 1 : f;
    }
    gp__model_eval_box(m, lo, hi, box, box + 16 * (size_t)dims);
    double best = DBL_MAX;
    int best_corner = 0;
    for (int corner = 0; corner < 16; corner++) {
        bool dup = false;
        for (int i = 0; i < 4; i++)
            if ((corner >> i) & 1 && hi[i] == lo[i])
                dup = true;
        if (dup)
            continue;
        double e = lm_error(goal, box + (size_t)corner * (size_t)dims);
        if (e < best) {
            best = e;
            best_corner = corner;
        }
    }
    for (int i = 0; i < 4; i++)
        q[i] = (uint8_t)((best_corner >> i) & 1 ? hi[i] : lo[i]);
    memcpy(a, box + (size_t)best_corner * (size_t)dims, (size_t)dims * sizeof(float));
    return best;
}

/* The sub-grid of at most COARSE_LEVELS levels per channel (ends included) whose samples are
 * searched exhaustively for our seeds: a global start for the refinement at a fraction of the
 * cost of an exact nearest-neighbour search over all samples (measured: docs/method.md). */
static gp_status
coarse_build(gp__job *job)
{
    const gp__model *m = &job->model;
    int pick[4][COARSE_LEVELS], np[4];
    size_t total = 1;
    for (int c = 0; c < 4; c++) {
        np[c] = m->count[c] < COARSE_LEVELS ? m->count[c] : COARSE_LEVELS;
        for (int j = 0; j < np[c]; j++)
            pick[c][j] = (int)lround((double)j * (m->count[c] - 1) / (np[c] - 1));
        total *= (size_t)np[c];
    }
    job->coarse = gp__alloc_array(job->ctx, total, (size_t)m->dims * sizeof(float));
    job->coarse_idx = gp__alloc_array(job->ctx, total, sizeof(uint32_t));
    if (!job->coarse || !job->coarse_idx)
        return job->ctx->last_status;
    size_t n = 0;
    for (int a = 0; a < np[0]; a++)
        for (int b = 0; b < np[1]; b++)
            for (int c = 0; c < np[2]; c++)
                for (int d = 0; d < np[3]; d++) {
                    size_t k =
                        (size_t)pick[0][a] * m->stride[0] + (size_t)pick[1][b] * m->stride[1] +
                        (size_t)pick[2][c] * m->stride[2] + (size_t)pick[3][d] * m->stride[3];
                    job->coarse_idx[n] = (uint32_t)k;
                    memcpy(job->coarse + n * (size_t)m->dims, m->table + k * (size_t)m->dims,
                           (size_t)m->dims * sizeof(float));
                    n++;
                }
    job->coarse_count = n;
    return GP_OK;
}

/* The frame blocks per channel of coarse_project. */
#define COARSE_PROJ 12

/* The coordinates of an appearance vector on COARSE_PROJ orthonormal vectors: per channel, the
 * sum over each quarter of the frames divided by the square root of its size. Distances
 * between projections are lower bounds of the distances between the vectors (Bessel's
 * inequality), and close ones, since appearances change slowly from frame to frame. */
static void
coarse_project(const float *v, int frames, float *p)
{
    float sum[COARSE_PROJ] = {0};
    int n[COARSE_PROJ] = {0};
    for (int t = 0; t < frames; t++) {
        int block = t * (COARSE_PROJ / 3) / frames;
        for (int ch = 0; ch < 3; ch++) {
            sum[ch * (COARSE_PROJ / 3) + block] += v[t * 3 + ch];
            n[ch * (COARSE_PROJ / 3) + block]++;
        }
    }
    for (int j = 0; j < COARSE_PROJ; j++)
        p[j] = n[j] > 0 ? sum[j] / sqrtf((float)n[j]) : 0.0f;
}

/* The k nearest sub-grid samples to y by exhaustive search, nearest first. proj holds the
 * samples' coarse_project, coordinate j of sample i at proj[j * coarse_count + i]; a sample
 * whose projection is already as far as the k-th nearest so far is passed over without its
 * full distance. */
static int
coarse_nearest(const gp__job *job, const float *proj, const float *y, int k, uint32_t *idx)
{
    int dims = job->dims, n = 0;
    size_t count = job->coarse_count;
    float d2[GP__MAX_NEIGHBOURS], py[COARSE_PROJ];
    float bound[COARSE_LEVELS * COARSE_LEVELS * COARSE_LEVELS * COARSE_LEVELS];
    coarse_project(y, job->frames, py);
    for (size_t i = 0; i < count; i++)
        bound[i] = 0;
    for (int j = 0; j < COARSE_PROJ; j++) {
        const float *pj = proj + (size_t)j * count;
        for (size_t i = 0; i < count; i++) {
            float v = pj[i] - py[j];
            bound[i] += v * v;
        }
    }
    for (size_t i = 0; i < count; i++) {
        float lim = n < k ? FLT_MAX : d2[n - 1], e = 0;
        /* (less a margin for the bound's own rounding) */
        if (bound[i] * (1 - 1e-5f) >= lim)
            continue;
        const float *row = job->coarse + i * (size_t)dims;
#pragma omp simd reduction(+ : e)
        for (int d = 0; d < dims; d++) {
            float v = row[d] - y[d];
            e += v * v;
        }
        if (e >= lim)
            continue;
        int j = n < k ? n++ : k - 1;
        while (j > 0 && d2[j - 1] > e) {
            d2[j] = d2[j - 1];
            idx[j] = idx[j - 1];
            j--;
        }
        d2[j] = e;
        idx[j] = job->coarse_idx[i];
    }
    return n;
}

/* The quantized targets of one colour (steps of TARGET_STEP) and their hash. */
static uint64_t
target_key(const float *y, int dims, uint16_t *qy)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (int d = 0; d < dims; d++) {
        qy[d] = (uint16_t)lrintf(y[d] * (1.0f / TARGET_STEP));
        h = (h ^ qy[d]) * 0x100000001b3ull;
    }
    return h ^ (h >> 31);
}

/* Groups the colours whose targets agree to TARGET_STEP/2 in every frame and channel (a clipped
 * frame, or targets below what any ink can show): group[] lists the representatives, next[]
 * links each group's members from its representative (UINT32_MAX ends a list). Returns the
 * number of groups, or SIZE_MAX on allocation failure (reported). */
static size_t
group_targets(gp__job *job, const double *u, uint32_t *group, uint32_t *next)
{
    size_t count = job->colors.count, slots = 16;
    int dims = job->dims;
    while (slots < 2 * count)
        slots *= 2;
    uint32_t *slot = gp__alloc_array(job->ctx, slots, sizeof(uint32_t));
    uint32_t *tail = gp__alloc_array(job->ctx, count, sizeof(uint32_t));
    uint64_t *keys = gp__alloc_array(job->ctx, count, sizeof(uint64_t));
    uint16_t *qy = gp__alloc_array(job->ctx, count, (size_t)dims * sizeof(uint16_t));
    size_t groups = SIZE_MAX;
    if (slot && tail && keys && qy) {
        groups = 0;
        for (size_t i = 0; i < slots; i++)
            slot[i] = UINT32_MAX;
        for (size_t c = 0; c < count; c++) {
            float y[3 * GP__MAX_FRAMES];
            uint16_t *q = qy + c * (size_t)dims;
            gp__targets(job->colors.h + c * 3, u, job->frames, y);
            keys[c] = target_key(y, dims, q);
            next[c] = UINT32_MAX;
            size_t j = (size_t)keys[c] & (slots - 1);
            while (slot[j] != UINT32_MAX) {
                uint32_t r = slot[j];
                if (keys[r] == keys[c] &&
                    memcmp(qy + (size_t)r * (size_t)dims, q, (size_t)dims * sizeof *q) == 0)
                    break;
                j = (j + 1) & (slots - 1);
            }
            if (slot[j] == UINT32_MAX) {
                slot[j] = (uint32_t)c;
                tail[c] = (uint32_t)c;
                group[groups++] = (uint32_t)c;
            } else {
                uint32_t r = slot[j];
                next[tail[r]] = (uint32_t)c;
                tail[r] = (uint32_t)c;
            }
        }
    }
    gp__free(job->ctx, slot);
    gp__free(job->ctx, tail);
    gp__free(job->ctx, keys);
    gp__free(job->ctx, qy);
    return groups;
}

/* Our ink step, once per group of colours with equal targets (group_targets) on the group's
 * pixel-weighted mean target (for one ink, the group's Eq. 1 is its error to that mean plus a
 * constant): seeds (affine weights of the M nearest sub-grid samples and the nearest one itself
 * on the first iteration; the previous ink after), refined, rounded, and never worse for the
 * group than the inks its colours already had. Colours whose targets are equal get one ink:
 * left to separate solves, near-equal inks of a flat valley land in any order and invert the
 * print's luminance order between neighbours (docs/method.md, "Inversions"). */
static gp_status
default_ink_step(gp__job *job)
{
    const gp__model *m = &job->model;
    int dims = m->dims, M = job->neighbours, threads = gp__threads(job->ctx);
    bool seed = job->iteration == 0, displayed = job->sweep_gap > 0;
    size_t count = job->colors.count;
    /* The exposures the inks were solved for last time: every colour's target is as it was, and
     * solving again from its own answer would find what it found (the sweep's held schedule
     * stops here). */
    if (!seed && memcmp(job->s_inks, job->s, (size_t)job->frames * sizeof(double)) == 0)
        return GP_OK;
    if (seed && threads > 1 && job->frames > 1 && !job->fit_scratch) {
        job->fit_shares = threads < FIT_SHARES ? threads : FIT_SHARES;
        job->fit_shares = job->fit_shares < job->frames ? job->fit_shares : job->frames;
        job->fit_scratch =
            gp__alloc_array(job->ctx, (size_t)job->fit_shares, count * 3 * sizeof(float));
        if (!job->fit_scratch)
            return job->ctx->last_status;
    }
    double u[GP__MAX_FRAMES];
    for (int t = 0; t < job->frames; t++)
        u[t] = exp2(job->s[t]);
    lm_state *states = gp__alloc_array(job->ctx, (size_t)threads, 3 * sizeof *states);
    float *boxes = gp__alloc_array(job->ctx, (size_t)threads, 32 * (size_t)dims * sizeof(float));
    gp__srgb_table *tab = gp__alloc(job->ctx, sizeof *tab);
    uint32_t *group = gp__alloc_array(job->ctx, count, sizeof(uint32_t));
    uint32_t *next = gp__alloc_array(job->ctx, count, sizeof(uint32_t));
    float *proj =
        seed ? gp__alloc_array(job->ctx, job->coarse_count, COARSE_PROJ * sizeof(float)) : NULL;
    size_t ngroups = states && boxes && tab && group && next && (proj || !seed)
                         ? group_targets(job, u, group, next)
                         : SIZE_MAX;
    for (size_t i = 0; proj && i < job->coarse_count; i++) {
        float p[COARSE_PROJ];
        coarse_project(job->coarse + i * (size_t)dims, job->frames, p);
        for (int j = 0; j < COARSE_PROJ; j++)
            proj[(size_t)j * job->coarse_count + i] = p[j];
    }
    if (ngroups != SIZE_MAX) {
        gp__srgb_table_init(tab);
        memcpy(job->s_inks, job->s, (size_t)job->frames * sizeof(double));
    }
    int64_t gcount = ngroups == SIZE_MAX ? 0 : (int64_t)ngroups;
#pragma omp parallel num_threads(threads) if (gcount > 64)
    {
#ifdef _OPENMP
        int tid = omp_get_thread_num();
#else
        int tid = 0;
#endif
        lm_state *cur = &states[tid * 3], *tmp = &states[tid * 3 + 1], *best = &states[tid * 3 + 2];
        float *box = boxes + (size_t)tid * 32 * (size_t)dims;
#pragma omp for schedule(dynamic, 32)
        for (int64_t gi = 0; gi < gcount; gi++) {
            size_t c = group[gi];
            float y[3 * GP__MAX_FRAMES], ey[3 * GP__MAX_FRAMES], a[3 * GP__MAX_FRAMES];
            double ysum[3 * GP__MAX_FRAMES] = {0}, wsum = 0;
            for (uint32_t k = (uint32_t)c; k != UINT32_MAX; k = next[k]) {
                double w = job->colors.weight[k];
                gp__targets(job->colors.h + (size_t)k * 3, u, job->frames, y);
                for (int d = 0; d < dims; d++)
                    ysum[d] += w * (double)y[d];
                wsum += w;
            }
            for (int d = 0; d < dims; d++)
                y[d] = (float)(ysum[d] / wsum);
            if (displayed)
                for (int d = 0; d < dims; d++)
                    ey[d] = gp__srgb_fast(tab, y[d]);
            lm_goal goal = {dims, displayed, y, ey, tab};
            float seeds[2][4];
            int ns = 0;
            if (seed) {
                uint32_t idx[GP__MAX_NEIGHBOURS] = {0};
                int found = coarse_nearest(job, proj, y, M, idx);
                double B[(GP__MAX_NEIGHBOURS - 1) * 3 * GP__MAX_FRAMES], r[3 * GP__MAX_FRAMES];
                double z[GP__MAX_NEIGHBOURS], ik[GP__MAX_NEIGHBOURS][4];
                const float *a1 = m->table + (size_t)idx[0] * (size_t)dims;
                /* sum-to-one weights: w_1 = 1 - sum z_k, the others z_k, fitted on the
                 * differences to the nearest sample (docs/design.md: unconstrained weights scale
                 * the ink instead of interpolating it) */
                for (int k = 1; k < found; k++) {
                    const float *ak = m->table + (size_t)idx[k] * (size_t)dims;
                    for (int d = 0; d < dims; d++)
                        B[(size_t)(k - 1) * (size_t)dims + (size_t)d] =
                            (double)ak[d] - (double)a1[d];
                }
                for (int d = 0; d < dims; d++)
                    r[d] = (double)y[d] - (double)a1[d];
                if (found > 1)
                    gp__lstsq(found - 1, dims, B, r, z);
                for (int k = 0; k < found; k++)
                    for (int i = 0; i < 4; i++)
                        ik[k][i] = m->level[i][(idx[k] / m->stride[i]) % (size_t)m->count[i]];
                double w1 = 1;
                for (int k = 1; k < found; k++)
                    w1 -= z[k - 1];
                for (int i = 0; i < 4; i++) {
                    double v = w1 * ik[0][i];
                    for (int k = 1; k < found; k++)
                        v += z[k - 1] * ik[k][i];
                    seeds[0][i] =
                        clampf(isfinite(v) ? (float)v : (float)ik[0][i], m->lo[i], m->hi[i]);
                    seeds[1][i] = (float)ik[0][i];
                }
                ns = 2;
            } else {
                memcpy(seeds[0], job->ink + c * 4, sizeof seeds[0]);
                ns = 1;
            }
            best->err = DBL_MAX;
            for (int k = 0; k < ns; k++) {
                memcpy(cur->c, seeds[k], sizeof cur->c);
                refine(m, &goal, &cur, &tmp);
                if (cur->err < best->err) {
                    lm_state *sw = best;
                    best = cur;
                    cur = sw;
                }
            }
            uint8_t q[4] = {0, 0, 0, 0};
            double e_round = round_ink(m, &goal, best, q, a, box);
            bool take = seed;
            if (!seed && next[c] == UINT32_MAX) {
                /* one colour: its target is the group's */
                take = e_round < lm_error(&goal, job->real + c * (size_t)dims);
            } else if (!seed) {
                /* the group's Eq. 1 with the new ink against the inks its colours had */
                double e_new = 0, e_old = 0;
                float yk[3 * GP__MAX_FRAMES], eyk[3 * GP__MAX_FRAMES];
                lm_goal gk = {dims, displayed, yk, eyk, tab};
                for (uint32_t k = (uint32_t)c; k != UINT32_MAX; k = next[k]) {
                    double w = job->colors.weight[k];
                    gp__targets(job->colors.h + (size_t)k * 3, u, job->frames, yk);
                    if (displayed)
                        for (int d = 0; d < dims; d++)
                            eyk[d] = gp__srgb_fast(tab, yk[d]);
                    e_new += w * lm_error(&gk, a);
                    e_old += w * lm_error(&gk, job->real + (size_t)k * (size_t)dims);
                }
                take = e_new < e_old;
            }
            for (uint32_t k = (uint32_t)c; k != UINT32_MAX; k = next[k]) {
                if (take) {
                    memcpy(job->q + (size_t)k * 4, q, 4);
                    memcpy(job->real + (size_t)k * (size_t)dims, a, (size_t)dims * sizeof(float));
                }
                memcpy(job->ink + (size_t)k * 4, best->c, sizeof best->c);
            }
        }
    }
    gp_status st = ngroups == SIZE_MAX ? job->ctx->last_status : GP_OK;
    gp__free(job->ctx, states);
    gp__free(job->ctx, boxes);
    gp__free(job->ctx, tab);
    gp__free(job->ctx, proj);
    gp__free(job->ctx, group);
    gp__free(job->ctx, next);
    return st;
}

/* Pool-adjacent-violators: the non-increasing sequence nearest to v[0..n) in least squares. */
static void
isotonic_decreasing(double *v, int n)
{
    double val[GP__MAX_FRAMES], wt[GP__MAX_FRAMES];
    int len[GP__MAX_FRAMES], nb = 0;
    for (int i = 0; i < n; i++) {
        val[nb] = v[i];
        wt[nb] = 1;
        len[nb] = 1;
        nb++;
        while (nb > 1 && val[nb - 2] < val[nb - 1]) {
            double w = wt[nb - 2] + wt[nb - 1];
            val[nb - 2] = (val[nb - 2] * wt[nb - 2] + val[nb - 1] * wt[nb - 1]) / w;
            wt[nb - 2] = w;
            len[nb - 2] += len[nb - 1];
            nb--;
        }
    }
    for (int b = 0, i = 0; b < nb; b++)
        for (int k = 0; k < len[b]; k++)
            v[i++] = val[b];
}

/* The schedule with ends (first, last): the interior frames' fitted exposures made monotone
 * with consecutive frames at least `gap` stops apart (pool-adjacent-violators on s(t) + gap t,
 * which must not rise) and clamped between the ends. The ends must be gap (T - 1) apart. */
static void
schedule(int frames, const double *fit, double first, double last, double gap, double *s)
{
    double sign = first >= last ? 1 : -1;
    /* in sign * s + gap * t the schedule must not rise, from sign * first to hi */
    double top = sign * first, bottom = sign * last + gap * (frames - 1);
    for (int t = 0; t < frames; t++)
        s[t] = sign * fit[t] + gap * t;
    if (frames > 2)
        isotonic_decreasing(s + 1, frames - 2);
    for (int t = 0; t < frames; t++) {
        s[t] = s[t] < bottom ? bottom : (s[t] > top ? top : s[t]);
        s[t] = sign * (s[t] - gap * t);
    }
    s[0] = first;
    s[frames - 1] = last;
}

/* Our exposure step: the exact least-squares fit with the clamp per frame, the schedule made
 * monotone between its two ends, and the ends moved together (the span s(0) - s(T-1) stays
 * the initial one) by the shift that lowers Eq. 1 most, within MAX_SHIFT of the initial ends:
 * a grid of shifts, then a golden-section refinement. Kept only if Eq. 1 does not rise. */
static void
default_exposure_step(gp__job *job)
{
    int frames = job->frames, dims = job->dims;
    const gp__colors *col = &job->colors;
    double fit[GP__MAX_FRAMES];
    /* the frames' fits are independent: with the ink step's shares, several at once */
    int shares = job->fit_scratch ? job->fit_shares : 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(shares) if (shares > 1)
    for (int t = 0; t < frames; t++) {
#ifdef _OPENMP
        int share = omp_get_thread_num();
#else
        int share = 0;
#endif
        float *a = shares > 1 ? job->fit_scratch + (size_t)share * col->count * 3 : job->scratch;
        for (size_t c = 0; c < col->count; c++)
            for (int ch = 0; ch < 3; ch++)
                a[c * 3 + (size_t)ch] = job->real[c * (size_t)dims + (size_t)t * 3 + (size_t)ch];
        fit[t] = gp__exposure_fit(job->order_n, job->order, col->h, col->weight, a,
                                  -GP__EXPOSURE_LIMIT, GP__EXPOSURE_LIMIT);
    }
    double first = job->s[0], last = job->s[frames - 1];
    if (job->sweep_gap > 0) {
        /* the sweep: its ends held, every frame its own exposure */
        double s[GP__MAX_FRAMES];
        schedule(frames, fit, job->s_init[0], job->s_init[frames - 1], job->sweep_gap, s);
        if (job_objective(job, s, true) <= job_objective(job, job->s, true))
            memcpy(job->s, s, (size_t)frames * sizeof(double));
        return;
    }
    double hi_end = first > last ? first : last, lo_end = first > last ? last : first;
    double s[GP__MAX_FRAMES], best_s[GP__MAX_FRAMES];
    double best = gp__job_objective(job, job->s), best_shift = 0;
    memcpy(best_s, job->s, (size_t)frames * sizeof(double));
    for (int pass = 0; pass < 2; pass++) {
        /* pass 0: shifts of -SHIFT_RANGE..SHIFT_RANGE stops; pass 1: golden section around
         * the best one */
        double a = best_shift - SHIFT_STEP, b = best_shift + SHIFT_STEP;
        int steps = pass == 0 ? 2 * (int)(SHIFT_RANGE / SHIFT_STEP) + 1 : GOLDEN_STEPS;
        double g = 0.5 * (sqrt(5.0) - 1), x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = 0,
               f2 = 0;
        for (int k = 0; k < steps; k++) {
            double d;
            if (pass == 0)
                d = -SHIFT_RANGE + SHIFT_STEP * k;
            else
                d = k == 0 ? x1 : (k == 1 ? x2 : (f1 < f2 ? x1 : x2));
            double total = first + d - job->s_init[0];
            if (hi_end + d > GP__EXPOSURE_LIMIT || lo_end + d < -GP__EXPOSURE_LIMIT ||
                fabs(total) > MAX_SHIFT)
                continue;
            schedule(frames, fit, first + d, last + d, 0, s);
            double f = gp__job_objective(job, s);
            if (f < best) {
                best = f;
                best_shift = d;
                memcpy(best_s, s, (size_t)frames * sizeof(double));
            }
            if (pass == 1) {
                if (k == 0)
                    f1 = f;
                else if (k == 1)
                    f2 = f;
                else if (d == x1) {
                    /* f(x1) < f(x2) was known: the minimum is in [a, x2] */
                    b = x2;
                    x2 = x1;
                    f2 = f;
                    x1 = b - g * (b - a);
                    f1 = DBL_MAX;
                } else {
                    a = x1;
                    x1 = x2;
                    f1 = f;
                    x2 = a + g * (b - a);
                    f2 = DBL_MAX;
                }
            }
        }
    }
    memcpy(job->s, best_s, (size_t)frames * sizeof(double));
}

static void
job_free(gp__job *job)
{
    gp_ctx *ctx = job->ctx;
    gp__colors_free(ctx, &job->colors);
    gp__nn_destroy(job->nn);
    gp__free(ctx, job->ink);
    gp__free(ctx, job->q);
    gp__free(ctx, job->real);
    gp__free(ctx, job->order);
    gp__free(ctx, job->scratch);
    gp__free(ctx, job->fit_scratch);
    gp__free(ctx, job->coarse);
    gp__free(ctx, job->coarse_idx);
    memset(job, 0, sizeof *job);
}

static gp_status
solution_new(gp_ctx *ctx, int frames, int cap, gp_solution **out)
{
    gp_solution *s = gp__alloc(ctx, sizeof *s);
    if (!s)
        return ctx->last_status;
    memset(s, 0, sizeof *s);
    s->ctx = ctx;
    s->frames = frames;
    s->best = -1;
    s->config = (gp_optimize_config)GP_OPTIMIZE_INIT;
    if (cap > 0) {
        s->iter_objective = gp__alloc_array(ctx, (size_t)cap, sizeof(double));
        s->iter_rmse = gp__alloc_array(ctx, (size_t)cap, sizeof(double));
        s->iter_exposures = gp__alloc_array(ctx, (size_t)cap, (size_t)frames * sizeof(double));
        if (!s->iter_objective || !s->iter_rmse || !s->iter_exposures) {
            gp_solution_destroy(s);
            return ctx->last_status;
        }
    }
    *out = s;
    return GP_OK;
}

static gp_status
check_config(gp_ctx *ctx, const gp_optimize_config *c)
{
    if (c->method != GP_METHOD_DEFAULT && c->method != GP_METHOD_PAPER)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "unknown method %d", (int)c->method);
    if (c->iterations < 1 || c->iterations > 1000)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "iterations %d (limit 1..1000)",
                        c->iterations);
    if (c->neighbours < 1 || c->neighbours > GP__MAX_NEIGHBOURS)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "neighbours %d (limit 1..%d)", c->neighbours,
                        GP__MAX_NEIGHBOURS);
    if (!c->exact && !(c->bin_stops > 0 && c->bin_stops <= 2))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "bin_stops %g (limit (0, 2])", c->bin_stops);
    return GP_OK;
}

/* Each colour's printed appearance: the 8-bit ink q[c] through the model. */
static float *
colour_appearance(gp_ctx *ctx, const gp__model *m, const uint8_t *q, size_t count)
{
    float *real = gp__alloc_array(ctx, count ? count : 1, (size_t)m->dims * sizeof(float));
    if (!real)
        return NULL;
    int64_t n = (int64_t)count;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int64_t c = 0; c < n; c++)
        gp__model_eval_u8(m, q + (size_t)c * 4, real + (size_t)c * (size_t)m->dims);
    return real;
}

/* The iterations of gp_optimize on the colour table, from the initial exposures in job: the
 * printed inks into best_q and the exposures into best_s. */
static gp_status
iterate(gp__job *job, const gp_optimize_config *cfg, const gp__pairs *pairs, gp_solution *sol,
        uint8_t *best_q, double *best_s)
{
    gp_ctx *ctx = job->ctx;
    size_t count = job->colors.count;
    gp_status st = gp__colors_order(ctx, &job->colors, &job->order, &job->order_n);
    if (st == GP_OK)
        st = cfg->method == GP_METHOD_PAPER
                 ? gp__nn_build(ctx, job->model.table, job->model.samples, job->dims, &job->nn)
                 : coarse_build(job);
    if (st == GP_OK) {
        job->ink = gp__alloc_array(ctx, count, 4 * sizeof(float));
        job->q = gp__alloc_array(ctx, count, 4);
        job->real = gp__alloc_array(ctx, count, (size_t)job->dims * sizeof(float));
        job->scratch = gp__alloc_array(ctx, count, 3 * sizeof(float));
        if (!job->ink || !job->q || !job->real || !job->scratch)
            st = ctx->last_status;
    }
    memcpy(job->s, job->s_init, sizeof job->s);
    memcpy(best_s, job->s_init, (size_t)job->frames * sizeof(double));
    double best_obj = DBL_MAX, prev_obj = DBL_MAX;
    double norm = 3.0 * (double)job->colors.pixels * (double)job->frames;
    for (int it = 0; st == GP_OK && it < cfg->iterations; it++) {
        job->iteration = it;
        double t0 = gp__seconds();
        st = cfg->method == GP_METHOD_PAPER ? gp__paper_ink_step(job) : default_ink_step(job);
        if (st != GP_OK)
            break;
        double t1 = gp__seconds();
        if (cfg->method == GP_METHOD_PAPER)
            gp__paper_exposure_step(job);
        else
            default_exposure_step(job);
        double obj = gp__job_objective(job, job->s);
        /* the sweep keeps and stops on what its steps minimize, the error as displayed */
        double kept = job->sweep_gap > 0 ? job_objective(job, job->s, true) : obj;
        double t2 = gp__seconds();
        sol->timing.ink += t1 - t0;
        sol->timing.exposure += t2 - t1;
        sol->iter_objective[it] = obj;
        sol->iter_rmse[it] = sqrt(obj / norm);
        memcpy(sol->iter_exposures + (size_t)it * (size_t)job->frames, job->s,
               (size_t)job->frames * sizeof(double));
        sol->iter_count = it + 1;
        if (kept < best_obj) {
            best_obj = kept;
            sol->best = it;
            memcpy(best_q, job->q, count * 4);
            memcpy(best_s, job->s, (size_t)job->frames * sizeof(double));
        }
        st = gp__progress(ctx, "optimize", (uint64_t)it + 1, (uint64_t)cfg->iterations);
        if (st != GP_OK)
            break;
        /* Eq. 1 no longer falls: the paper stops at the first rise; ours (whose steps never
         * raise it) when the fall is negligible */
        if (cfg->method == GP_METHOD_PAPER ? kept >= prev_obj : kept >= prev_obj * (1 - CONVERGED))
            break;
        prev_obj = kept;
    }
    /* The order passes trade Eq. 1 for the inversion rate; the sweep's inks are chosen as
     * displayed, which they would undo (measured: docs/seen.md). */
    if (st == GP_OK && pairs)
        st = gp__share_inks(job, best_q, best_s);
    if (st == GP_OK && pairs)
        st = gp__repair_order(job, pairs, best_q, best_s);
    return st;
}

gp_status
gp_optimize_rows(gp_ctx *ctx, int32_t width, int32_t height, gp_read_rows_fn read, void *read_user,
                 const gp_gamut *gamut, const gp_appearance *appearance,
                 const gp_optimize_config *config, gp_write_inks_fn write, void *write_user,
                 gp_solution **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!out || !read || !gamut || !appearance || width < 1 || height < 1)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_optimize_rows: bad arguments");
    *out = NULL;
    double t_start = gp__seconds();
    gp_optimize_config cfg = GP_OPTIMIZE_INIT;
    if (config && !gp__options_prefix(&cfg, config, sizeof cfg))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_optimize_config: bad size %zu",
                        config->size);
    gp_status st = check_config(ctx, &cfg);
    if (st != GP_OK)
        return st;
    gp__job job;
    memset(&job, 0, sizeof job);
    job.ctx = ctx;
    st = gp__model_init(ctx, gamut, appearance, &job.model);
    if (st != GP_OK)
        return st;
    job.frames = job.model.frames;
    job.dims = job.model.dims;
    job.neighbours = cfg.neighbours;
    job.sweep_gap =
        cfg.method == GP_METHOD_DEFAULT && cfg.init == GP_INIT_SWEEP ? GP__SWEEP_GAP : 0;
    bool order_passes = cfg.method != GP_METHOD_PAPER && job.sweep_gap == 0;
    gp_solution *sol = NULL;
    st = solution_new(ctx, job.frames, cfg.iterations, &sol);
    if (st != GP_OK)
        return st;
    sol->width = width;
    sol->height = height;
    sol->method = cfg.method == GP_METHOD_PAPER ? "paper" : "default";
    sol->config = cfg;
    gp__rows rows = {width, height, read, read_user};
    gp__gathered g;
    st =
        gp__gather(ctx, &rows, NULL, cfg.exact ? 0.0 : cfg.bin_stops, order_passes, job.frames, &g);
    if (st != GP_OK) {
        gp_solution_destroy(sol);
        return st;
    }
    job.key = g.stats.key;
    gp__exposures_from(ctx, &g.stats, g.hist, g.hist_total, job.frames, cfg.init, cfg.percentile,
                       job.s_init);
    st = gp__groups_colors(ctx, g.groups, job.key, &job.colors);
    size_t count = job.colors.count;
    uint8_t *best_q = st == GP_OK ? gp__alloc_array(ctx, count ? count : 1, 4) : NULL;
    if (st == GP_OK && !best_q)
        st = ctx->last_status;
    sol->key = job.key;
    sol->timing.setup = gp__seconds() - t_start;
    double best_s[GP__MAX_FRAMES];
    if (st == GP_OK)
        st = iterate(&job, &cfg, order_passes ? g.pairs : NULL, sol, best_q, best_s);
    float *real = st == GP_OK ? colour_appearance(ctx, &job.model, best_q, count) : NULL;
    if (st == GP_OK && !real)
        st = ctx->last_status;
    if (st == GP_OK) {
        memcpy(sol->exposures, best_s, (size_t)job.frames * sizeof(double));
        double t0 = gp__seconds(), write_s = 0;
        gp__measure_setup ms = {width, height, job.frames, job.key, best_s, &job.colors, real};
        st = gp__write_pass(ctx, &rows, NULL, g.groups, best_q, write, write_user, &ms,
                            &sol->metrics, &write_s);
        sol->metrics.image_range_stops = g.stats.range_stops;
        sol->timing.inkmap = write_s;
        sol->timing.metrics = gp__seconds() - t0 - write_s;
    }
    gp__free(ctx, real);
    gp__free(ctx, best_q);
    job_free(&job);
    gp__gathered_free(ctx, &g);
    if (st != GP_OK) {
        gp_solution_destroy(sol);
        return st;
    }
    sol->timing.total = gp__seconds() - t_start;
    *out = sol;
    return GP_OK;
}

gp_status
gp_optimize(gp_ctx *ctx, const gp_image *image, const gp_gamut *gamut,
            const gp_appearance *appearance, const gp_optimize_config *config, gp_solution **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!out || !image || !gamut || !appearance)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_optimize: bad arguments");
    *out = NULL;
    gp_inkmap *map = NULL;
    gp_status st = gp_inkmap_create(ctx, image->width, image->height, &map);
    if (st == GP_OK)
        st = gp_optimize_rows(ctx, image->width, image->height, gp__image_rows, (void *)image,
                              gamut, appearance, config, gp__inkmap_put_rows, map, out);
    if (st != GP_OK) {
        gp_inkmap_destroy(map);
        return st;
    }
    (*out)->inkmap = map;
    return GP_OK;
}

/* The exact least-squares exposure of every frame over the groups (each at its mean colour,
 * weighted by its pixels) and their printed appearances. */
static gp_status
fit_exposures(gp_ctx *ctx, const gp__colors *colors, const float *real, int frames,
              double *exposures)
{
    uint32_t *order = NULL;
    size_t order_n = 0, count = colors->count;
    gp_status st = gp__colors_order(ctx, colors, &order, &order_n);
    float *a = st == GP_OK ? gp__alloc_array(ctx, count ? count : 1, 3 * sizeof(float)) : NULL;
    if (st == GP_OK && !a)
        st = ctx->last_status;
    for (int t = 0; st == GP_OK && t < frames; t++) {
        for (size_t c = 0; c < count; c++)
            for (int ch = 0; ch < 3; ch++)
                a[c * 3 + (size_t)ch] = real[c * 3 * (size_t)frames + (size_t)t * 3 + (size_t)ch];
        exposures[t] = gp__exposure_fit(order_n, order, colors->h, colors->weight, a,
                                        -GP__EXPOSURE_LIMIT, GP__EXPOSURE_LIMIT);
    }
    gp__free(ctx, order);
    gp__free(ctx, a);
    return st;
}

gp_status
gp_evaluate_rows(gp_ctx *ctx, int32_t width, int32_t height, gp_read_rows_fn read, void *read_user,
                 gp_read_inks_fn read_inks, void *inks_user, const gp_gamut *gamut,
                 const gp_appearance *appearance, const double *exposures, gp_solution **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!out || !read || !read_inks || !gamut || !appearance || width < 1 || height < 1)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_evaluate_rows: bad arguments");
    *out = NULL;
    double t_start = gp__seconds();
    gp__model m;
    gp_status st = gp__model_init(ctx, gamut, appearance, &m);
    if (st != GP_OK)
        return st;
    if (exposures)
        for (int t = 0; t < m.frames; t++)
            if (!isfinite(exposures[t]) || fabs(exposures[t]) > GP__EXPOSURE_LIMIT)
                return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                                "exposure of frame %d is %g (limit +-%g stops)", t, exposures[t],
                                GP__EXPOSURE_LIMIT);
    gp_solution *sol = NULL;
    st = solution_new(ctx, m.frames, 0, &sol);
    if (st != GP_OK)
        return st;
    sol->method = "eval";
    sol->width = width;
    sol->height = height;
    gp__rows rows = {width, height, read, read_user};
    gp__ink_rows inks = {read_inks, inks_user};
    gp__gathered g;
    gp_optimize_config defaults = GP_OPTIMIZE_INIT;
    st = gp__gather(ctx, &rows, &inks, defaults.bin_stops, false, m.frames, &g);
    if (st != GP_OK) {
        gp_solution_destroy(sol);
        return st;
    }
    sol->key = g.stats.key;
    gp__colors colors;
    st = gp__groups_colors(ctx, g.groups, g.stats.key, &colors);
    uint8_t *q = NULL;
    float *real = NULL;
    if (st == GP_OK) {
        size_t count = colors.count;
        q = gp__alloc_array(ctx, count ? count : 1, 4);
        if (q) {
            for (size_t c = 0; c < count; c++)
                memcpy(q + c * 4, gp__groups_ink(g.groups, c), 4);
            real = colour_appearance(ctx, &m, q, count);
        }
        if (!q || !real)
            st = ctx->last_status;
    }
    if (st == GP_OK && exposures) {
        memcpy(sol->exposures, exposures, (size_t)m.frames * sizeof(double));
        sol->exposures_given = 1;
    } else if (st == GP_OK) {
        st = fit_exposures(ctx, &colors, real, m.frames, sol->exposures);
    }
    sol->timing.exposure = gp__seconds() - t_start;
    if (st == GP_OK) {
        double t0 = gp__seconds();
        gp__measure_setup ms = {width,          height,  m.frames, g.stats.key,
                                sol->exposures, &colors, real};
        st =
            gp__write_pass(ctx, &rows, &inks, g.groups, NULL, NULL, NULL, &ms, &sol->metrics, NULL);
        sol->metrics.image_range_stops = g.stats.range_stops;
        sol->timing.metrics = gp__seconds() - t0;
    }
    gp__free(ctx, q);
    gp__free(ctx, real);
    gp__colors_free(ctx, &colors);
    gp__gathered_free(ctx, &g);
    if (st != GP_OK) {
        gp_solution_destroy(sol);
        return st;
    }
    sol->timing.total = gp__seconds() - t_start;
    *out = sol;
    return GP_OK;
}

gp_status
gp_evaluate(gp_ctx *ctx, const gp_image *image, const gp_gamut *gamut,
            const gp_appearance *appearance, const gp_inkmap *inkmap, const double *exposures,
            gp_solution **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!out || !image || !gamut || !appearance || !inkmap)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_evaluate: bad arguments");
    *out = NULL;
    int32_t width = gp_inkmap_width(inkmap), height = gp_inkmap_height(inkmap);
    if (image->width != width || image->height != height)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "the ink map is %dx%d and the image %dx%d: sizes differ", (int)width,
                        (int)height, (int)image->width, (int)image->height);
    gp_inkmap *copy = NULL;
    gp_status st = gp_inkmap_create(ctx, width, height, &copy);
    if (st == GP_OK) {
        memcpy(gp_inkmap_data(copy), gp_inkmap_data_const(inkmap),
               (size_t)width * (size_t)height * 4);
        st = gp_evaluate_rows(ctx, image->width, image->height, gp__image_rows, (void *)image,
                              gp__inkmap_get_rows, (void *)inkmap, gamut, appearance, exposures,
                              out);
    }
    if (st != GP_OK) {
        gp_inkmap_destroy(copy);
        return st;
    }
    (*out)->inkmap = copy;
    return GP_OK;
}

void
gp_solution_destroy(gp_solution *solution)
{
    if (!solution)
        return;
    gp_ctx *ctx = solution->ctx;
    gp_inkmap_destroy(solution->inkmap);
    gp__free(ctx, solution->iter_objective);
    gp__free(ctx, solution->iter_rmse);
    gp__free(ctx, solution->iter_exposures);
    gp__free(ctx, solution);
}

const gp_inkmap *
gp_solution_inkmap(const gp_solution *solution)
{
    return solution->inkmap;
}

int32_t
gp_solution_width(const gp_solution *solution)
{
    return solution->width;
}

int32_t
gp_solution_height(const gp_solution *solution)
{
    return solution->height;
}

int
gp_solution_frames(const gp_solution *solution)
{
    return solution->frames;
}

const double *
gp_solution_exposures(const gp_solution *solution)
{
    return solution->exposures;
}

double
gp_solution_key(const gp_solution *solution)
{
    return solution->key;
}

const gp_metrics *
gp_solution_metrics(const gp_solution *solution)
{
    return &solution->metrics;
}

const gp_timing *
gp_solution_timing(const gp_solution *solution)
{
    return &solution->timing;
}

const char *
gp_solution_method(const gp_solution *solution)
{
    return solution->method;
}

const gp_optimize_config *
gp_solution_config(const gp_solution *solution)
{
    return &solution->config;
}

int
gp_solution_exposures_given(const gp_solution *solution)
{
    return solution->exposures_given;
}

int
gp_solution_iteration_count(const gp_solution *solution)
{
    return solution->iter_count;
}

gp_status
gp_solution_iteration(const gp_solution *solution, int i, gp_iteration *out)
{
    if (i < 0 || i >= solution->iter_count)
        return gp__fail(solution->ctx, GP_ERR_INVALID_ARG, NULL,
                        "iteration %d of %d does not exist", i, solution->iter_count);
    out->objective = solution->iter_objective[i];
    out->rmse = solution->iter_rmse[i];
    out->exposures = solution->iter_exposures + (size_t)i * (size_t)solution->frames;
    return GP_OK;
}

int
gp_solution_best_iteration(const gp_solution *solution)
{
    return solution->best;
}
