/* SPDX-License-Identifier: MIT */
/* The hash table from 64-bit keys to 32-bit values and the stable index sort (index_table.h). */
#include "core/index_table.h"
#include "checked.h"

#include <string.h>

/* Fibonacci hashing: the multiply spreads the key over the high bits, the shift folds them
 * down into the low bits that the mask keeps. */
static size_t
map_hash(uint64_t k)
{
    uint64_t h = k * 0x9E3779B97F4A7C15ull;
    return (size_t)(h ^ (h >> 31));
}

static gp_status
map_alloc(gp_ctx *ctx, gp__map *map, size_t slots)
{
    memset(map, 0, sizeof *map);
    map->key = gp__alloc_array(ctx, slots, sizeof(uint64_t));
    map->value = gp__alloc_array(ctx, slots, sizeof(uint32_t));
    if (!map->key || !map->value) {
        gp__map_free(ctx, map);
        return ctx->last_status;
    }
    for (size_t i = 0; i < slots; i++)
        map->key[i] = GP__MAP_EMPTY;
    map->mask = slots - 1;
    return GP_OK;
}

/* The slot of `key`: where it is, or the empty slot where it goes. */
static size_t
map_find(const gp__map *map, uint64_t key)
{
    size_t i = map_hash(key) & map->mask;
    while (map->key[i] != GP__MAP_EMPTY && map->key[i] != key)
        i = (i + 1) & map->mask;
    return i;
}

/* Doubles the slots, moving the keys in slot order. */
static gp_status
map_grow(gp_ctx *ctx, gp__map *map)
{
    size_t slots;
    if (!gp__size_mul(map->mask + 1, 2, &slots))
        return gp__fail(ctx, GP_ERR_LIMIT, NULL, "a table of %zu keys cannot grow", map->used);
    gp__map g;
    gp_status st = map_alloc(ctx, &g, slots);
    if (st != GP_OK)
        return st;
    for (size_t i = 0; i <= map->mask; i++)
        if (map->key[i] != GP__MAP_EMPTY) {
            size_t j = map_find(&g, map->key[i]);
            g.key[j] = map->key[i];
            g.value[j] = map->value[i];
        }
    g.used = map->used;
    gp__map_free(ctx, map);
    *map = g;
    return GP_OK;
}

gp_status
gp__map_init(gp_ctx *ctx, gp__map *map, size_t expected)
{
    size_t slots = 16;
    while (slots / 2 < expected) {
        if (!gp__size_mul(slots, 2, &slots))
            return gp__fail(ctx, GP_ERR_LIMIT, NULL, "a table of %zu keys is too large", expected);
    }
    return map_alloc(ctx, map, slots);
}

void
gp__map_free(gp_ctx *ctx, gp__map *map)
{
    gp__free(ctx, map->key);
    gp__free(ctx, map->value);
    memset(map, 0, sizeof *map);
}

uint32_t *
gp__map_upsert(gp_ctx *ctx, gp__map *map, uint64_t key, uint32_t fresh, bool *inserted)
{
    if ((map->used + 1) * 2 > map->mask + 1 && map_grow(ctx, map) != GP_OK)
        return NULL;
    size_t i = map_find(map, key);
    bool is_new = map->key[i] == GP__MAP_EMPTY;
    if (is_new) {
        map->key[i] = key;
        map->value[i] = fresh;
        map->used++;
    }
    if (inserted)
        *inserted = is_new;
    return &map->value[i];
}

/* Whether idx b goes before idx a: only when its key is strictly before, so equal keys keep
 * their order. */
static bool
before(const float *key, uint32_t b, uint32_t a, bool decreasing)
{
    return decreasing ? key[b] > key[a] : key[b] < key[a];
}

void
gp__sort_indices(uint32_t *idx, uint32_t *tmp, size_t n, const float *key, bool decreasing)
{
    if (n <= 16) {
        for (size_t i = 1; i < n; i++) {
            uint32_t v = idx[i];
            size_t j = i;
            for (; j > 0 && before(key, v, idx[j - 1], decreasing); j--)
                idx[j] = idx[j - 1];
            idx[j] = v;
        }
        return;
    }
    size_t m = n / 2;
    gp__sort_indices(idx, tmp, m, key, decreasing);
    gp__sort_indices(idx + m, tmp, n - m, key, decreasing);
    size_t i = 0, j = m, o = 0;
    while (i < m && j < n)
        tmp[o++] = before(key, idx[j], idx[i], decreasing) ? idx[j++] : idx[i++];
    while (i < m)
        tmp[o++] = idx[i++];
    while (j < n)
        tmp[o++] = idx[j++];
    memcpy(idx, tmp, n * sizeof *idx);
}
