/* SPDX-License-Identifier: MIT */
/*
 * The samples pass 1 keeps for the sweep (gather.h), grouped by colour block by block, and the
 * shown measure's small copies of any frames made from them (sampled_groups.c).
 */
#ifndef GP_OPTIMIZE_SAMPLED_GROUPS_H
#define GP_OPTIMIZE_SAMPLED_GROUPS_H

#include "internal.h"
#include "image/colors.h"
#include "passes/gather.h"

/* The samples' groups, numbered in the order they first appear (group[k] the k-th one's colour),
 * each with its mean colour and how many samples it has; and each block's groups, once each with
 * how many of its samples it has: block b's are entries [start[b], start[b + 1]). A block of
 * a smooth region has a few groups for its up to 64 samples, so that the small copies sum a few
 * appearances a block instead of one a sample. */
struct gp__sampled_groups {
    gp__colors colors;
    size_t blocks;
    uint32_t *group;
    uint32_t *start;         /* blocks + 1 */
    uint32_t *entry_group;   /* entries: the group (its number here) */
    float *entry_count;      /* entries: its samples in the block */
    uint32_t *entry_samples; /* blocks: the samples with a group, for the block's mean */
};
typedef struct gp__sampled_groups gp__sampled_groups;

/* The groups of the samples s, whose colours are those of `colors`: the same on any number of
 * threads. */
gp_status gp__sampled_groups_of(gp_ctx *ctx, const gp__samples *s, const gp__colors *colors,
                                gp__sampled_groups *out);
void gp__sampled_groups_free(gp_ctx *ctx, gp__sampled_groups *g);

/* The image's small copy, its block means (pass 1's, as pass 2 sums them), into image (3 floats
 * a block). */
void gp__sampled_image(const gp__samples *s, float *image);

/* The small copies of n frames into frame[0 .. n) (3 floats a block): each block's samples
 * printed, their mean, from their groups' appearances real (3 n floats a group, by its number
 * here, or with by_colour a colour of `colors`, by the colour's). */
void gp__sampled_copies(gp_ctx *ctx, const gp__sampled_groups *g, const float *real, bool by_colour,
                        int n, float *const *frame);

#endif /* GP_OPTIMIZE_SAMPLED_GROUPS_H */
