/* SPDX-License-Identifier: MIT */
/*
 * The optimization driver (Dong 2012, Sec. 3.3: ink step, exposure step, until Eq. 1 no longer
 * falls), the two passes over the rows (gather.h, write_pass.h), gp_evaluate and the
 * solution's accessors. Our method's steps are in ink_step.c and exposure_step.c, the paper's in
 * optimize_paper.c, the order passes that end ours in optimize_order.c.
 */
#include "optimize/job.h"
#include "image/image.h"
#include "formats/inkmap.h"
#include "measure/measure.h"
#include "optimize/exposure_step.h"
#include "optimize/frames_moved.h"
#include "optimize/ink_step.h"
#include "optimize/model.h"
#include "optimize/nearest.h"
#include "optimize/optimize_order.h"
#include "optimize/optimize_paper.h"
#include "optimize/targets.h"
#include "passes/gather.h"
#include "passes/groups.h"
#include "passes/pairs.h"
#include "passes/write_pass.h"
#include "image/colors.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* What gp_optimize and gp_evaluate return (the accessors are at the end of this file). */
struct gp_solution {
    gp_ctx *ctx;
    gp_inkmap *inkmap; /* NULL when the inks went out in rows */
    int32_t width, height;
    int frames;
    double exposures[GP__MAX_FRAMES];
    double key;
    gp_metrics metrics;
    gp_timing timing;
    const char *method;
    gp_optimize_config config;
    int exposures_given;
    int iter_count;
    int best;
    double *iter_objective; /* iterations cap */
    double *iter_rmse;
    double *iter_exposures; /* cap * frames */
    bool moved;             /* the frames were moved (config.move_frames) to moved_viewing's */
    gp_viewing_config moved_viewing;
};

/* Our method stops when an iteration lowers Eq. 1 by less than this fraction; on the sweep,
 * when it lowers the error as displayed by less than SWEEP_CONVERGED (its inks minimize Eq. 1,
 * its schedule the error as displayed: past the second or third iteration they trade small
 * amounts, courtyard's median SSIM 0.9447 after 2 iterations and 0.9446 after 10, in twice
 * the time; docs/seen.md). */
#define CONVERGED 1e-3
#define SWEEP_CONVERGED 1e-2
static void
job_free(gp__job *job)
{
    gp_ctx *ctx = job->ctx;
    gp__colors_free(ctx, &job->colors);
    gp__nn_destroy(job->nn);
    gp__free(ctx, job->ink);
    gp__free(ctx, job->q);
    gp__free(ctx, job->real);
    gp__free(ctx, job->order);
    gp__free(ctx, job->scratch);
    gp__free(ctx, job->fit_scratch);
    gp__free(ctx, job->coarse);
    gp__free(ctx, job->coarse_idx);
    memset(job, 0, sizeof *job);
}

static gp_status
solution_new(gp_ctx *ctx, int frames, int cap, gp_solution **out)
{
    gp_solution *s = gp__calloc_array(ctx, 1, sizeof *s);
    if (!s)
        return ctx->last_status;
    s->ctx = ctx;
    s->frames = frames;
    s->best = -1;
    s->metrics.size = sizeof s->metrics;
    s->config = (gp_optimize_config)GP_OPTIMIZE_INIT;
    if (cap > 0) {
        s->iter_objective = gp__alloc_array(ctx, (size_t)cap, sizeof(double));
        s->iter_rmse = gp__alloc_array(ctx, (size_t)cap, sizeof(double));
        s->iter_exposures = gp__alloc_array(ctx, (size_t)cap, (size_t)frames * sizeof(double));
        if (!s->iter_objective || !s->iter_rmse || !s->iter_exposures) {
            gp_solution_destroy(s);
            return ctx->last_status;
        }
    }
    *out = s;
    return GP_OK;
}

static gp_status
check_config(gp_ctx *ctx, const gp_optimize_config *c)
{
    if (c->method != GP_METHOD_DEFAULT && c->method != GP_METHOD_PAPER)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "unknown method %d", (int)c->method);
    if (c->iterations < 1 || c->iterations > 1000)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "iterations %d (limit 1..1000)",
                        c->iterations);
    if (c->neighbours < 1 || c->neighbours > GP__MAX_NEIGHBOURS)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "neighbours %d (limit 1..%d)", c->neighbours,
                        GP__MAX_NEIGHBOURS);
    if (!c->exact && !(c->bin_stops > 0 && c->bin_stops <= 2))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "bin_stops %g (limit (0, 2])", c->bin_stops);
    return GP_OK;
}

