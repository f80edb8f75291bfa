/* SPDX-License-Identifier: MIT */
/*
 * The report JSON beside an ink map (docs/report.md): where the solution came
 * from, every iteration, the exposures, the measures and the timings, written by a small writer
 * (escaped strings, 17 significant digits so numbers read back exactly, never NaN). Its reader
 * is report_read.c.
 */
#include "internal.h"
#include "core/atomic.h"
#include "core/json_string.h"

#include <math.h>
#include <string.h>

/* The writer's state: the file and whether the next value needs a comma before it. */
typedef struct writer {
    FILE *fp;
    int depth;
    bool comma[32];
} writer;

static void
indent(writer *w)
{
    fputc('\n', w->fp);
    for (int i = 0; i < w->depth; i++)
        fputs("  ", w->fp);
}

static void
put_string(writer *w, const char *s)
{
    gp__json_string(w->fp, s);
}

/* Starts a value: the comma, the line break and the key (NULL inside an array). */
static void
begin_value(writer *w, const char *key, bool newline)
{
    if (w->comma[w->depth])
        fputc(',', w->fp);
    w->comma[w->depth] = true;
    if (newline)
        indent(w);
    else if (w->comma[w->depth] && key == NULL)
        fputc(' ', w->fp);
    if (key) {
        put_string(w, key);
        fputs(": ", w->fp);
    }
}

static void
open_block(writer *w, const char *key, char c)
{
    begin_value(w, key, true);
    fputc(c, w->fp);
    w->depth++;
    w->comma[w->depth] = false;
}

static void
close_block(writer *w, char c)
{
    bool had = w->comma[w->depth];
    w->depth--;
    if (had)
        indent(w);
    fputc(c, w->fp);
}

static void
put_number(writer *w, const char *key, double v)
{
    begin_value(w, key, key != NULL);
    if (isfinite(v))
        fprintf(w->fp, "%.17g", v);
    else
        fputs("null", w->fp); /* JSON has no NaN or infinity */
}

static void
put_int(writer *w, const char *key, long long v)
{
    begin_value(w, key, key != NULL);
    fprintf(w->fp, "%lld", v);
}

static void
put_text(writer *w, const char *key, const char *s)
{
    begin_value(w, key, true);
    if (s)
        put_string(w, s);
    else
        fputs("null", w->fp);
}

static void
put_bool(writer *w, const char *key, bool v)
{
    begin_value(w, key, true);
    fputs(v ? "true" : "false", w->fp);
}

/* An array of numbers on one line. */
static void
put_array(writer *w, const char *key, const double *v, int n)
{
    begin_value(w, key, true);
    fputc('[', w->fp);
    for (int i = 0; i < n; i++)
        fprintf(w->fp, i ? ", %.17g" : "%.17g", isfinite(v[i]) ? v[i] : 0.0);
    fputc(']', w->fp);
}

