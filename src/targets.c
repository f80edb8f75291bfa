/* SPDX-License-Identifier: MIT */
/*
 * Targets (Dong 2012, Eq. 3), the initial exposures (Sec. 3.3, "Initialization") and the colour
 * table the optimization solves on: the target of a pixel depends only on its HDR colour, so its
 * ink does too (docs/design.md, "Speed"), and the work no longer grows with the pixel count.
 */
#include "optimize_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Bins of the luminance histogram that finds percentiles without sorting every pixel. */
#define PERCENTILE_BINS 8192
/* Pixels whose cell keys are computed in parallel before they go into the hash, in order. */
#define KEY_BLOCK 65536
/* The cell key of a zero channel (log2 0 = -inf). */
#define ZERO_KEY INT32_MIN

/* One slot of the colour hash: a cell key and the colour it became (UINT32_MAX: empty). */
typedef struct slot {
    int32_t key[3];
    uint32_t id;
} slot;

/* The hash from cell keys to colours, and the colours' running sums. */
typedef struct table {
    slot *slots;
    size_t mask;
    size_t used;
    double *sum;   /* capacity * 3 */
    double *count; /* capacity */
    size_t capacity;
} table;

static uint64_t
hash_key(const int32_t k[3])
{
    uint64_t h = (uint64_t)(uint32_t)k[0] * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t)(uint32_t)k[1] * 0xC2B2AE3D27D4EB4Full + (h >> 29);
    h ^= (uint64_t)(uint32_t)k[2] * 0x165667B19E3779F9ull + (h >> 32);
    return h ^ (h >> 31);
}

static gp_status
table_init(gp_ctx *ctx, table *t, size_t slots)
{
    memset(t, 0, sizeof *t);
    t->slots = gp__alloc_array(ctx, slots, sizeof(slot));
    if (!t->slots)
        return ctx->last_status;
    for (size_t i = 0; i < slots; i++)
        t->slots[i].id = UINT32_MAX;
    t->mask = slots - 1;
    t->capacity = slots / 2;
    t->sum = gp__calloc_array(ctx, t->capacity, 3 * sizeof(double));
    t->count = gp__calloc_array(ctx, t->capacity, sizeof(double));
    if (!t->sum || !t->count)
        return ctx->last_status;
    return GP_OK;
}

static void
table_free(gp_ctx *ctx, table *t)
{
    gp__free(ctx, t->slots);
    gp__free(ctx, t->sum);
    gp__free(ctx, t->count);
    memset(t, 0, sizeof *t);
}

/* Doubles the table, keeping the ids (the colour sums move with them). */
static gp_status
table_grow(gp_ctx *ctx, table *t)
{
    size_t slots;
    if (!gp__size_mul(t->mask + 1, 2, &slots) || slots > ((size_t)1 << 33))
        return gp__fail(ctx, GP_ERR_LIMIT, NULL, "too many distinct colours (%zu)", t->used);
    table n;
    gp_status st = table_init(ctx, &n, slots);
    if (st != GP_OK) {
        table_free(ctx, &n);
        return st;
    }
    for (size_t i = 0; i <= t->mask; i++) {
        if (t->slots[i].id == UINT32_MAX)
            continue;
        size_t j = (size_t)hash_key(t->slots[i].key) & n.mask;
        while (n.slots[j].id != UINT32_MAX)
            j = (j + 1) & n.mask;
        n.slots[j] = t->slots[i];
    }
    memcpy(n.sum, t->sum, t->used * 3 * sizeof(double));
    memcpy(n.count, t->count, t->used * sizeof(double));
    n.used = t->used;
    table_free(ctx, t);
    *t = n;
    return GP_OK;
}

