/* SPDX-License-Identifier: MIT */
/*
 * Exact k-nearest-neighbour search over the gamut samples' appearance vectors (3T values each),
 * the "ANN search" of Dong 2012, Sec. 3.3. The samples lie near a 4-dimensional manifold (one
 * point per ink) in 3T dimensions, but the targets are often far from it, where a kd-tree on
 * the raw coordinates prunes nothing (measured: slower than brute force). So the tree is built
 * on an embedding that lower-bounds the distance: the first EMBED_PCS principal components and,
 * as one more coordinate, the norm of the rest, since |q - p|^2 >= |P(q - p)|^2 +
 * (|(1-P) q| - |(1-P) p|)^2. Cells are pruned by the incremental bound of Arya and Mount
 * (1993) in the embedding, and every candidate's exact distance is computed in full: the
 * search is exact (tests/test_optimize.c checks it against brute force on real targets).
 */
#include "optimize/linalg.h"
#include "optimize/nearest.h"

#include <float.h>
#include <math.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Points per leaf: a leaf's distances are one contiguous run of memory. */
#define LEAF_SIZE 8
/* Principal components in the embedding (plus the residual norm). */
#ifndef EMBED_PCS
#define EMBED_PCS 10
#endif
/* Rounding slack of the bound (relative): the embedding is computed in double, the bound must
 * never exceed a true distance by rounding alone. */
#define BOUND_SLACK 1e-9
/* Recursion depth of the build and the search: ample for 2^32 points at LEAF_SIZE. */
#define MAX_DEPTH 64

/* A node: a leaf holds points [begin, end) of the permuted copy; an inner node splits
 * dimension dim at `split` (left: below, right: at or above). */
typedef struct node {
    int32_t dim; /* -1 for a leaf */
    double split;
    uint32_t left, right;
    uint32_t begin, end;
} node;

struct gp__nn {
    gp_ctx *ctx;
    int dims;
    int edims; /* embedding dimensions: pcs + 1 */
    size_t count;
    float *points; /* count * dims, in leaf order */
    double *emb;   /* count * edims, in leaf order */
    double *mean;  /* dims */
    double *basis; /* pcs * dims: the principal directions */
    uint32_t *ids; /* the caller's index of each permuted point */
    node *nodes;
    size_t node_count;
};

/* The k best so far, nearest first. */
typedef struct best {
    int k, n;
    uint32_t idx[GP__MAX_NEIGHBOURS];
    double d2[GP__MAX_NEIGHBOURS];
} best;

static double
worst(const best *b)
{
    return b->n < b->k ? DBL_MAX : b->d2[b->n - 1];
}

static void
best_insert(best *b, uint32_t idx, double d2)
{
    if (b->n == b->k && (d2 > b->d2[b->k - 1] || (d2 == b->d2[b->k - 1] && idx > b->idx[b->k - 1])))
        return;
    int i = b->n < b->k ? b->n++ : b->k - 1;
    /* ties keep the lower index first, so the result does not depend on the tree's layout */
    while (i > 0 && (b->d2[i - 1] > d2 || (b->d2[i - 1] == d2 && b->idx[i - 1] > idx))) {
        b->d2[i] = b->d2[i - 1];
        b->idx[i] = b->idx[i - 1];
        i--;
    }
    b->d2[i] = d2;
    b->idx[i] = idx;
}

/* Reorders perm[lo, hi) so that perm[mid] has the value of rank mid in coordinate dim. */
static void
select_median(const double *pts, int dims, uint32_t *perm, size_t lo, size_t hi, size_t mid,
              int dim)
{
    /* quickselect with a three-way partition: [lo, lt) below the pivot, [lt, gt) equal,
     * [gt, hi) above; the equal block is never empty, so every pass makes progress */
    while (hi - lo > 1) {
        double pivot = pts[(size_t)perm[lo + (hi - lo) / 2] * (size_t)dims + (size_t)dim];
        size_t lt = lo, i = lo, gt = hi;
        while (i < gt) {
            double v = pts[(size_t)perm[i] * (size_t)dims + (size_t)dim];
            uint32_t t = perm[i];
            if (v < pivot) {
                perm[i++] = perm[lt];
                perm[lt++] = t;
            } else if (v > pivot) {
                perm[i] = perm[--gt];
                perm[gt] = t;
            } else {
                i++;
            }
        }
        if (mid < lt)
            hi = lt;
        else if (mid >= gt)
            lo = gt;
        else
            return;
    }
}

