/* SPDX-License-Identifier: MIT */
/* The samples' groups by block, and the small copies made from them (sampled_groups.h). */
#include "optimize/sampled_groups.h"

#include <string.h>

/* The most parts the samples' groups are found in side by side. */
#define GROUP_PARTS 8

void
gp__sampled_groups_free(gp_ctx *ctx, gp__sampled_groups *g)
{
    gp__colors_free(ctx, &g->colors);
    void *owned[] = {g->group, g->start, g->entry_group, g->entry_count, g->entry_samples};
    gp__free_each(ctx, owned, sizeof owned / sizeof owned[0]);
    memset(g, 0, sizeof *g);
}

/* Blocks [b0, b1) of the samples: each block's colours, once each in the order they first
 * appear with how many of its samples have it, as entries from entries[0] on (start[b] each
 * block's first, entry_group the colour); the samples with a colour (entry_samples). block_of
 * and entry_of (a colour each) are the part's own: a colour's entry in the block being read is
 * entry_of[c] when block_of[c] is that block. The entries' count. */
static size_t
part_entries(const gp__samples *s, size_t b0, size_t b1, uint32_t *block_of, uint32_t *entry_of,
             uint32_t base, gp__sampled_groups *out)
{
    const size_t per = (size_t)s->per, across = (size_t)s->bw * per;
    uint32_t *entry_colour = out->entry_group + base;
    float *entry_count = out->entry_count + base;
    uint32_t entries = 0;
    for (size_t b = b0; b < b1; b++) {
        const size_t bx = b % (size_t)s->bw, by = b / (size_t)s->bw;
        out->start[b] = entries;
        uint32_t taken = 0;
        for (size_t j = 0; j < per; j++)
            for (size_t i = 0; i < per; i++) {
                const uint32_t id = s->ids[(by * per + j) * across + bx * per + i];
                if (id == UINT32_MAX)
                    continue;
                if (block_of[id] != (uint32_t)b) {
                    block_of[id] = (uint32_t)b;
                    entry_of[id] = entries;
                    entry_colour[entries] = id;
                    entry_count[entries++] = 0;
                }
                entry_count[entry_of[id]] += 1;
                taken++;
            }
        out->entry_samples[b] = taken;
    }
    return entries;
}