/* Each colour's printed appearance: the 8-bit ink q[c] through the model. */
static float *
colour_appearance(gp_ctx *ctx, const gp__model *m, const uint8_t *q, size_t count)
{
    float *real = gp__alloc_array(ctx, count ? count : 1, (size_t)m->dims * sizeof(float));
    if (!real)
        return NULL;
    int64_t n = (int64_t)count;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int64_t c = 0; c < n; c++)
        gp__model_eval_u8(m, q + (size_t)c * 4, real + (size_t)c * (size_t)m->dims);
    return real;
}

/* The iterations of gp_optimize on the colour table, from the initial exposures in job: the
 * printed inks into best_q and the exposures into best_s. */
static gp_status
iterate(gp__job *job, const gp_optimize_config *cfg, const gp__pairs *pairs, gp_solution *sol,
        uint8_t *best_q, double *best_s)
{
    gp_ctx *ctx = job->ctx;
    size_t count = job->colors.count;
    gp_status st = gp__colors_order(ctx, &job->colors, &job->order, &job->order_n);
    if (st == GP_OK)
        st = cfg->method == GP_METHOD_PAPER
                 ? gp__nn_build(ctx, job->model.table, job->model.samples, job->dims, &job->nn)
                 : gp__coarse_build(job);
    if (st == GP_OK) {
        job->ink = gp__alloc_array(ctx, count, 4 * sizeof(float));
        job->q = gp__alloc_array(ctx, count, 4);
        job->real = gp__alloc_array(ctx, count, (size_t)job->dims * sizeof(float));
        job->scratch = gp__alloc_array(ctx, count, 3 * sizeof(float));
        if (!job->ink || !job->q || !job->real || !job->scratch)
            st = ctx->last_status;
    }
    memcpy(job->s, job->s_init, sizeof job->s);
    memcpy(best_s, job->s_init, (size_t)job->frames * sizeof(double));
    double best_obj = DBL_MAX, prev_obj = DBL_MAX;
    double norm = 3.0 * (double)job->colors.pixels * (double)job->frames;
    for (int it = 0; st == GP_OK && it < cfg->iterations; it++) {
        job->iteration = it;
        double t0 = gp_clock_seconds();
        st = cfg->method == GP_METHOD_PAPER ? gp__paper_ink_step(job) : gp__ink_step(job);
        /* the inks are the last iteration's, and so the exposure step would find what it
         * found: this iteration would repeat the last one, which did not lower Eq. 1 enough */
        if (st != GP_OK || job->inks_unchanged)
            break;
        double t1 = gp_clock_seconds();
        if (cfg->method == GP_METHOD_PAPER)
            gp__paper_exposure_step(job);
        else
            gp__exposure_step(job);
        double obj = gp__job_objective(job, job->s);
        /* the sweep (ours only) keeps and stops on what its steps minimize, the error as
         * displayed, which its exposure step has just computed */
        double kept = job->sweep_gap > 0 ? job->shown : obj;
        double t2 = gp_clock_seconds();
        sol->timing.ink += t1 - t0;
        sol->timing.exposure += t2 - t1;
        sol->iter_objective[it] = obj;
        sol->iter_rmse[it] = sqrt(obj / norm);
        memcpy(sol->iter_exposures + (size_t)it * (size_t)job->frames, job->s,
               (size_t)job->frames * sizeof(double));
        sol->iter_count = it + 1;
        if (kept < best_obj) {
            best_obj = kept;
            sol->best = it;
            memcpy(best_q, job->q, count * 4);
            memcpy(best_s, job->s, (size_t)job->frames * sizeof(double));
        }
        st = gp__progress(ctx, "optimize", (uint64_t)it + 1, (uint64_t)cfg->iterations);
        if (st != GP_OK)
            break;
        /* Eq. 1 no longer falls: the paper stops at the first rise; ours (whose steps never
         * raise it) when the fall is negligible */
        const double converged = job->sweep_gap > 0 ? SWEEP_CONVERGED : CONVERGED;
        if (cfg->method == GP_METHOD_PAPER ? kept >= prev_obj : kept >= prev_obj * (1 - converged))
            break;
        prev_obj = kept;
    }
    /* The order passes trade Eq. 1 for the inversion rate; on the sweep they show fewer frames
     * at their own exposure (measured: docs/seen.md), so it goes without them. */
    if (st == GP_OK && pairs)
        st = gp__share_inks(job, best_q, best_s);
    if (st == GP_OK && pairs)
        st = gp__repair_order(job, pairs, best_q, best_s);
    return st;
}