/* Moves the points of perm[begin, end) whose coordinate dim is below `split` to the front;
 * returns where the rest begins. */
static size_t
partition_below(const double *pts, int dims, uint32_t *perm, size_t begin, size_t end, int dim,
                double split)
{
    size_t i = begin, j = end;
    while (i < j) {
        if (pts[(size_t)perm[i] * (size_t)dims + (size_t)dim] >= split) {
            j--;
            uint32_t t = perm[i];
            perm[i] = perm[j];
            perm[j] = t;
        } else {
            i++;
        }
    }
    return i;
}

/* Builds the tree over the embedding coordinates `pts` (edims per point). */
static uint32_t
build(gp__nn *nn, const double *pts, uint32_t *perm, size_t begin, size_t end, int depth)
{
    uint32_t id = (uint32_t)nn->node_count++;
    node *nd = &nn->nodes[id];
    nd->begin = (uint32_t)begin;
    nd->end = (uint32_t)end;
    nd->dim = -1;
    if (end - begin <= LEAF_SIZE || depth >= MAX_DEPTH - 1)
        return id;
    int dims = nn->edims, best_dim = 0;
    double best_spread = -1;
    for (int d = 0; d < dims; d++) {
        double lo = DBL_MAX, hi = -DBL_MAX;
        for (size_t i = begin; i < end; i++) {
            double v = pts[(size_t)perm[i] * (size_t)dims + (size_t)d];
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
        }
        if (hi - lo > best_spread) {
            best_spread = hi - lo;
            best_dim = d;
        }
    }
    if (best_spread <= 0)
        return id; /* all equal: one leaf */
    size_t mid = begin + (end - begin) / 2;
    select_median(pts, dims, perm, begin, end, mid, best_dim);
    double split = pts[(size_t)perm[mid] * (size_t)dims + (size_t)best_dim];
    /* points equal to the split go right; if none is below it, split just above it */
    mid = partition_below(pts, dims, perm, begin, end, best_dim, split);
    if (mid == begin) {
        split = nextafter(split, DBL_MAX);
        mid = partition_below(pts, dims, perm, begin, end, best_dim, split);
        if (mid == begin || mid == end)
            return id;
    }
    nn->nodes[id].dim = best_dim;
    nn->nodes[id].split = split;
    uint32_t l = build(nn, pts, perm, begin, mid, depth + 1);
    uint32_t r = build(nn, pts, perm, mid, end, depth + 1);
    nn->nodes[id].left = l;
    nn->nodes[id].right = r;
    return id;
}

/* The embedding of a vector: its principal coordinates and the norm of the rest. */
static void
embed(const gp__nn *nn, const float *x, double *e)
{
    int dims = nn->dims, pcs = nn->edims - 1;
    double c[3 * GP__MAX_FRAMES], total = 0, proj = 0;
    for (int d = 0; d < dims; d++) {
        c[d] = (double)x[d] - nn->mean[d];
        total += c[d] * c[d];
    }
    for (int k = 0; k < pcs; k++) {
        const double *b = nn->basis + (size_t)k * (size_t)dims;
        double v = 0;
        for (int d = 0; d < dims; d++)
            v += b[d] * c[d];
        e[k] = v;
        proj += v * v;
    }
    e[pcs] = total > proj ? sqrt(total - proj) : 0;
}

static bool
bound_ok(double bound, double lim)
{
    return bound * (1 - BOUND_SLACK) - 1e-12 <= lim;
}