/* The colour of a key, inserting it if new; UINT32_MAX on failure (reported). */
static uint32_t
table_find(gp_ctx *ctx, table *t, const int32_t k[3])
{
    size_t j = (size_t)hash_key(k) & t->mask;
    for (;;) {
        slot *s = &t->slots[j];
        if (s->id == UINT32_MAX)
            break;
        if (s->key[0] == k[0] && s->key[1] == k[1] && s->key[2] == k[2])
            return s->id;
        j = (j + 1) & t->mask;
    }
    if (t->used + 1 > t->capacity || t->used >= UINT32_MAX - 1) {
        if (t->used >= UINT32_MAX - 1 || table_grow(ctx, t) != GP_OK) {
            if (t->used >= UINT32_MAX - 1)
                gp__fail(ctx, GP_ERR_LIMIT, NULL, "too many distinct colours");
            return UINT32_MAX;
        }
        return table_find(ctx, t, k);
    }
    slot *s = &t->slots[j];
    memcpy(s->key, k, sizeof s->key);
    s->id = (uint32_t)t->used++;
    return s->id;
}

/* The cell of a colour: exact float bits, or the nearest node of the log2 grid. */
static void
cell_key(const float rgb[3], double inv_bin, int32_t k[3])
{
    for (int c = 0; c < 3; c++) {
        float v = rgb[c];
        if (inv_bin == 0) {
            memcpy(&k[c], &v, sizeof v);
        } else if (!(v > 0)) {
            k[c] = ZERO_KEY;
        } else {
            k[c] = (int32_t)lrint(log2((double)v) * inv_bin);
        }
    }
}

static int
cmp_desc(const void *a, const void *b, const float *h)
{
    float x = h[*(const uint32_t *)a], y = h[*(const uint32_t *)b];
    if (x != y)
        return x > y ? -1 : 1;
    uint32_t i = *(const uint32_t *)a, j = *(const uint32_t *)b;
    return (i > j) - (i < j);
}

/* qsort has no user pointer in C17; a merge sort of indices keeps this re-entrant. */
static void
sort_desc(uint32_t *idx, uint32_t *tmp, size_t n, const float *h)
{
    if (n < 2)
        return;
    if (n <= 16) {
        for (size_t i = 1; i < n; i++) {
            uint32_t v = idx[i];
            size_t j = i;
            while (j > 0 && cmp_desc(&idx[j - 1], &v, h) > 0) {
                idx[j] = idx[j - 1];
                j--;
            }
            idx[j] = v;
        }
        return;
    }
    size_t m = n / 2;
    sort_desc(idx, tmp, m, h);
    sort_desc(idx + m, tmp, n - m, h);
    size_t i = 0, j = m, o = 0;
    while (i < m && j < n)
        tmp[o++] = cmp_desc(&idx[i], &idx[j], h) <= 0 ? idx[i++] : idx[j++];
    while (i < m)
        tmp[o++] = idx[i++];
    while (j < n)
        tmp[o++] = idx[j++];
    memcpy(idx, tmp, n * sizeof *idx);
}

/* The luminance below which a fraction p of the non-zero pixels lie, from a log histogram. */
static double
luminance_percentile(const uint64_t *hist, uint64_t total, double lo, double hi, double p)
{
    uint64_t want = (uint64_t)ceil(p * (double)total), acc = 0;
    if (want < 1)
        want = 1;
    for (int b = 0; b < PERCENTILE_BINS; b++) {
        acc += hist[b];
        if (acc >= want)
            return exp2(lo + (hi - lo) * ((double)b + 0.5) / PERCENTILE_BINS);
    }
    return exp2(hi);
}

void
gp__targets(const float h[3], const double *u, int frames, float *y)
{
    for (int t = 0; t < frames; t++)
        for (int c = 0; c < 3; c++) {
            double v = u[t] * (double)h[c];
            y[t * 3 + c] = (float)(v < 1 ? v : 1);
        }
}