/* The end of gp_optimize_rows and gp_evaluate_rows: the solution to the caller with its total
 * time, or destroyed on an error. */
static gp_status
solution_hand_over(gp_solution *sol, gp_status st, double t_start, gp_solution **out)
{
    if (st != GP_OK) {
        gp_solution_destroy(sol);
        return st;
    }
    sol->timing.total = gp_clock_seconds() - t_start;
    *out = sol;
    return GP_OK;
}

/* The inks chosen: the frames moved to where the print shows each one's exposure
 * (frames_moved.c), and the colours' appearances at the moved frames into *real (left NULL
 * where the print shows no exposure anywhere and the frames stay); what the sweep leaves for
 * pass 2's shown measure into *left, and where it can, the moved frames' small copies into
 * *copies (else NULL: pass 2 makes them from its pixels). */
static gp_status
move_frames(gp_ctx *ctx, const gp_gamut *gamut, const gp_optimize_config *cfg,
            const gp__gathered *g, const gp__job *job, const uint8_t *best_q, const double *best_s,
            gp_solution *sol, float **real, gp__sweep_left *left, float **copies)
{
    double t0 = gp_clock_seconds();
    if (gp_viewing_frames(cfg->move_frames) != job->frames)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_optimize_config.move_frames: %d frames, the appearance table %d",
                        gp_viewing_frames(cfg->move_frames), job->frames);
    const size_t count = job->colors.count;
    gp__inks_table table;
    gp_status st = gp__inks_table_init(ctx, &job->model, best_q, count, &table);
    if (st == GP_OK)
        st = gp__frames_where_shown(ctx, gamut, &table, cfg->move_frames, best_s, job->key,
                                    &job->colors, best_q, &g->samples, &sol->moved_viewing, left);
    sol->moved = st == GP_OK && sol->moved_viewing.frames_where_shown;
    if (sol->moved) {
        *real = gp__alloc_array(ctx, count ? count : 1, (size_t)job->dims * sizeof(float));
        st = *real ? gp__inks_seen(ctx, gamut, &table, &sol->moved_viewing, best_q, count, *real)
                   : ctx->last_status;
        if (st == GP_OK)
            st = gp__moved_copies(ctx, left, &g->samples, *real, job->frames, copies);
        sol->moved = st == GP_OK;
    }
    gp__inks_table_free(ctx, &table);
    sol->timing.frames = gp_clock_seconds() - t0;
    return st;
}

