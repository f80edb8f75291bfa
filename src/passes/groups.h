/* SPDX-License-Identifier: MIT */
/*
 * The colour table as groups keyed by (log2-RGB cell, ink) (groups.c).
 */
#ifndef GP_PASSES_GROUPS_H
#define GP_PASSES_GROUPS_H

#include "internal.h"
#include "image/colors.h"

/* A hash from (log2-RGB cell, ink) to a group id, with each group's running sums. The print's
 * colours are groups with ink 0; an evaluation groups the pixels of a cell by their ink. */
typedef struct gp__groups gp__groups;

/* A pixel's group key: its cell (bin_stops 0: its exact float colour) and its packed ink. */
typedef struct gp__group_key {
    int32_t k[4];
} gp__group_key;

gp_status gp__groups_create(gp_ctx *ctx, double bin_stops, gp__groups **out);
void gp__groups_destroy(gp__groups *groups);

/* The keys of n pixels (inks NULL: ink 0). Pure: callable from many threads. */
void gp__groups_keys(const gp__groups *groups, const float *rgb, const uint8_t *inks, size_t n,
                     gp__group_key *keys);

/* Adds n pixels to their groups, making new ones as needed; ids (may be NULL) gets each
 * pixel's group. Sequential. */
gp_status gp__groups_insert(gp__groups *groups, const gp__group_key *keys, const float *rgb,
                            size_t n, uint32_t *ids);

/* The groups of n pixels; false if one has none (pass 2 saw a colour pass 1 did not: the
 * input changed between them). Read-only: callable from many threads. */
bool gp__groups_lookup(const gp__groups *groups, const gp__group_key *keys, size_t n,
                       uint32_t *ids);
size_t gp__groups_count(const gp__groups *groups);

/* The ink of a group (4 bytes). */
const uint8_t *gp__groups_ink(const gp__groups *groups, size_t id);

/* Fills colours (h = mean colour / key, weight = pixels) from the groups. */
gp_status gp__groups_colors(gp_ctx *ctx, const gp__groups *groups, double key, gp__colors *out);

#endif /* GP_PASSES_GROUPS_H */
