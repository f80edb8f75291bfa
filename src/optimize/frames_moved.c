/* SPDX-License-Identifier: MIT */
/*
 * Frames where the print shows them, found inside the print (docs/seen.md, "Sampled where it
 * shows them"). A viewer turning the print sees every angle between its frames; measured
 * densely, the sweep of a print covers its schedule where its frames may not (a frame can sit
 * where the sweep stalls, the sweep can reach past the last frame). So once the inks are
 * chosen, and before pass 2 writes and measures them, the frames move to where the sweep shows
 * each frame's own exposure. The sweep is measured on the shown measure's small copies, made
 * from what pass 1 kept: the image's block means, and the print's from the groups of up to
 * GP__FRAMES_MOVED_SAMPLES x GP__FRAMES_MOVED_SAMPLES pixels of each block (every pixel on the
 * test photographs). Every measure of the report is then taken at the moved frames on every
 * pixel, as before.
 */
#include "optimize/frames_moved.h"
#include "optimize/model.h"
#include "appearance/gamut.h"
#include "measure/seen.h"
#include "measure/shown.h"

#include <math.h>
#include <string.h>

/* The gamut's appearance table is made for at most this many frames at once: the virtual
 * press's (16^4 samples) is then at most 12.6 MB, where the sweep's 53 frames at once would be
 * 42 MB (and it holds the rows of the samples the inks blend only: 1.4 MB for courtyard's).
 * Interior's print took 1.6 ms less on two threads with 16 than with 8 (each chunk's table,
 * and each ink's cell in it, found once for twice the frames). */
#define CHUNK_FRAMES 16

/* The frames the sweep searches at a time before it looks whether it may stop. */
#define STOP_BATCH 2

/* The sweep stops too once a frame shows this much brighter (stops) than its darkest so far:
 * it has turned back, and past its darkest it places no frame (interior's turns back from
 * -2.1 to -0.9 stops at 9 degrees, never reaching the schedule's last exposure, -2.6). */
#define TURNED_BACK 1.0

/* The sweep's candidates reach this far past the schedule's range (the measure's reach, 2
 * stops, placed the frames of the eight test photographs the same; bench/RESULTS.md). */
#define SWEEP_REACH 0.5

/* The most parts the samples' groups are found in side by side. */
#define GROUP_PARTS 8

/* The samples' groups, numbered in the order they first appear (group[k] the k-th one's colour),
 * each with its mean colour and how many samples it has; and each block's groups, once each with
 * how many of its samples it has: block b's are entries [start[b], start[b + 1]). A block of
 * a smooth region has a few groups for its up to 64 samples, so that the small copies sum a few
 * appearances a block instead of one a sample. */
typedef struct gp__sampled_groups {
    gp__colors colors;
    size_t blocks;
    uint32_t *group;
    uint32_t *start;         /* blocks + 1 */
    uint32_t *entry_group;   /* entries: the group (its number here) */
    float *entry_count;      /* entries: its samples in the block */
    uint32_t *entry_samples; /* blocks: the samples with a group, for the block's mean */
} sampled_groups;

static void
sampled_free(gp_ctx *ctx, sampled_groups *g)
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
             uint32_t base, sampled_groups *out)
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

static gp_status
sampled_groups_of(gp_ctx *ctx, const gp__samples *s, const gp__colors *colors, sampled_groups *out)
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
        sampled_free(ctx, out);
    return st;
}

/* Block b's samples printed, summed by group: each group's appearance (dims floats of real,
 * by its number here, or with by_colour by its colour) times its count, into sum. Its own
 * function for the wide vectors (an OpenMP loop's body is not cloned): on courtyard the copies
 * took 7 ms a print on one thread before. */
