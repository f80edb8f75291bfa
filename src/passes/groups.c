/* SPDX-License-Identifier: MIT */
/*
 * The colour table (Dong 2012, Sec. 3.3, solved per colour rather than per pixel: a pixel's
 * target depends only on its HDR colour): pixels grouped by their cell of a log2-RGB grid,
 * bin_stops wide per channel, and by their ink. The print solves one ink per cell; an
 * evaluation of any ink map groups each cell's pixels by the ink they have. Groups are numbered
 * in the order their first pixel comes, so a table does not depend on how the rows were split.
 */
#include "checked.h"
#include "passes/groups.h"
#include "image/colors.h"

#include <math.h>
#include <string.h>

/* The cell key of a zero channel (log2 0 = -inf). */
#define ZERO_KEY INT32_MIN
#define EMPTY UINT32_MAX

typedef struct slot {
    gp__group_key key;
    uint32_t id; /* EMPTY: a free slot */
} slot;

struct gp__groups {
    gp_ctx *ctx;
    double inv_bin; /* 0: exact colours */
    slot *slots;
    size_t mask, used, capacity;
    double *sum; /* capacity * 3: the colours' sums */
    double *count;
    uint8_t *ink; /* capacity * 4 */
};

static uint64_t
hash_key(const gp__group_key *key)
{
    uint64_t h = (uint64_t)(uint32_t)key->k[0] * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t)(uint32_t)key->k[1] * 0xC2B2AE3D27D4EB4Full + (h >> 29);
    h ^= (uint64_t)(uint32_t)key->k[2] * 0x165667B19E3779F9ull + (h >> 32);
    h ^= (uint64_t)(uint32_t)key->k[3] * 0x27D4EB2F165667C5ull + (h >> 27);
    return h ^ (h >> 31);
}

static bool
same_key(const gp__group_key *a, const gp__group_key *b)
{
    return a->k[0] == b->k[0] && a->k[1] == b->k[1] && a->k[2] == b->k[2] && a->k[3] == b->k[3];
}

/* Slots and sums for `slots` slots (a power of two), half of them usable. */
static gp_status
storage(gp_ctx *ctx, size_t slots, gp__groups *g)
{
    g->slots = gp__alloc_array(ctx, slots, sizeof(slot));
    g->capacity = slots / 2;
    g->sum = gp__calloc_array(ctx, g->capacity, 3 * sizeof(double));
    g->count = gp__calloc_array(ctx, g->capacity, sizeof(double));
    g->ink = gp__calloc_array(ctx, g->capacity, 4);
    if (!g->slots || !g->sum || !g->count || !g->ink)
        return ctx->last_status;
    for (size_t i = 0; i < slots; i++)
        g->slots[i].id = EMPTY;
    g->mask = slots - 1;
    return GP_OK;
}

static void
storage_free(gp_ctx *ctx, gp__groups *g)
{
    void *owned[] = {g->slots, g->sum, g->count, g->ink};
    gp__free_each(ctx, owned, sizeof owned / sizeof owned[0]);
    g->slots = NULL;
    g->sum = g->count = NULL;
    g->ink = NULL;
}

gp_status
gp__groups_create(gp_ctx *ctx, double bin_stops, gp__groups **out)
{
    *out = NULL;
    gp__groups *g = gp__calloc_array(ctx, 1, sizeof *g);
    if (!g)
        return ctx->last_status;
    g->ctx = ctx;
    g->inv_bin = bin_stops > 0 ? 1.0 / bin_stops : 0.0;
    /* small first: the table has a few thousand colours; it doubles as needed */
    gp_status st = storage(ctx, 4096, g);
    if (st != GP_OK) {
        gp__groups_destroy(g);
        return st;
    }
    *out = g;
    return GP_OK;
}

void
gp__groups_destroy(gp__groups *groups)
{
    if (!groups)
        return;
    storage_free(groups->ctx, groups);
    gp__free(groups->ctx, groups);
}

void
gp__groups_keys(const gp__groups *groups, const float *rgb, const uint8_t *inks, size_t n,
                gp__group_key *keys)
{
    const double inv_bin = groups->inv_bin;
    for (size_t i = 0; i < n; i++) {
        int32_t *k = keys[i].k;
        for (int c = 0; c < 3; c++) {
            float v = rgb[i * 3 + (size_t)c];
            if (inv_bin == 0)
                memcpy(&k[c], &v, sizeof v);
            else if (!(v > 0))
                k[c] = ZERO_KEY;
            else
                k[c] = (int32_t)lrint(log2((double)v) * inv_bin);
        }
        uint32_t ink = 0;
        if (inks)
            memcpy(&ink, inks + i * 4, 4);
        k[3] = (int32_t)ink;
    }
}

