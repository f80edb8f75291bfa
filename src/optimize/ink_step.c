/* SPDX-License-Identifier: MIT */
/*
 * Our method's ink step (docs/method.md): colours with equal targets grouped and solved once,
 * each group's ink seeded by affine (sum-to-one) weights of its M nearest sub-grid samples,
 * refined by box-constrained Levenberg-Marquardt on the realized multilinear model with the
 * luminance error weighed beside Eq. 1, and rounded to the best of its 16 8-bit neighbours;
 * never worse for the group than the inks its colours had.
 */
#include "optimize/linalg.h"
#include "optimize/job.h"
#include "optimize/ink_step.h"
#include "optimize/model.h"
#include "optimize/nearest.h"
#include "optimize/targets.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Levenberg-Marquardt: iterations per seed; the step (ink units) that counts as converged; a
 * rejected step shorter than LM_REJECTED_STEP also ends it (the optimum is within that of the
 * ink, which is rounded to whole units; what is left is float noise and the kinks of the
 * multilinear model, on which it would spend its remaining iterations raising lambda); and the
 * relative fall that no longer counts. */
#define LM_ITERATIONS 12
#define LM_MIN_STEP 0.05
#define LM_REJECTED_STEP 0.5
#define LM_MIN_GAIN 1e-4
/* The weight of the luminance error beside Eq. 1 in the refinement and the rounding (not in
 * any reported error): it ranks inks that Eq. 1 finds nearly equal by how well they keep the
 * image's luminance, so neighbours keep their order (measured, docs/method.md). */
#define LUMA_WEIGHT 30.0
/* The exposure step fits this many frames at once at most, each in its own scratch. */
#define FIT_SHARES 4
/* Levels per channel of the sub-grid our seeds are searched in (exhaustively). */
#define COARSE_LEVELS 6
/* Colours whose targets agree to half this in every frame and channel share one solve and one
 * ink (docs/method.md, "Inversions"); at most TARGET_STEP / 2 of target error, below the
 * 1/255 of an 8-bit ink step. */
#define TARGET_STEP (1.0f / 512)

/* What one colour's refinement works with (per thread). */
typedef struct lm_state {
    float c[4];
    float a[3 * GP__MAX_FRAMES];
    float jac[4 * 3 * GP__MAX_FRAMES];
    double err;
} lm_state;

/* What one colour is solved for. */
typedef struct lm_goal {
    int dims;
    const float *y; /* the targets */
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

/* What the refinement and the rounding minimize: Eq. 1 of one colour plus the luminance error
 * weighted by LUMA_WEIGHT (docs/method.md, "Inversions"), for the sweep too (docs/seen.md: the
 * error as displayed showed fewer frames at their own exposure). */
static double
lm_error(const lm_goal *g, const float *a)
{
    return gp__sq_error(a, g->y, g->dims) + LUMA_WEIGHT * luma_error(a, g->y, g->dims);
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
    st->err = lm_error(goal, st->a);
    double lambda = 1e-4;
    for (int it = 0; it < LM_ITERATIONS && st->err > 0; it++) {
        double g[4] = {0}, h[16] = {0};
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
        tmp->err = lm_error(goal, tmp->a);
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
gp_status
gp__coarse_build(gp__job *job)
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

/* Each sample's lower bound on its squared distance to a target projected to py: the squared
 * distance of the projections (one plain loop per coordinate, which vectorizes). */
GP__WIDE_VECTORS static void
coarse_bounds(const float *restrict proj, size_t count, const float *restrict py,
              float *restrict bound)
{
    for (size_t i = 0; i < count; i++)
        bound[i] = 0;
    for (int j = 0; j < COARSE_PROJ; j++) {
        const float *pj = proj + (size_t)j * count;
        for (size_t i = 0; i < count; i++) {
            float v = pj[i] - py[j];
            bound[i] += v * v;
        }
    }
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
    coarse_bounds(proj, count, py, bound);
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
gp_status
gp__ink_step(gp__job *job)
{
    const gp__model *m = &job->model;
    int dims = m->dims, M = job->neighbours, threads = gp__threads(job->ctx);
    bool seed = job->iteration == 0;
    size_t count = job->colors.count;
    /* The exposures the inks were solved for last time: every colour's target is as it was, and
     * solving again from its own answer would find what it found (the sweep's held schedule
     * stops here). */
    job->inks_unchanged =
        !seed && memcmp(job->s_inks, job->s, (size_t)job->frames * sizeof(double)) == 0;
    if (job->inks_unchanged)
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
    uint32_t *group = gp__alloc_array(job->ctx, count, sizeof(uint32_t));
    uint32_t *next = gp__alloc_array(job->ctx, count, sizeof(uint32_t));
    float *proj =
        seed ? gp__alloc_array(job->ctx, job->coarse_count, COARSE_PROJ * sizeof(float)) : NULL;
    size_t ngroups = states && boxes && group && next && (proj || !seed)
                         ? group_targets(job, u, group, next)
                         : SIZE_MAX;
    for (size_t i = 0; proj && i < job->coarse_count; i++) {
        float p[COARSE_PROJ];
        coarse_project(job->coarse + i * (size_t)dims, job->frames, p);
        for (int j = 0; j < COARSE_PROJ; j++)
            proj[(size_t)j * job->coarse_count + i] = p[j];
    }
    if (ngroups != SIZE_MAX)
        memcpy(job->s_inks, job->s, (size_t)job->frames * sizeof(double));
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
            float y[3 * GP__MAX_FRAMES], a[3 * GP__MAX_FRAMES];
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
            lm_goal goal = {dims, y};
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
                float yk[3 * GP__MAX_FRAMES];
                lm_goal gk = {dims, yk};
                for (uint32_t k = (uint32_t)c; k != UINT32_MAX; k = next[k]) {
                    double w = job->colors.weight[k];
                    gp__targets(job->colors.h + (size_t)k * 3, u, job->frames, yk);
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
    gp__free(job->ctx, proj);
    gp__free(job->ctx, group);
    gp__free(job->ctx, next);
    return st;
}