GP__WIDE_VECTORS GP__NO_UNROLL_AND_JAM static void
block_sum(const sampled_groups *g, const float *restrict real, bool by_colour, size_t dims,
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
static void
fill_image(const gp__samples *s, float *image)
{
    for (size_t i = 0; i < 3 * (size_t)s->bw * (size_t)s->bh; i++)
        image[i] = (float)s->image[i];
}

/* The small copies of n frames into frame[0 .. n): each block's samples printed, their mean,
 * from their groups' appearances real (3 n floats a group, or with by_colour a colour). */
static void
fill_planes(gp_ctx *ctx, const sampled_groups *g, const float *real, bool by_colour, int n,
            float *const *frame)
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

/* The small copies of the swept frames which[0 .. n), from their groups' appearances real. */
static void
fill_copies(gp_ctx *ctx, const sampled_groups *g, const float *real, const int *which, int n,
            gp__shown *sh)
{
    float *frame[GP_MAX_FRAMES];
    for (int t = 0; t < n; t++)
        frame[t] = gp__shown_frame_copy(sh, which[t]);
    fill_planes(ctx, g, real, false, n, frame);
}

/* The frames of `config` a gamut's table is made for at once (all of them when normalized
 * globally: one fixed exposure for every frame, by the largest value over all). */
static int
frames_at_once(const gp_viewing_config *config)
{
    return config->normalize == GP_NORMALIZE_GLOBAL ? config->frames : CHUNK_FRAMES;
}

gp_status
gp__inks_table_init(gp_ctx *ctx, const gp__model *grid, const uint8_t *q, size_t count,
                    gp__inks_table *out)
{
    memset(out, 0, sizeof *out);
    out->needed = gp__calloc_array(ctx, grid->samples, 1);
    if (!out->needed)
        return ctx->last_status;
    for (size_t c = 0; c < count; c++)
        gp__model_mark_u8(grid, q + c * 4, out->needed);
    return GP_OK;
}

void
gp__inks_table_free(gp_ctx *ctx, gp__inks_table *table)
{
    gp__free(ctx, table->needed);
    gp_appearance_destroy(table->held);
    memset(table, 0, sizeof *table);
}

/* The appearance in frames [f0, f0 + n) of the listed viewing `config` of the inks
 * q[group[c]] (group NULL: q[c]), c < count, into real + c * stride (3 n floats each), through
 * `table`. */
static gp_status
inks_seen_part(gp_ctx *ctx, const gp_gamut *gamut, gp__inks_table *table,
               const gp_viewing_config *config, int f0, int n, const uint8_t *q,
               const uint32_t *group, size_t count, float *real, size_t stride)
{
    gp_viewing_config part = *config;
    part.frames = n;
    memmove(part.half_angles_deg, config->half_angles_deg + f0, (size_t)n * sizeof(double));
    gp_viewing *viewing = NULL;
    gp__model m;
    gp_status st = gp_viewing_create(ctx, &part, &viewing);
    if (st == GP_OK)
        st = gp__appearance_compute_some(ctx, gamut, viewing, table->needed, &table->held);
    if (st == GP_OK)
        st = gp__model_init(ctx, gamut, table->held, &m);
    const int64_t inks = st == GP_OK ? (int64_t)count : 0;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int64_t c = 0; c < inks; c++) {
        const size_t id = group ? group[c] : (size_t)c;
        float seen[3 * GP_MAX_FRAMES];
        gp__model_eval_u8(&m, q + id * 4, seen);
        memcpy(real + (size_t)c * stride, seen, 3 * (size_t)n * sizeof(float));
    }
    gp_viewing_destroy(viewing);
    return st;
}

gp_status
gp__inks_seen(gp_ctx *ctx, const gp_gamut *gamut, gp__inks_table *table,
              const gp_viewing_config *config, const uint8_t *q, size_t count, float *real)
{
    const int frames = config->frames, chunk = frames_at_once(config);
    gp_status st = GP_OK;
    for (int f0 = 0; st == GP_OK && f0 < frames; f0 += chunk) {
        const int n = frames - f0 < chunk ? frames - f0 : chunk;
        st = inks_seen_part(ctx, gamut, table, config, f0, n, q, NULL, count, real + (size_t)f0 * 3,
                            3 * (size_t)frames);
    }
    return st;
}

/* What the sweep measures with: the swept viewing and its exposures, and what every part of it
 * shares. */
typedef struct sweep {
    const gp_gamut *gamut;
    gp__inks_table *table;
    const gp_viewing_config *swept;
    const double *swept_exposures;
    const uint8_t *q;
    const gp__samples *samples;
    const sampled_groups *sg;
    gp__shown_frames what;
    double gain_cap[GP_MAX_FRAMES];
    float *real; /* the chunk's groups' appearances */
    gp__shown *sh;
} sweep;

/* The swept frames which[0 .. m), a chunk at a time (the samples' groups' appearances held for
 * those frames only): their small copies and gain caps, then what each shows (seen); with
 * `last` set, in order until a frame shows *last or past it (in the way the schedule runs), or
 * TURNED_BACK from the darkest shown before: past that the sweep decides no frame's place, and
 * the frames after are neither made nor searched (*m gets how many were). */
