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
#include "optimize/sampled_groups.h"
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

/* The small copies of the swept frames which[0 .. n), from their groups' appearances real. */
static void
fill_copies(gp_ctx *ctx, const gp__sampled_groups *g, const float *real, const int *which, int n,
            gp__shown *sh)
{
    float *frame[GP_MAX_FRAMES];
    for (int t = 0; t < n; t++)
        frame[t] = gp__shown_frame_copy(sh, which[t]);
    gp__sampled_copies(ctx, g, real, false, n, frame);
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
    const gp__sampled_groups *sg;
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
        gp__sampled_image(sw->samples, gp__shown_image_copy(sw->sh));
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
    gp__sampled_groups sg;
    memset(&sg, 0, sizeof sg);
    gp_seen *seen = gp__calloc_array(ctx, 1, sizeof *seen);
    gp_status st = seen ? GP_OK : ctx->last_status;
    if (st == GP_OK)
        st = gp_viewing_sweep_config(ctx, viewing, exposures, &swept, swept_exposures);
    if (st == GP_OK)
        st = gp__sampled_groups_of(ctx, samples, colors, &sg);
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
        gp__sampled_groups_free(ctx, &sg);
    gp__free(ctx, seen);
    return st;
}

void
gp__sweep_left_free(gp_ctx *ctx, gp__sweep_left *left)
{
    gp__shown_targets_destroy(left->targets);
    if (left->groups)
        gp__sampled_groups_free(ctx, left->groups);
    gp__free(ctx, left->groups);
    memset(left, 0, sizeof *left);
}

gp_status
gp__moved_copies(gp_ctx *ctx, gp__sweep_left *left, const gp__samples *samples, const float *real,
                 int frames, float **out)
{
    *out = NULL;
    const gp__sampled_groups *g = left->groups;
    if (!g)
        return GP_OK;
    const size_t plane = 3 * (g->blocks ? g->blocks : 1);
    float *planes = gp__alloc_array(ctx, 1 + (size_t)frames, plane * sizeof(float));
    if (!planes)
        return ctx->last_status;
    float *frame[GP_MAX_FRAMES];
    for (int t = 0; t < frames; t++)
        frame[t] = planes + (size_t)(1 + t) * plane;
    gp__sampled_image(samples, planes);
    gp__sampled_copies(ctx, g, real, true, frames, frame);
    *out = planes;
    /* the copies are all that pass 2 needs of the groups: not held through it */
    gp__sampled_groups_free(ctx, left->groups);
    gp__free(ctx, left->groups);
    left->groups = NULL;
    return GP_OK;
}