gp_status
gp__colors_build(gp_ctx *ctx, const gp_image *image, double key, double bin_stops, gp__colors *out)
{
    memset(out, 0, sizeof *out);
    size_t n = (size_t)image->width * (size_t)image->height;
    double inv_bin = bin_stops > 0 ? 1.0 / bin_stops : 0.0;
    /* small first: the fast path has a few thousand colours; the table doubles as needed */
    size_t slots = 4096;
    table t;
    memset(&t, 0, sizeof t);
    int32_t *keys = gp__alloc_array(ctx, KEY_BLOCK, 3 * sizeof(int32_t));
    out->pixel = gp__alloc_array(ctx, n, sizeof(uint32_t));
    gp_status st = keys && out->pixel ? table_init(ctx, &t, slots) : ctx->last_status;
    if (st != GP_OK) {
        table_free(ctx, &t);
        gp__free(ctx, keys);
        gp__colors_free(ctx, out);
        return st;
    }
    const float *rgb = image->rgb;
    for (size_t b = 0; b < n && st == GP_OK; b += KEY_BLOCK) {
        size_t m = n - b < KEY_BLOCK ? n - b : KEY_BLOCK;
        int64_t mm = (int64_t)m;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
        for (int64_t i = 0; i < mm; i++)
            cell_key(rgb + (b + (size_t)i) * 3, inv_bin, keys + i * 3);
        int32_t last[3] = {0, 0, 0};
        uint32_t last_id = UINT32_MAX;
        for (size_t i = 0; i < m; i++) {
            const int32_t *k = keys + i * 3;
            uint32_t id = last_id;
            if (id == UINT32_MAX || k[0] != last[0] || k[1] != last[1] || k[2] != last[2]) {
                id = table_find(ctx, &t, k);
                if (id == UINT32_MAX) {
                    st = ctx->last_status;
                    break;
                }
                memcpy(last, k, sizeof last);
                last_id = id;
            }
            const float *p = rgb + (b + i) * 3;
            t.sum[(size_t)id * 3 + 0] += p[0];
            t.sum[(size_t)id * 3 + 1] += p[1];
            t.sum[(size_t)id * 3 + 2] += p[2];
            t.count[id] += 1;
            out->pixel[b + i] = id;
        }
    }
    gp__free(ctx, keys);
    if (st == GP_OK) {
        out->count = t.used;
        out->pixels = n;
        out->h = gp__alloc_array(ctx, t.used, 3 * sizeof(float));
        out->weight = gp__alloc_array(ctx, t.used, sizeof(double));
        st = out->h && out->weight ? GP_OK : ctx->last_status;
    }
    if (st == GP_OK) {
        for (size_t c = 0; c < t.used; c++) {
            for (int ch = 0; ch < 3; ch++)
                out->h[c * 3 + (size_t)ch] = (float)(t.sum[c * 3 + (size_t)ch] / t.count[c] / key);
            out->weight[c] = t.count[c];
        }
    }
    table_free(ctx, &t);
    if (st != GP_OK)
        gp__colors_free(ctx, out);
    return st;
}

void
gp__colors_free(gp_ctx *ctx, gp__colors *colors)
{
    gp__free(ctx, colors->h);
    gp__free(ctx, colors->weight);
    gp__free(ctx, colors->pixel);
    memset(colors, 0, sizeof *colors);
}

gp_status
gp__colors_order(gp_ctx *ctx, const gp__colors *colors, uint32_t **order, size_t *n)
{
    *order = NULL;
    *n = 0;
    size_t total = colors->count * 3, m = 0;
    uint32_t *idx = gp__alloc_array(ctx, total, sizeof(uint32_t));
    uint32_t *tmp = gp__alloc_array(ctx, total, sizeof(uint32_t));
    if (!idx || !tmp) {
        gp__free(ctx, idx);
        gp__free(ctx, tmp);
        return ctx->last_status;
    }
    for (size_t i = 0; i < total; i++)
        if (colors->h[i] > 0)
            idx[m++] = (uint32_t)i;
    sort_desc(idx, tmp, m, colors->h);
    gp__free(ctx, tmp);
    *order = idx;
    *n = m;
    return GP_OK;
}

/* The sweep's ends: the dark percentile's target in the first frame and the bright one's in the
 * last (linear), the fewest stops a frame and the most stops in all (measured on the eight
 * photographs of the test data, docs/seen.md). */
#define SWEEP_DARK 0.05
#define SWEEP_LIGHT 0.9
#define SWEEP_MAX_SPAN 10.0

/* The sweep (docs/seen.md): the dark percentile at SWEEP_DARK in the first frame, the bright one
 * at SWEEP_LIGHT in the last, the span between kept within [GP__SWEEP_GAP (T - 1),
 * SWEEP_MAX_SPAN] stops about its middle, so that every frame is its own exposure and the press
 * is not asked for more than it can show. */