static gp_status
sweep_part(gp_ctx *ctx, sweep *sw, const int *which, int *m, const double *last, gp_seen *seen)
{
    const gp_viewing_config *swept = sw->swept;
    const int frames = swept->frames, chunk = frames_at_once(swept);
    const size_t used = sw->sg->colors.count;
    const double sign = sw->swept_exposures[0] >= sw->swept_exposures[frames - 1] ? 1 : -1;
    gp_status st = GP_OK;
    bool passed = false;
    int done = 0;
    double darkest = HUGE_VAL; /* sign * the darkest exposure shown so far */
    for (int i0 = 0; st == GP_OK && i0 < *m && !passed; i0 += chunk) {
        const int n = *m - i0 < chunk ? *m - i0 : chunk;
        gp_viewing_config part = *swept;
        double cap[GP_MAX_FRAMES];
        for (int i = 0; i < n; i++)
            part.half_angles_deg[i] = swept->half_angles_deg[which[i0 + i]];
        part.frames = n;
        st = inks_seen_part(ctx, sw->gamut, sw->table, &part, 0, n, sw->q, sw->sg->group, used,
                            sw->real, 3 * (size_t)n);
        if (st == GP_OK)
            st = gp__seen_gain_caps(ctx, &sw->sg->colors, sw->real, n, cap);
        if (st != GP_OK)
            break;
        for (int i = 0; i < n; i++)
            sw->gain_cap[which[i0 + i]] = cap[i];
        fill_copies(ctx, sw->sg, sw->real, which + i0, n, sw->sh);
        /* searched STOP_BATCH at a time when the sweep may stop within the chunk (the same
         * frames searched on any number of threads) */
        const int batch = last ? STOP_BATCH : n;
        for (int j0 = 0; st == GP_OK && j0 < n && !passed; j0 += batch) {
            const int b = n - j0 < batch ? n - j0 : batch;
            st = gp__shown_search(sw->sh, &sw->what, which + i0 + j0, b, seen);
            for (int i = j0; st == GP_OK && last && i < j0 + b; i++) {
                const int t = which[i0 + i];
                if (!(seen->shown_ssim_per_frame[t] > 0))
                    continue;
                const double e = sign * seen->shown_exposure_per_frame[t];
                passed = passed || e <= sign * *last || e >= darkest + TURNED_BACK;
                darkest = e < darkest ? e : darkest;
            }
            done = i0 + j0 + b;
        }
    }
    *m = done;
    return st;
}

/* The sweep measured coarse to fine: every other swept frame (and the last), in order until one
 * shows the schedule's last exposure or past it; then the frames between two of those whose
 * exposures some frame of the schedule lies between (where a frame will move to), or where
 * either shows none, or beside the darkest (where the frames past the sweep's reach go). The
 * other frames between are not made: where the sweep does not cross a frame's exposure from one
 * to the next, it places no frame there. The candidates' targets are made for the measure of
 * the schedule `exposures` (frames_of), a wider grid than the sweep's, into *targets. */
static gp_status
sweep_shown(gp_ctx *ctx, sweep *sw, const double *exposures, int frames_of, gp_seen *seen,
            gp__shown_targets **targets)
{
    const int frames = sw->swept->frames, chunk = frames_at_once(sw->swept);
    const size_t used = sw->sg->colors.count;
    sw->real = gp__alloc_array(ctx, used ? used : 1, 3 * (size_t)chunk * sizeof(float));
    gp_status st = sw->real ? GP_OK : ctx->last_status;
    if (st == GP_OK)
        st = gp__shown_begin(ctx, sw->samples->width, sw->samples->height, frames,
                             chunk < frames ? chunk : frames, NULL, &sw->sh);
    if (st == GP_OK) {
        fill_image(sw->samples, gp__shown_image_copy(sw->sh));
        st = gp__shown_targets_create(sw->sh, exposures, frames_of, GP__SHOWN_REACH, sw->what.key,
                                      targets);
    }
    if (st == GP_OK)
        gp__shown_use_targets(sw->sh, *targets);
    int coarse[GP_MAX_FRAMES], fine[GP_MAX_FRAMES], m = 0, f = 0;
    for (int t = 0; t < frames; t += 2)
        coarse[m++] = t;
    if ((frames - 1) % 2)
        coarse[m++] = frames - 1;
    if (st == GP_OK)
        st = sweep_part(ctx, sw, coarse, &m, &exposures[frames_of - 1], seen);
    /* where the sweep shows its darkest (the first such), and the frames beyond its reach go */
    const double sign = exposures[0] >= exposures[frames_of - 1] ? 1 : -1;
    int darkest = -1;
    for (int i = 0; i < m; i++) {
        const int k = coarse[i];
        if (seen->shown_ssim_per_frame[k] > 0 &&
            (darkest < 0 || sign * seen->shown_exposure_per_frame[k] <
                                sign * seen->shown_exposure_per_frame[darkest]))
            darkest = k;
    }
    for (int i = 0; st == GP_OK && i + 1 < m; i++) {
        const int k = coarse[i], k2 = coarse[i + 1];
        if (k2 - k < 2)
            continue;
        const double a = seen->shown_exposure_per_frame[k], b = seen->shown_exposure_per_frame[k2];
        bool between = !(seen->shown_ssim_per_frame[k] > 0 && seen->shown_ssim_per_frame[k2] > 0) ||
                       k == darkest || k2 == darkest;
        for (int t = 0; t < frames_of && !between; t++)
            between = (exposures[t] - a) * (exposures[t] - b) <= 0;
        if (between)
            fine[f++] = k + 1;
    }
    if (st == GP_OK && f > 0)
        st = sweep_part(ctx, sw, fine, &f, NULL, seen);
    if (st == GP_OK) {
        st = gp__shown_end(sw->sh, &sw->what, seen);
        sw->sh = NULL;
    }
    gp__shown_abort(sw->sh);
    gp__free(ctx, sw->real);
    return st;
}