gp_status
gp_optimize_rows(gp_ctx *ctx, int32_t width, int32_t height, gp_read_rows_fn read, void *read_user,
                 const gp_gamut *gamut, const gp_appearance *appearance,
                 const gp_optimize_config *config, gp_write_inks_fn write, void *write_user,
                 gp_solution **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!out || !read || !gamut || !appearance || width < 1 || height < 1)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_optimize_rows: bad arguments");
    *out = NULL;
    double t_start = gp_clock_seconds();
    gp_optimize_config cfg = GP_OPTIMIZE_INIT;
    if (config && !gp__options_prefix(&cfg, config, sizeof cfg))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_optimize_config: bad size %zu",
                        config->size);
    gp_status st = check_config(ctx, &cfg);
    if (st != GP_OK)
        return st;
    gp__job job;
    memset(&job, 0, sizeof job);
    job.ctx = ctx;
    st = gp__model_init(ctx, gamut, appearance, &job.model);
    if (st != GP_OK)
        return st;
    job.frames = job.model.frames;
    job.dims = job.model.dims;
    job.neighbours = cfg.neighbours;
    job.sweep_gap =
        cfg.method == GP_METHOD_DEFAULT && cfg.init == GP_INIT_SWEEP ? GP__SWEEP_GAP : 0;
    bool order_passes = cfg.method != GP_METHOD_PAPER && job.sweep_gap == 0;
    gp_solution *sol = NULL;
    st = solution_new(ctx, job.frames, cfg.iterations, &sol);
    if (st != GP_OK)
        return st;
    sol->width = width;
    sol->height = height;
    sol->method = cfg.method == GP_METHOD_PAPER ? "paper" : "default";
    sol->config = cfg;
    sol->config.move_frames = NULL; /* borrowed for the call only */
    gp__row_source rows = {width, height, read, read_user};
    gp__gathered g;
    const int32_t samples = cfg.move_frames ? GP__FRAMES_MOVED_SAMPLES : 0;
    st = gp__gather(ctx, &rows, NULL, cfg.exact ? 0.0 : cfg.bin_stops, order_passes, samples,
                    job.frames, &g);
    if (st != GP_OK) {
        gp_solution_destroy(sol);
        return st;
    }
    job.key = g.stats.key;
    gp__exposures_from(ctx, &g.stats, g.hist, g.hist_total, job.frames, cfg.init, cfg.percentile,
                       job.s_init);
    st = gp__groups_colors(ctx, g.groups, job.key, &job.colors);
    size_t count = job.colors.count;
    uint8_t *best_q = st == GP_OK ? gp__alloc_array(ctx, count ? count : 1, 4) : NULL;
    if (st == GP_OK && !best_q)
        st = ctx->last_status;
    sol->key = job.key;
    sol->timing.setup = gp_clock_seconds() - t_start;
    double best_s[GP__MAX_FRAMES];
    if (st == GP_OK)
        st = iterate(&job, &cfg, order_passes ? g.pairs : NULL, sol, best_q, best_s);
    float *real = NULL, *copies = NULL;
    gp__sweep_left left = {NULL, NULL};
    if (st == GP_OK && cfg.move_frames)
        st = move_frames(ctx, gamut, &cfg, &g, &job, best_q, best_s, sol, &real, &left, &copies);
    if (st == GP_OK && !real && !(real = colour_appearance(ctx, &job.model, best_q, count)))
        st = ctx->last_status;
    if (st == GP_OK) {
        memcpy(sol->exposures, best_s, (size_t)job.frames * sizeof(double));
        double t0 = gp_clock_seconds(), write_s = 0;
        gp__measure_setup ms = {width,       height, job.frames, job.key,      best_s,
                                &job.colors, real,   false,      left.targets, copies};
        st = gp__write_pass(ctx, &rows, NULL, g.groups, best_q, write, write_user, &ms,
                            &sol->metrics, &write_s);
        sol->metrics.image_range_stops = g.stats.range_stops;
        sol->timing.inkmap = write_s;
        sol->timing.metrics = gp_clock_seconds() - t0 - write_s;
    }
    gp__sweep_left_free(ctx, &left);
    gp__free(ctx, copies);
    gp__free(ctx, real);
    gp__free(ctx, best_q);
    job_free(&job);
    gp__gathered_free(ctx, &g);
    return solution_hand_over(sol, st, t_start, out);
}

gp_status
gp_optimize(gp_ctx *ctx, const gp_image *image, const gp_gamut *gamut,
            const gp_appearance *appearance, const gp_optimize_config *config, gp_solution **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!out || !image || !gamut || !appearance)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_optimize: bad arguments");
    *out = NULL;
    gp_inkmap *map = NULL;
    gp_status st = gp_inkmap_create(ctx, image->width, image->height, &map);
    if (st == GP_OK)
        st = gp_optimize_rows(ctx, image->width, image->height, gp__image_rows, (void *)image,
                              gamut, appearance, config, gp__inkmap_put_rows, map, out);
    if (st != GP_OK) {
        gp_inkmap_destroy(map);
        return st;
    }
    (*out)->inkmap = map;
    return GP_OK;
}

/* The exact least-squares exposure of every frame over the groups (each at its mean colour,
 * weighted by its pixels) and their printed appearances. */