/* The slot of a key: where it is, or the free slot where it would go. */
static size_t
find_slot(const gp__groups *g, const gp__group_key *key)
{
    size_t j = (size_t)hash_key(key) & g->mask;
    while (g->slots[j].id != EMPTY && !same_key(&g->slots[j].key, key))
        j = (j + 1) & g->mask;
    return j;
}

/* Doubles the table, keeping the ids (the sums move with them). */
static gp_status
grow(gp__groups *g)
{
    gp_ctx *ctx = g->ctx;
    size_t slots;
    if (!gp__size_mul(g->mask + 1, 2, &slots) || slots > ((size_t)1 << 33))
        return gp__fail(ctx, GP_ERR_LIMIT, NULL, "too many distinct colours (%zu)", g->used);
    gp__groups n = *g;
    gp_status st = storage(ctx, slots, &n);
    if (st != GP_OK) {
        storage_free(ctx, &n);
        return st;
    }
    for (size_t i = 0; i <= g->mask; i++)
        if (g->slots[i].id != EMPTY)
            n.slots[find_slot(&n, &g->slots[i].key)] = g->slots[i];
    memcpy(n.sum, g->sum, g->used * 3 * sizeof(double));
    memcpy(n.count, g->count, g->used * sizeof(double));
    memcpy(n.ink, g->ink, g->used * 4);
    storage_free(ctx, g);
    *g = n;
    return GP_OK;
}

gp_status
gp__groups_insert(gp__groups *g, const gp__group_key *keys, const float *rgb, size_t n,
                  uint32_t *ids)
{
    uint32_t last = EMPTY;
    for (size_t i = 0; i < n; i++) {
        const gp__group_key *key = &keys[i];
        /* neighbours mostly share a cell: one comparison instead of a hash */
        if (last == EMPTY || i == 0 || !same_key(key, &keys[i - 1])) {
            size_t j = find_slot(g, key);
            if (g->slots[j].id == EMPTY) {
                if (g->used >= UINT32_MAX - 1)
                    return gp__fail(g->ctx, GP_ERR_LIMIT, NULL, "too many distinct colours");
                if (g->used + 1 > g->capacity) {
                    gp_status st = grow(g);
                    if (st != GP_OK)
                        return st;
                    j = find_slot(g, key);
                }
                g->slots[j].key = *key;
                g->slots[j].id = (uint32_t)g->used;
                memcpy(g->ink + g->used * 4, &key->k[3], 4);
                g->used++;
            }
            last = g->slots[j].id;
        }
        const float *p = rgb + i * 3;
        g->sum[(size_t)last * 3 + 0] += p[0];
        g->sum[(size_t)last * 3 + 1] += p[1];
        g->sum[(size_t)last * 3 + 2] += p[2];
        g->count[last] += 1;
        if (ids)
            ids[i] = last;
    }
    return GP_OK;
}

bool
gp__groups_lookup(const gp__groups *g, const gp__group_key *keys, size_t n, uint32_t *ids)
{
    uint32_t last = EMPTY;
    for (size_t i = 0; i < n; i++) {
        if (last == EMPTY || !same_key(&keys[i], &keys[i - 1])) {
            last = g->slots[find_slot(g, &keys[i])].id;
            if (last == EMPTY)
                return false;
        }
        ids[i] = last;
    }
    return true;
}

size_t
gp__groups_count(const gp__groups *groups)
{
    return groups->used;
}

const uint8_t *
gp__groups_ink(const gp__groups *groups, size_t id)
{
    return groups->ink + id * 4;
}

gp_status
gp__groups_colors(gp_ctx *ctx, const gp__groups *g, double key, gp__colors *out)
{
    memset(out, 0, sizeof *out);
    out->count = g->used;
    out->h = gp__alloc_array(ctx, g->used ? g->used : 1, 3 * sizeof(float));
    out->mean = gp__alloc_array(ctx, g->used ? g->used : 1, 3 * sizeof(float));
    out->weight = gp__alloc_array(ctx, g->used ? g->used : 1, sizeof(double));
    if (!out->h || !out->mean || !out->weight) {
        gp__colors_free(ctx, out);
        return ctx->last_status;
    }
    double pixels = 0;
    for (size_t c = 0; c < g->used; c++) {
        for (int ch = 0; ch < 3; ch++) {
            double mean = g->sum[c * 3 + (size_t)ch] / g->count[c];
            out->h[c * 3 + (size_t)ch] = (float)(mean / key);
            out->mean[c * 3 + (size_t)ch] = (float)mean;
        }
        out->weight[c] = g->count[c];
        pixels += g->count[c];
    }
    out->pixels = (size_t)pixels;
    return GP_OK;
}