/* The brightest and the darkest exposure the swept frames searched show; false if none shows
 * any. */
static bool
shown_reach(const gp_seen *seen, int frames, double reach[2])
{
    reach[0] = -HUGE_VAL;
    reach[1] = HUGE_VAL;
    for (int k = 0; k < frames; k++)
        if (seen->shown_ssim_per_frame[k] > 0) {
            reach[0] = fmax(reach[0], seen->shown_exposure_per_frame[k]);
            reach[1] = fmin(reach[1], seen->shown_exposure_per_frame[k]);
        }
    return reach[0] >= reach[1];
}

gp_status
gp__frames_where_shown(gp_ctx *ctx, const gp_gamut *gamut, gp__inks_table *table,
                       const gp_viewing *viewing, const double *exposures, double key,
                       const gp__colors *colors, const uint8_t *q, const gp__samples *samples,
                       gp_viewing_config *moved, gp__sweep_left *left)
{
    memset(left, 0, sizeof *left);
    gp_viewing_config swept;
    double swept_exposures[GP_MAX_FRAMES], reach[2];
    sampled_groups sg;
    memset(&sg, 0, sizeof sg);
    gp_seen *seen = gp__calloc_array(ctx, 1, sizeof *seen);
    gp_status st = seen ? GP_OK : ctx->last_status;
    if (st == GP_OK)
        st = gp_viewing_sweep_config(ctx, viewing, exposures, &swept, swept_exposures);
    if (st == GP_OK)
        st = sampled_groups_of(ctx, samples, colors, &sg);
    sweep sw = {.gamut = gamut,
                .table = table,
                .swept = &swept,
                .swept_exposures = swept_exposures,
                .q = q,
                .samples = samples,
                .sg = &sg};
    sw.what = (gp__shown_frames){swept_exposures, key, sw.gain_cap, false, SWEEP_REACH, true};
    if (st == GP_OK)
        st = sweep_shown(ctx, &sw, exposures, gp_viewing_frames(viewing), seen, &left->targets);
    *moved = *gp_viewing_get_config(viewing);
    /* a print that shows no exposure anywhere (a black image: no target is informative) keeps
     * the placed frames */
    const bool shows = st == GP_OK && shown_reach(seen, swept.frames, reach);
    if (shows)
        st = gp_viewing_where_shown(ctx, &swept, seen->shown_exposure_per_frame,
                                    seen->shown_ssim_per_frame, exposures,
                                    gp_viewing_frames(viewing), moved);
    if (shows && st == GP_OK) {
        moved->frames_where_shown = 1;
        memcpy(moved->shown_reach_stops, reach, sizeof reach);
    }
    /* where the samples are every pixel, the moved frames' copies are made from their groups */
    if (shows && st == GP_OK && samples->step == 1) {
        left->groups = gp__alloc_array(ctx, 1, sizeof *left->groups);
        st = left->groups ? GP_OK : ctx->last_status;
    }
    if (left->groups)
        *left->groups = sg;
    else
        sampled_free(ctx, &sg);
    gp__free(ctx, seen);
    return st;
}

void
gp__sweep_left_free(gp_ctx *ctx, gp__sweep_left *left)
{
    gp__shown_targets_destroy(left->targets);
    if (left->groups)
        sampled_free(ctx, left->groups);
    gp__free(ctx, left->groups);
    memset(left, 0, sizeof *left);
}

gp_status
gp__moved_copies(gp_ctx *ctx, const gp__sweep_left *left, const gp__samples *samples,
                 const float *real, int frames, float **out)
{
    *out = NULL;
    const sampled_groups *g = left->groups;
    if (!g)
        return GP_OK;
    const size_t plane = 3 * (g->blocks ? g->blocks : 1);
    float *planes = gp__alloc_array(ctx, 1 + (size_t)frames, plane * sizeof(float));
    if (!planes)
        return ctx->last_status;
    float *frame[GP_MAX_FRAMES];
    for (int t = 0; t < frames; t++)
        frame[t] = planes + (size_t)(1 + t) * plane;
    fill_image(samples, planes);
    fill_planes(ctx, g, real, true, frames, frame);
    *out = planes;
    return GP_OK;
}