static void
search(const gp__nn *nn, uint32_t id, const float *q, const double *qe, double *off, double rd,
       best *b)
{
    const node *nd = &nn->nodes[id];
    int dims = nn->dims, edims = nn->edims;
    if (nd->dim < 0) {
        for (uint32_t i = nd->begin; i < nd->end; i++) {
            double lim = worst(b);
            const double *pe = nn->emb + (size_t)i * (size_t)edims;
            double lb = 0;
            for (int d = 0; d < edims; d++) {
                double v = pe[d] - qe[d];
                lb += v * v;
            }
            if (!bound_ok(lb, lim))
                continue;
            const float *p = nn->points + (size_t)i * (size_t)dims;
            double d2 = 0;
            int d = 0;
            /* partial distances: stop a point once it is beyond the k-th best */
            while (d < dims) {
                int e = d + 8 < dims ? d + 8 : dims;
                for (; d < e; d++) {
                    double v = (double)p[d] - (double)q[d];
                    d2 += v * v;
                }
                if (d2 > lim)
                    break;
            }
            if (d2 <= lim)
                best_insert(b, nn->ids[i], d2);
        }
        return;
    }
    double diff = qe[nd->dim] - nd->split;
    uint32_t near_child = diff < 0 ? nd->left : nd->right;
    uint32_t far_child = diff < 0 ? nd->right : nd->left;
    search(nn, near_child, q, qe, off, rd, b);
    double old = off[nd->dim];
    double far_rd = rd - old * old + diff * diff;
    if (bound_ok(far_rd, worst(b))) {
        off[nd->dim] = diff;
        search(nn, far_child, q, qe, off, far_rd, b);
        off[nd->dim] = old;
    }
}

/* The mean and the leading principal directions of the points. */
static gp_status
principal_axes(gp_ctx *ctx, gp__nn *nn, const float *points)
{
    int dims = nn->dims, pcs = nn->edims - 1;
    size_t n = nn->count, dd = (size_t)dims * (size_t)dims;
    double *cov = gp__calloc_array(ctx, dd, sizeof(double));
    double *vec = gp__alloc_array(ctx, dd, sizeof(double));
    if (!cov || !vec) {
        gp__free(ctx, cov);
        gp__free(ctx, vec);
        return ctx->last_status;
    }
    for (size_t i = 0; i < n; i++)
        for (int d = 0; d < dims; d++)
            nn->mean[d] += points[i * (size_t)dims + (size_t)d];
    for (int d = 0; d < dims; d++)
        nn->mean[d] /= (double)n;
    /* the covariance as a sum of outer products, point by point (memory in order) */
    int threads = gp__threads(ctx);
    double *part = gp__calloc_array(ctx, (size_t)threads, dd * sizeof(double));
    if (!part) {
        gp__free(ctx, cov);
        gp__free(ctx, vec);
        return ctx->last_status;
    }
    int64_t nn64 = (int64_t)n;
#pragma omp parallel num_threads(threads)
    {
#ifdef _OPENMP
        double *mine = part + (size_t)omp_get_thread_num() * dd;
#else
        double *mine = part;
#endif
        double c[3 * GP__MAX_FRAMES];
#pragma omp for schedule(static)
        for (int64_t i = 0; i < nn64; i++) {
            for (int d = 0; d < dims; d++)
                c[d] = (double)points[(size_t)i * (size_t)dims + (size_t)d] - nn->mean[d];
            for (int a = 0; a < dims; a++) {
                double *row = mine + (size_t)a * (size_t)dims;
                for (int b = a; b < dims; b++)
                    row[b] += c[a] * c[b];
            }
        }
    }
    for (int t = 0; t < threads; t++)
        for (int a = 0; a < dims; a++)
            for (int b = a; b < dims; b++) {
                double v = part[(size_t)t * dd + (size_t)a * (size_t)dims + (size_t)b];
                cov[(size_t)a * (size_t)dims + (size_t)b] += v;
                if (t == threads - 1)
                    cov[(size_t)b * (size_t)dims + (size_t)a] =
                        cov[(size_t)a * (size_t)dims + (size_t)b];
            }
    gp__free(ctx, part);
    gp__eigen_sym(dims, cov, vec);
    /* the pcs largest eigenvalues' vectors (selection: dims is small) */
    bool used[3 * GP__MAX_FRAMES] = {false};
    for (int k = 0; k < pcs; k++) {
        int pick = -1;
        for (int e = 0; e < dims; e++)
            if (!used[e] && (pick < 0 || cov[(size_t)e * (size_t)dims + (size_t)e] >
                                             cov[(size_t)pick * (size_t)dims + (size_t)pick]))
                pick = e;
        used[pick] = true;
        for (int d = 0; d < dims; d++)
            nn->basis[(size_t)k * (size_t)dims + (size_t)d] =
                vec[(size_t)d * (size_t)dims + (size_t)pick];
    }
    gp__free(ctx, cov);
    gp__free(ctx, vec);
    return GP_OK;
}

