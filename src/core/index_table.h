/* SPDX-License-Identifier: MIT */
/*
 * The library's two small index tools (index_table.c): an open-addressing hash table from 64-bit
 * keys to 32-bit values, for look-ups by ink or by pair of colours, and a stable merge sort of
 * indices by a float key. Private to the library; never installed.
 */
#ifndef GP_INDEX_TABLE_H
#define GP_INDEX_TABLE_H

#include "internal.h"

/* No key: UINT64_MAX marks an empty slot, so it cannot be stored. */
#define GP__MAP_EMPTY UINT64_MAX

/* Linear probing in a power-of-two array kept at most half full: it doubles before an insert
 * would fill more than half of it. Walk it as `for (i = 0; i <= mask; i++) if (key[i] !=
 * GP__MAP_EMPTY)`. */
typedef struct gp__map {
    uint64_t *key;   /* mask + 1 slots; GP__MAP_EMPTY: empty */
    uint32_t *value; /* each slot's value */
    size_t mask;     /* slots - 1 */
    size_t used;     /* keys stored */
} gp__map;

/* An empty table with room for `expected` keys before it grows: the least power of two of at
 * least 16 slots and 2 * expected. Errors: GP_ERR_LIMIT, GP_ERR_NOMEM (reported). */
gp_status gp__map_init(gp_ctx *ctx, gp__map *map, size_t expected);
/* Frees the slots; the map is empty afterwards. */
void gp__map_free(gp_ctx *ctx, gp__map *map);
/* The value stored at `key`, first storing `fresh` there if the key is new (*inserted tells
 * which, when not NULL). NULL if the table could not grow (reported). The pointer is valid
 * until the next insert. */
uint32_t *gp__map_upsert(gp_ctx *ctx, gp__map *map, uint64_t key, uint32_t fresh, bool *inserted);

/* Sorts idx[0..n) by key[idx[i]], increasing or decreasing, keeping the order of equal keys
 * (a merge sort: qsort has no user pointer in C17, and a stable order makes the result
 * independent of the sort). `tmp` holds n values. Keys must not be NaN. */
void gp__sort_indices(uint32_t *idx, uint32_t *tmp, size_t n, const float *key, bool decreasing);

#endif /* GP_INDEX_TABLE_H */