static gp_status
fit_exposures(gp_ctx *ctx, const gp__colors *colors, const float *real, int frames,
              double *exposures)
{
    uint32_t *order = NULL;
    size_t order_n = 0, count = colors->count;
    gp_status st = gp__colors_order(ctx, colors, &order, &order_n);
    float *a = st == GP_OK ? gp__alloc_array(ctx, count ? count : 1, 3 * sizeof(float)) : NULL;
    if (st == GP_OK && !a)
        st = ctx->last_status;
    for (int t = 0; st == GP_OK && t < frames; t++) {
        for (size_t c = 0; c < count; c++)
            for (int ch = 0; ch < 3; ch++)
                a[c * 3 + (size_t)ch] = real[c * 3 * (size_t)frames + (size_t)t * 3 + (size_t)ch];
        exposures[t] = gp__exposure_fit(order_n, order, colors->h, colors->weight, a,
                                        -GP__EXPOSURE_LIMIT, GP__EXPOSURE_LIMIT);
    }
    gp__free(ctx, order);
    gp__free(ctx, a);
    return st;
}

gp_status
gp_evaluate_rows(gp_ctx *ctx, int32_t width, int32_t height, gp_read_rows_fn read, void *read_user,
                 gp_read_inks_fn read_inks, void *inks_user, const gp_gamut *gamut,
                 const gp_appearance *appearance, const double *exposures, gp_solution **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!out || !read || !read_inks || !gamut || !appearance || width < 1 || height < 1)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_evaluate_rows: bad arguments");
    *out = NULL;
    double t_start = gp_clock_seconds();
    gp__model m;
    gp_status st = gp__model_init(ctx, gamut, appearance, &m);
    if (st != GP_OK)
        return st;
    if (exposures)
        for (int t = 0; t < m.frames; t++)
            if (!isfinite(exposures[t]) || fabs(exposures[t]) > GP__EXPOSURE_LIMIT)
                return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                                "exposure of frame %d is %g (limit +-%g stops)", t, exposures[t],
                                GP__EXPOSURE_LIMIT);
    gp_solution *sol = NULL;
    st = solution_new(ctx, m.frames, 0, &sol);
    if (st != GP_OK)
        return st;
    sol->method = "eval";
    sol->width = width;
    sol->height = height;
    gp__row_source rows = {width, height, read, read_user};
    gp__ink_source inks = {read_inks, inks_user};
    gp__gathered g;
    gp_optimize_config defaults = GP_OPTIMIZE_INIT;
    st = gp__gather(ctx, &rows, &inks, defaults.bin_stops, false, 0, m.frames, &g);
    if (st != GP_OK) {
        gp_solution_destroy(sol);
        return st;
    }
    sol->key = g.stats.key;
    gp__colors colors;
    st = gp__groups_colors(ctx, g.groups, g.stats.key, &colors);
    uint8_t *q = NULL;
    float *real = NULL;
    if (st == GP_OK) {
        size_t count = colors.count;
        q = gp__alloc_array(ctx, count ? count : 1, 4);
        if (q) {
            for (size_t c = 0; c < count; c++)
                memcpy(q + c * 4, gp__groups_ink(g.groups, c), 4);
            real = colour_appearance(ctx, &m, q, count);
        }
        if (!q || !real)
            st = ctx->last_status;
    }
    if (st == GP_OK && exposures) {
        memcpy(sol->exposures, exposures, (size_t)m.frames * sizeof(double));
        sol->exposures_given = 1;
    } else if (st == GP_OK) {
        st = fit_exposures(ctx, &colors, real, m.frames, sol->exposures);
    }
    sol->timing.exposure = gp_clock_seconds() - t_start;
    if (st == GP_OK) {
        double t0 = gp_clock_seconds();
        gp__measure_setup ms = {width,   height, m.frames, g.stats.key, sol->exposures,
                                &colors, real,   false,    NULL,        NULL};
        st =
            gp__write_pass(ctx, &rows, &inks, g.groups, NULL, NULL, NULL, &ms, &sol->metrics, NULL);
        sol->metrics.image_range_stops = g.stats.range_stops;
        sol->timing.metrics = gp_clock_seconds() - t0;
    }
    gp__free(ctx, q);
    gp__free(ctx, real);
    gp__colors_free(ctx, &colors);
    gp__gathered_free(ctx, &g);
    return solution_hand_over(sol, st, t_start, out);
}