gp_status
gp__nn_build(gp_ctx *ctx, const float *points, size_t count, int dims, gp__nn **out)
{
    *out = NULL;
    if (count == 0 || count >= UINT32_MAX / 2 || dims < 1 || dims > 3 * GP__MAX_FRAMES)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "nearest-neighbour index: %zu points of %d dimensions", count, dims);
    gp__nn *nn = gp__calloc_array(ctx, 1, sizeof *nn);
    if (!nn)
        return ctx->last_status;
    nn->ctx = ctx;
    nn->dims = dims;
    nn->edims = (dims < EMBED_PCS ? dims : EMBED_PCS) + 1;
    nn->count = count;
    double *emb = NULL;
    nn->points = gp__alloc_array(ctx, count, (size_t)dims * sizeof(float));
    nn->ids = gp__alloc_array(ctx, count, sizeof(uint32_t));
    nn->nodes = gp__alloc_array(ctx, 2 * count + 1, sizeof(node));
    nn->emb = gp__alloc_array(ctx, count, (size_t)nn->edims * sizeof(double));
    nn->mean = gp__calloc_array(ctx, (size_t)dims, sizeof(double));
    nn->basis = gp__calloc_array(ctx, (size_t)dims, (size_t)nn->edims * sizeof(double));
    if (nn->points && nn->ids && nn->nodes && nn->emb && nn->mean && nn->basis)
        emb = gp__alloc_array(ctx, count, (size_t)nn->edims * sizeof(double));
    if (!emb || principal_axes(ctx, nn, points) != GP_OK) {
        gp__free(ctx, emb);
        gp__nn_destroy(nn);
        return ctx->last_status;
    }
    int edims = nn->edims;
    int64_t n = (int64_t)count;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int64_t i = 0; i < n; i++)
        embed(nn, points + (size_t)i * (size_t)dims, emb + (size_t)i * (size_t)edims);
    for (size_t i = 0; i < count; i++)
        nn->ids[i] = (uint32_t)i;
    build(nn, emb, nn->ids, 0, count, 0);
    for (size_t i = 0; i < count; i++) {
        memcpy(nn->points + i * (size_t)dims, points + (size_t)nn->ids[i] * (size_t)dims,
               (size_t)dims * sizeof(float));
        memcpy(nn->emb + i * (size_t)edims, emb + (size_t)nn->ids[i] * (size_t)edims,
               (size_t)edims * sizeof(double));
    }
    gp__free(ctx, emb);
    *out = nn;
    return GP_OK;
}

void
gp__nn_destroy(gp__nn *nn)
{
    if (!nn)
        return;
    void *owned[] = {nn->points, nn->ids, nn->nodes, nn->emb, nn->mean, nn->basis, nn};
    gp__free_each(nn->ctx, owned, sizeof owned / sizeof owned[0]);
}

int
gp__nn_query(const gp__nn *nn, const float *q, int k, uint32_t *idx, double *d2)
{
    best b;
    b.k = k < 1 ? 1 : (k > GP__MAX_NEIGHBOURS ? GP__MAX_NEIGHBOURS : k);
    b.n = 0;
    double off[EMBED_PCS + 1] = {0}, qe[EMBED_PCS + 1];
    embed(nn, q, qe);
    search(nn, 0, q, qe, off, 0.0, &b);
    for (int i = 0; i < b.n; i++) {
        idx[i] = b.idx[i];
        if (d2)
            d2[i] = b.d2[i];
    }
    return b.n;
}