static void
write_report(writer *w, const gp_report_source *src, const gp_solution *sol)
{
    const gp_metrics *m = gp_solution_metrics(sol);
    const gp_timing *t = gp_solution_timing(sol);
    int frames = gp_solution_frames(sol);
    const char *method = gp_solution_method(sol);
    fputc('{', w->fp);
    w->depth = 1;
    w->comma[1] = false;

    open_block(w, "input", '{');
    put_text(w, "path", src->input_path);
    put_int(w, "width", src->image ? gp_image_width(src->image) : gp_solution_width(sol));
    put_int(w, "height", src->image ? gp_image_height(src->image) : gp_solution_height(sol));
    put_number(w, "key", gp_solution_key(sol));
    put_number(w, "image_range_stops", m->image_range_stops);
    close_block(w, '}');

    /* What a reader checks the ink map against: a map and a report of two runs differ here. */
    if (src->inkmap_path || src->inkmap_sha256) {
        open_block(w, "inkmap", '{');
        put_text(w, "path", src->inkmap_path);
        put_text(w, "sha256", src->inkmap_sha256);
        close_block(w, '}');
    }

    open_block(w, "gamut", '{');
    put_text(w, "source", src->gamut_path ? "csv" : "virtual press");
    put_text(w, "path", src->gamut_path);
    if (src->gamut) {
        const gp_gamut_levels *lv = gp_gamut_get_levels(src->gamut);
        double counts[4] = {lv->count[0], lv->count[1], lv->count[2], lv->count[3]};
        put_array(w, "levels", counts, 4);
        put_int(w, "samples", (long long)gp_gamut_sample_count(src->gamut));
    }
    close_block(w, '}');

    open_block(w, "viewing", '{');
    if (src->viewing) {
        const gp_viewing_config *v = gp_viewing_get_config(src->viewing);
        put_text(w, "scenario", v->scenario == GP_SCENARIO_TILT ? "tilt" : "light");
        put_int(w, "frames", v->frames);
        put_number(w, "view_angle_deg", v->view_angle_deg);
        put_number(w, "separation_deg", v->separation_deg);
        put_number(w, "half_angle_min_deg", v->half_angle_min_deg);
        put_bool(w, "half_angle_min_auto", v->half_angle_min_auto != 0);
        put_number(w, "half_angle_max_deg", v->half_angle_max_deg);
        put_text(
            w, "half_angles",
            v->frames_where_shown
                ? "where shown"
                : (v->half_angles_listed ? (v->half_angles_auto ? "auto" : "listed") : "even"));
        if (v->frames_where_shown && v->shown_reach_stops[0] >= v->shown_reach_stops[1])
            put_array(w, "shown_reach_stops", v->shown_reach_stops, 2);
        if (v->press_changes_to_deg > v->press_changes_from_deg) {
            double changes[2] = {v->press_changes_from_deg, v->press_changes_to_deg};
            put_array(w, "press_changes_deg", changes, 2);
        }
        put_array(w, "light_rgb", v->light_rgb, 3);
        put_number(w, "ambient_ratio", v->ambient_ratio);
        put_array(w, "ambient_rgb", v->ambient_rgb, 3);
        put_text(w, "probe", v->probe_path);
        put_number(w, "probe_rotate_deg", v->probe_rotate_deg);
        put_text(w, "normalize", gp_normalize_name(v->normalize));
        double half[GP__MAX_FRAMES];
        int nf = gp_viewing_frames(src->viewing);
        nf = nf > GP__MAX_FRAMES ? GP__MAX_FRAMES : nf;
        for (int i = 0; i < nf; i++)
            half[i] = gp_viewing_half_angle_deg(src->viewing, i);
        put_array(w, "half_angles_deg", half, nf);
    } else {
        put_int(w, "frames", frames);
    }
    close_block(w, '}');

    open_block(w, "method", '{');
    put_text(w, "name", method);
    if (strcmp(method, "eval") == 0) {
        put_text(w, "exposures", gp_solution_exposures_given(sol) ? "given" : "fitted");
        put_text(w, "inkmap", src->inkmap_path);
    } else {
        const gp_optimize_config *c = gp_solution_config(sol);
        put_bool(w, "exact", c->exact != 0);
        put_number(w, "bin_stops", c->exact ? 0.0 : c->bin_stops);
        put_text(w, "init",
                 c->init == GP_INIT_PERCENTILE ? "percentile"
                                               : (c->init == GP_INIT_SWEEP ? "sweep" : "minmax"));
        put_number(w, "percentile", c->percentile);
        put_int(w, "neighbours", c->neighbours);
        put_int(w, "iterations_cap", c->iterations);
        put_int(w, "best_iteration", gp_solution_best_iteration(sol));
    }
    close_block(w, '}');

    open_block(w, "iterations", '[');
    for (int i = 0; i < gp_solution_iteration_count(sol); i++) {
        gp_iteration it = GP_ITERATION_INIT;
        if (gp_solution_iteration(sol, i, &it) != GP_OK)
            break;
        open_block(w, NULL, '{');
        put_number(w, "objective", it.objective);
        put_number(w, "rmse", it.rmse);
        put_array(w, "exposures", it.exposures, frames);
        close_block(w, '}');
    }
    close_block(w, ']');

    put_array(w, "exposures", gp_solution_exposures(sol), frames);

    open_block(w, "metrics", '{');
    const gp_seen *seen = &m->seen;
    open_block(w, "seen", '{');
    put_int(w, "frames_shown", seen->frames_shown);
    put_int(w, "shown_distinct", seen->shown_distinct);
    put_number(w, "shown_span_stops", seen->shown_span_stops);
    put_array(w, "shown_exposure_per_frame", seen->shown_exposure_per_frame, frames);
    put_array(w, "shown_ssim_per_frame", seen->shown_ssim_per_frame, frames);
    put_number(w, "median_ssim", seen->median_ssim);
    put_number(w, "median_de2000", seen->median_de2000);
    put_number(w, "coverage", seen->coverage);
    put_int(w, "informative_frames", seen->informative_frames);
    put_int(w, "distinct_exposures", seen->distinct_exposures);
    put_bool(w, "monotone", seen->monotone != 0);
    put_array(w, "ssim_per_frame", seen->ssim_per_frame, frames);
    put_array(w, "de2000_per_frame", seen->de2000_per_frame, frames);
    put_array(w, "gain_stops_per_frame", seen->gain_stops_per_frame, frames);
    double informative[GP__MAX_FRAMES];
    for (int f = 0; f < frames; f++)
        informative[f] = seen->informative_per_frame[f];
    put_array(w, "informative_per_frame", informative, frames);
    close_block(w, '}');
    put_number(w, "rmse", m->rmse);
    put_array(w, "rmse_per_frame", m->rmse_per_frame, frames);
    put_number(w, "exposure_span_stops", m->exposure_span_stops);
    put_number(w, "image_range_stops", m->image_range_stops);
    put_number(w, "inversion_rate", m->inversion_rate);
    close_block(w, '}');

    const struct {
        const char *name;
        double seconds;
    } stages[] = {{"read", src->read_s},
                  {"appearance", src->appearance_s},
                  {"setup", t->setup},
                  {"ink", t->ink},
                  {"exposure", t->exposure},
                  {"inkmap", t->inkmap},
                  {"metrics", t->metrics},
                  {"frames", t->frames},
                  {"total", src->read_s + src->appearance_s + t->total}};
    open_block(w, "timing_s", '{');
    for (size_t i = 0; i < sizeof stages / sizeof stages[0]; i++)
        put_number(w, stages[i].name, stages[i].seconds);
    close_block(w, '}');

    w->depth = 0;
    fputs("\n}\n", w->fp);
}

gp_status
gp_report_write(gp_ctx *ctx, const char *path, const gp_report_source *source,
                const gp_solution *solution)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    gp_report_source full = GP_REPORT_SOURCE_INIT;
    if (!path || !source || !solution || !gp__options_prefix(&full, source, sizeof full))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_report_write: bad arguments");
    source = &full;
    gp__atomic a;
    gp_status st = gp__atomic_begin(ctx, path, &a);
    if (st != GP_OK)
        return st;
    writer w;
    memset(&w, 0, sizeof w);
    w.fp = a.fp;
    write_report(&w, source, solution);
    return gp__atomic_commit(ctx, &a);
}