gp_status
gp__sampled_groups_of(gp_ctx *ctx, const gp__samples *s, const gp__colors *colors,
                      gp__sampled_groups *out)
{
    memset(out, 0, sizeof *out);
    const size_t blocks = (size_t)s->bw * (size_t)s->bh, per = (size_t)s->per;
    const size_t samples = blocks * per * per, groups = colors->count ? colors->count : 1;
    out->blocks = blocks;
    /* the blocks in parts read side by side, each part's entries from its first block's first
     * sample on (at most a sample each), then moved together and numbered in order: the same
     * groups on any number of threads */
    int parts = gp__threads(ctx) < GROUP_PARTS ? gp__threads(ctx) : GROUP_PARTS;
    parts = blocks >= (size_t)parts ? parts : 1;
    uint32_t *stamps = gp__alloc_array(ctx, (size_t)parts * 2, groups * sizeof(uint32_t));
    uint32_t *index = gp__alloc_array(ctx, groups, sizeof(uint32_t));
    out->group = gp__alloc_array(ctx, groups, sizeof(uint32_t));
    out->start = gp__alloc_array(ctx, blocks + 1, sizeof(uint32_t));
    out->entry_samples = gp__alloc_array(ctx, blocks ? blocks : 1, sizeof(uint32_t));
    /* at most one entry a sample; the pages past the entries written are never touched */
    out->entry_group = gp__alloc_array(ctx, samples ? samples : 1, sizeof(uint32_t));
    out->entry_count = gp__alloc_array(ctx, samples ? samples : 1, sizeof(float));
    out->colors.mean = gp__alloc_array(ctx, groups, 3 * sizeof(float));
    out->colors.weight = gp__calloc_array(ctx, groups, sizeof(double));
    gp_status st = stamps && index && out->group && out->start && out->entry_samples &&
                           out->entry_group && out->entry_count && out->colors.mean &&
                           out->colors.weight
                       ? GP_OK
                       : ctx->last_status;
    size_t counted[GROUP_PARTS];
    if (st == GP_OK) {
        memset(stamps, 0xff, (size_t)parts * 2 * groups * sizeof(uint32_t));
#pragma omp parallel for schedule(static, 1) num_threads(parts)
        for (int p = 0; p < parts; p++) {
            const size_t b0 = blocks * (size_t)p / (size_t)parts;
            const size_t b1 = blocks * (size_t)(p + 1) / (size_t)parts;
            uint32_t *block_of = stamps + (size_t)p * 2 * groups;
            counted[p] = part_entries(s, b0, b1, block_of, block_of + groups,
                                      (uint32_t)(b0 * per * per), out);
        }
    }
    size_t used = 0, entries = 0, pixels = 0;
    if (st == GP_OK) {
        memset(index, 0xff, groups * sizeof(uint32_t));
        for (int p = 0; p < parts; p++) {
            const size_t b0 = blocks * (size_t)p / (size_t)parts;
            const size_t b1 = blocks * (size_t)(p + 1) / (size_t)parts;
            const size_t from = b0 * per * per;
            memmove(out->entry_group + entries, out->entry_group + from,
                    counted[p] * sizeof(uint32_t));
            memmove(out->entry_count + entries, out->entry_count + from,
                    counted[p] * sizeof(float));
            for (size_t b = b0; b < b1; b++) {
                out->start[b] += (uint32_t)entries;
                pixels += out->entry_samples[b];
            }
            entries += counted[p];
        }
        out->start[blocks] = (uint32_t)entries;
        /* the groups numbered in the order they first appear */
        for (size_t e = 0; e < entries; e++) {
            const uint32_t id = out->entry_group[e];
            if (index[id] == UINT32_MAX) {
                index[id] = (uint32_t)used;
                out->group[used++] = id;
            }
            out->entry_group[e] = index[id];
            out->colors.weight[index[id]] += out->entry_count[e];
        }
        out->colors.count = used;
        out->colors.pixels = pixels;
        for (size_t c = 0; c < used; c++)
            memcpy(out->colors.mean + c * 3, colors->mean + (size_t)out->group[c] * 3,
                   3 * sizeof(float));
    }
    void *scratch[] = {stamps, index};
    gp__free_each(ctx, scratch, sizeof scratch / sizeof scratch[0]);
    if (st != GP_OK)
        gp__sampled_groups_free(ctx, out);
    return st;
}

/* Block b's samples printed, summed by group: each group's appearance (dims floats of real,
 * by its number here, or with by_colour by its colour) times its count, into sum. Its own
 * function for the wide vectors (an OpenMP loop's body is not cloned): on courtyard the copies
 * took 7 ms a print on one thread before. */
GP__WIDE_VECTORS GP__NO_UNROLL_AND_JAM static void
block_sum(const gp__sampled_groups *g, const float *restrict real, bool by_colour, size_t dims,
          size_t b, float *restrict sum)
{
    for (size_t d = 0; d < dims; d++)
        sum[d] = 0;
    for (uint32_t e = g->start[b]; e < g->start[b + 1]; e++) {
        const uint32_t k = g->entry_group[e];
        const float *restrict a = real + (size_t)(by_colour ? g->group[k] : k) * dims;
        const float times = g->entry_count[e];
        for (size_t d = 0; d < dims; d++)
            sum[d] += times * a[d];
    }
}

/* The image's small copy, its block means (pass 1's, as pass 2 sums them), into image. */
void
gp__sampled_image(const gp__samples *s, float *image)
{
    for (size_t i = 0; i < 3 * (size_t)s->bw * (size_t)s->bh; i++)
        image[i] = (float)s->image[i];
}

/* The small copies of n frames into frame[0 .. n): each block's samples printed, their mean,
 * from their groups' appearances real (3 n floats a group, or with by_colour a colour). */
void
gp__sampled_copies(gp_ctx *ctx, const gp__sampled_groups *g, const float *real, bool by_colour,
                   int n, float *const *frame)
{
    const size_t dims = 3 * (size_t)n;
    const int64_t count = (int64_t)g->blocks;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int64_t b = 0; b < count; b++) {
        /* the block's frames summed together, then each into its plane */
        float sum[3 * GP_MAX_FRAMES];
        block_sum(g, real, by_colour, dims, (size_t)b, sum);
        const uint32_t taken = g->entry_samples[b];
        const float inv = taken ? 1.0f / (float)taken : 0.0f;
        for (size_t d = 0; d < dims; d++)
            frame[d / 3][(size_t)b * 3 + d % 3] = sum[d] * inv;
    }
}