static void
sweep_ends(double key, double ylo, double yhi, int frames, double *first, double *last)
{
    double f = log2(SWEEP_DARK * key / ylo), l = log2(SWEEP_LIGHT * key / yhi);
    double span = f - l, mid = 0.5 * (f + l);
    double lo = GP__SWEEP_GAP * (frames - 1), hi = SWEEP_MAX_SPAN > lo ? SWEEP_MAX_SPAN : lo;
    span = span < lo ? lo : (span > hi ? hi : span);
    *first = mid + 0.5 * span;
    *last = mid - 0.5 * span;
}

gp_status
gp_exposures_initial(gp_ctx *ctx, const gp_image *image, int frames, gp_init_rule rule,
                     double percentile, double *exposures, double *key)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!image || !exposures || frames < 1 || frames > GP__MAX_FRAMES)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_exposures_initial: bad arguments (frames %d, limit 1..%d)", frames,
                        GP__MAX_FRAMES);
    if (rule != GP_INIT_MINMAX && rule != GP_INIT_PERCENTILE && rule != GP_INIT_SWEEP)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "unknown initial-exposure rule %d",
                        (int)rule);
    if (rule != GP_INIT_MINMAX && !(percentile > 0 && percentile < 50))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "percentile %g is outside (0, 50)",
                        percentile);
    gp_image_stats stats;
    gp_status st = gp_image_compute_stats(image, &stats);
    if (st != GP_OK)
        return gp__fail(ctx, st, NULL, "cannot compute the image's statistics");
    if (key)
        *key = stats.key;
    if (!(stats.y_max > 0) || !(stats.y_min_nonzero > 0)) {
        gp__warn(ctx, NULL, "the image has no pixel above 0: every exposure is 0 stops");
        for (int t = 0; t < frames; t++)
            exposures[t] = 0;
        return GP_OK;
    }
    double ymin = stats.y_min_nonzero, ymax = stats.y_max;
    if (rule != GP_INIT_MINMAX && ymax > ymin) {
        uint64_t *hist = gp__calloc_array(ctx, PERCENTILE_BINS, sizeof(uint64_t));
        if (!hist)
            return ctx->last_status;
        double lo = log2(ymin), hi = log2(ymax);
        uint64_t total = 0;
        size_t n = (size_t)image->width * (size_t)image->height;
        for (size_t i = 0; i < n; i++) {
            double y = gp_luminance(image->rgb + i * 3);
            if (!(y > 0))
                continue;
            double f = (log2(y) - lo) / (hi - lo) * PERCENTILE_BINS;
            int b = f < 0 ? 0 : (f >= PERCENTILE_BINS ? PERCENTILE_BINS - 1 : (int)f);
            hist[b]++;
            total++;
        }
        double p = percentile / 100.0;
        double pmin = luminance_percentile(hist, total, lo, hi, p);
        double pmax = luminance_percentile(hist, total, lo, hi, 1 - p);
        gp__free(ctx, hist);
        if (pmax > pmin) {
            ymin = pmin;
            ymax = pmax;
        }
    }
    /* Dong 2012, Sec. 3.3: s_min maps the darkest pixel to 0.1, s_max the brightest to 0.9;
     * frame 0 (the mirror direction, the brightest print) gets s_min, the exposure that shows
     * the dark end. The ends are held exactly: s(t) = s_min + t / (T - 1) (s_max - s_min)
     * (the paper's t / T would never reach s_max); one frame gets their mean. */
    double s_first = log2(0.1 * stats.key / ymin), s_last = log2(0.9 * stats.key / ymax);
    if (rule == GP_INIT_SWEEP)
        sweep_ends(stats.key, ymin, ymax, frames, &s_first, &s_last);
    for (int t = 0; t < frames; t++) {
        double f = frames > 1 ? (double)t / (double)(frames - 1) : 0.5;
        double s = s_first + f * (s_last - s_first);
        if (s > GP__EXPOSURE_LIMIT)
            s = GP__EXPOSURE_LIMIT;
        if (s < -GP__EXPOSURE_LIMIT)
            s = -GP__EXPOSURE_LIMIT;
        exposures[t] = s;
    }
    return GP_OK;
}