gp_status
gp_evaluate(gp_ctx *ctx, const gp_image *image, const gp_gamut *gamut,
            const gp_appearance *appearance, const gp_inkmap *inkmap, const double *exposures,
            gp_solution **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!out || !image || !gamut || !appearance || !inkmap)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_evaluate: bad arguments");
    *out = NULL;
    int32_t width = gp_inkmap_width(inkmap), height = gp_inkmap_height(inkmap);
    if (image->width != width || image->height != height)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "the ink map is %dx%d and the image %dx%d: sizes differ", (int)width,
                        (int)height, (int)image->width, (int)image->height);
    gp_inkmap *copy = NULL;
    gp_status st = gp_inkmap_create(ctx, width, height, &copy);
    if (st == GP_OK) {
        memcpy(gp_inkmap_data(copy), gp_inkmap_data_const(inkmap),
               (size_t)width * (size_t)height * 4);
        st = gp_evaluate_rows(ctx, image->width, image->height, gp__image_rows, (void *)image,
                              gp__inkmap_get_rows, (void *)inkmap, gamut, appearance, exposures,
                              out);
    }
    if (st != GP_OK) {
        gp_inkmap_destroy(copy);
        return st;
    }
    (*out)->inkmap = copy;
    return GP_OK;
}

void
gp_solution_destroy(gp_solution *solution)
{
    if (!solution)
        return;
    gp_inkmap_destroy(solution->inkmap);
    void *owned[] = {solution->iter_objective, solution->iter_rmse, solution->iter_exposures,
                     solution};
    gp__free_each(solution->ctx, owned, sizeof owned / sizeof owned[0]);
}

const gp_inkmap *
gp_solution_inkmap(const gp_solution *solution)
{
    return solution->inkmap;
}

int32_t
gp_solution_width(const gp_solution *solution)
{
    return solution->width;
}

int32_t
gp_solution_height(const gp_solution *solution)
{
    return solution->height;
}

int
gp_solution_frames(const gp_solution *solution)
{
    return solution->frames;
}

const double *
gp_solution_exposures(const gp_solution *solution)
{
    return solution->exposures;
}

double
gp_solution_key(const gp_solution *solution)
{
    return solution->key;
}

const gp_metrics *
gp_solution_metrics(const gp_solution *solution)
{
    return &solution->metrics;
}

const gp_viewing_config *
gp_solution_moved_viewing(const gp_solution *solution)
{
    return solution->moved ? &solution->moved_viewing : NULL;
}

const gp_timing *
gp_solution_timing(const gp_solution *solution)
{
    return &solution->timing;
}

const char *
gp_solution_method(const gp_solution *solution)
{
    return solution->method;
}

const gp_optimize_config *
gp_solution_config(const gp_solution *solution)
{
    return &solution->config;
}

int
gp_solution_exposures_given(const gp_solution *solution)
{
    return solution->exposures_given;
}

int
gp_solution_iteration_count(const gp_solution *solution)
{
    return solution->iter_count;
}

gp_status
gp_solution_iteration(const gp_solution *solution, int i, gp_iteration *out)
{
    if (i < 0 || i >= solution->iter_count)
        return gp__fail(solution->ctx, GP_ERR_INVALID_ARG, NULL,
                        "iteration %d of %d does not exist", i, solution->iter_count);
    if (!out || !gp__output_size_ok(out->size, sizeof *out))
        return gp__fail(solution->ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_solution_iteration: bad arguments (initialize the iteration with "
                        "GP_ITERATION_INIT)");
    gp_iteration full = GP_ITERATION_INIT;
    full.objective = solution->iter_objective[i];
    full.rmse = solution->iter_rmse[i];
    full.exposures = solution->iter_exposures + (size_t)i * (size_t)solution->frames;
    gp__output_copy(out, &full);
    return GP_OK;
}

int
gp_solution_best_iteration(const gp_solution *solution)
{
    return solution->best;
}
