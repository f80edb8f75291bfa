/* SPDX-License-Identifier: MIT */
/*
 * The fit's files (docs/calibration.md): the geometry file that gives each photograph its light
 * and camera directions (gp_fit_geometry_read, through json-c) and the fit report JSON
 * (gp_fit_report_write), which copies the separation the chart's layout recorded.
 */
#include "calibration/fit_internal.h"
#include "core/atomic.h"
#include "core/input.h"
#include "core/json_file.h"
#include "core/json_string.h"

#include <json-c/json.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static bool
is_number(json_object *v)
{
    return json_object_is_type(v, json_type_double) || json_object_is_type(v, json_type_int);
}

/* A direction of 3 finite numbers with z > 0. */
static bool
get_direction(json_object *v, double d[3])
{
    if (!json_object_is_type(v, json_type_array) || json_object_array_length(v) != 3)
        return false;
    for (size_t i = 0; i < 3; i++) {
        json_object *x = json_object_array_get_idx(v, i);
        if (!is_number(x) || !isfinite(d[i] = json_object_get_double(x)))
            return false;
    }
    return d[2] > 0;
}

/* An optional number at `key` in [lo, hi], *out kept when absent; false if bad. */
static bool
get_number(json_object *o, const char *key, double lo, double hi, double *out)
{
    json_object *v;
    if (!json_object_object_get_ex(o, key, &v))
        return true;
    if (!is_number(v))
        return false;
    double x = json_object_get_double(v);
    if (!isfinite(x) || x < lo || x > hi)
        return false;
    *out = x;
    return true;
}

/* The last component of a path. */
static const char *
base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

/* One entry's directions; the reason into why on failure. */
static bool
entry_directions(json_object *e, double light[3], double view[3], const char **why)
{
    json_object *l, *c, *sc;
    if (json_object_object_get_ex(e, "light", &l) || json_object_object_get_ex(e, "camera", &c)) {
        if (!json_object_object_get_ex(e, "light", &l) || !get_direction(l, light)) {
            *why = "\"light\" is not 3 numbers with z > 0";
            return false;
        }
        if (!json_object_object_get_ex(e, "camera", &c) || !get_direction(c, view)) {
            *why = "\"camera\" is not 3 numbers with z > 0";
            return false;
        }
        return true;
    }
    if (!json_object_object_get_ex(e, "scenario", &sc) ||
        !json_object_is_type(sc, json_type_string)) {
        *why = "neither \"light\" and \"camera\" nor a \"scenario\"";
        return false;
    }
    double h = NAN;
    json_object *hv;
    if (!json_object_object_get_ex(e, "half_angle_deg", &hv) ||
        !get_number(e, "half_angle_deg", 0, 80, &h) || !isfinite(h)) {
        *why = "\"half_angle_deg\" missing or outside 0-80";
        return false;
    }
    const char *name = json_object_get_string(sc);
    /* The viewing's geometry (src/viewing.c, set_frames). */
    if (strcmp(name, "light") == 0) {
        double v = 45;
        if (!get_number(e, "view_angle_deg", 0, 89, &v)) {
            *why = "\"view_angle_deg\" outside 0-89";
            return false;
        }
        gp__fit_polar(v, view);
        gp__fit_polar(2 * h - v, light);
    } else if (strcmp(name, "tilt") == 0) {
        double s = 45;
        if (!get_number(e, "separation_deg", 0, 170, &s)) {
            *why = "\"separation_deg\" outside 0-170";
            return false;
        }
        gp__fit_polar(s / 2 - h, view);
        gp__fit_polar(-(s / 2 + h), light);
    } else {
        *why = "\"scenario\" is neither \"light\" nor \"tilt\"";
        return false;
    }
    if (!(light[2] > 1e-6) || !(view[2] > 1e-6)) {
        *why = "the half angle puts the light or the camera below the print";
        return false;
    }
    return true;
}

/* One entry's optional focal length: "focal_length_px", or "focal_length_mm" with
 * "sensor_width_mm"; the reason into why on failure. */
static bool
entry_focal(json_object *e, gp_fit_photo *out, const char **why)
{
    json_object *v;
    out->focal_px = out->focal_mm = out->sensor_mm = 0;
    bool px = json_object_object_get_ex(e, "focal_length_px", &v);
    bool mm = json_object_object_get_ex(e, "focal_length_mm", &v);
    bool sensor = json_object_object_get_ex(e, "sensor_width_mm", &v);
    if (px && (mm || sensor)) {
        *why = "\"focal_length_px\" and \"focal_length_mm\": give one";
        return false;
    }
    if (px &&
        (!get_number(e, "focal_length_px", 1, 1e7, &out->focal_px) || !(out->focal_px >= 1))) {
        *why = "\"focal_length_px\" outside 1-1e7";
        return false;
    }
    if (mm != sensor) {
        *why = "\"focal_length_mm\" needs \"sensor_width_mm\" (the sensor's width, which the "
               "photo's full width spans) and the other way round";
        return false;
    }
    if (mm && (!get_number(e, "focal_length_mm", 1, 5000, &out->focal_mm) ||
               !get_number(e, "sensor_width_mm", 1, 500, &out->sensor_mm) ||
               !(out->focal_mm >= 1) || !(out->sensor_mm >= 1))) {
        *why = "\"focal_length_mm\" outside 1-5000 or \"sensor_width_mm\" outside 1-500";
        return false;
    }
    return true;
}

/* Each photo's directions from the parsed geometry file (consumed). */
static gp_status
geometry_entries(gp_ctx *ctx, const char *path, json_object *root, const char *const *paths,
                 int count, gp_fit_photo *out)
{
    gp_status st = GP_OK;
    json_object *list;
    if (!json_object_object_get_ex(root, "photos", &list) ||
        !json_object_is_type(list, json_type_array)) {
        json_object_put(root);
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "no \"photos\" array");
    }
    size_t n = json_object_array_length(list);
    for (int i = 0; i < count && st == GP_OK; i++) {
        out[i].path = paths[i];
        size_t found = n;
        for (size_t j = 0; j < n && found == n; j++) {
            json_object *e = json_object_array_get_idx(list, j), *f;
            if (!json_object_is_type(e, json_type_object) ||
                !json_object_object_get_ex(e, "file", &f) ||
                !json_object_is_type(f, json_type_string)) {
                st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                              "photos[%zu]: not an object with a \"file\" string", j);
                break;
            }
            const char *file = json_object_get_string(f);
            if (strcmp(file, paths[i]) == 0 || strcmp(base_name(file), base_name(paths[i])) == 0)
                found = j;
        }
        if (st != GP_OK)
            break;
        if (found == n) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                          "no entry for the photograph '%s' (the geometry file does not match "
                          "the photos)",
                          paths[i]);
            break;
        }
        const char *why = "";
        json_object *entry = json_object_array_get_idx(list, found);
        if (!entry_directions(entry, out[i].light, out[i].view, &why) ||
            !entry_focal(entry, &out[i], &why))
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "photos[%zu] ('%s'): %s", found,
                          base_name(paths[i]), why);
    }
    json_object_put(root);
    return st;
}

gp_status
gp__fit_geometry_parse(gp_ctx *ctx, const char *name, const uint8_t *data, size_t size,
                       const char *const *paths, int count, gp_fit_photo *out)
{
    json_object *root;
    gp_status st = gp__json_parse(ctx, name, "a geometry file", data, size, false, &root);
    return st == GP_OK ? geometry_entries(ctx, name, root, paths, count, out) : st;
}

gp_status
gp_fit_geometry_read(gp_ctx *ctx, const char *path, const char *const *paths, int count,
                     gp_fit_photo *out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!path || !paths || !out || count < 1)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_fit_geometry_read: bad arguments");
    json_object *root;
    gp_status st = gp__json_read_file(ctx, path, "a geometry file", false, &root);
    return st == GP_OK ? geometry_entries(ctx, path, root, paths, count, out) : st;
}

/* ---- the report ---- */

static int
cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

static void
write_ward(FILE *fp, const gp_ward *w)
{
    fprintf(fp,
            "{\"rho_d\": [%.6g, %.6g, %.6g], \"rho_s\": [%.6g, %.6g, %.6g], "
            "\"alpha\": [%.6g, %.6g, %.6g]}",
            (double)w->rho_d[0], (double)w->rho_d[1], (double)w->rho_d[2], (double)w->rho_s[0],
            (double)w->rho_s[1], (double)w->rho_s[2], (double)w->alpha[0], (double)w->alpha[1],
            (double)w->alpha[2]);
}

static void
write_report(FILE *fp, const gp_fit_result *r, const char *layout_path, const float *sorted,
             const double *halves)
{
    size_t K = r->combinations;
    const gp_gamut_levels *lv = gp_gamut_get_levels(r->gamut);
    fprintf(fp, "{\n  \"format\": \"glossprint fit report\",\n  \"version\": 1,\n");
    fprintf(fp, "  \"layout\": ");
    if (layout_path)
        gp__json_string(fp, layout_path);
    else
        fprintf(fp, "null");
    fprintf(fp, ",\n  \"levels\": %d,\n  \"combinations\": %zu,\n", lv->count[0], K);
    fprintf(fp, "  \"separation\": %s,\n", r->separation ? r->separation : "null");
    fprintf(fp, "  \"photos_used\": %d,\n  \"samples_clipped\": %llu,\n", r->photos,
            (unsigned long long)r->clipped);
    fprintf(fp, "  \"half_angles_deg\": [");
    for (int i = 0; i < r->photos; i++)
        fprintf(fp, "%s%.3f", i ? ", " : "", halves[i]);
    fprintf(fp, "],\n  \"photos\": [\n");
    for (int i = 0; i < r->photos; i++) {
        const gp__fit_photo_info *p = &r->info[i];
        fprintf(fp, "    {\"file\": ");
        gp__json_string(fp, p->path);
        fprintf(fp,
                ", \"page\": %d, \"markers_found\": %d, \"markers_on_page\": %d, "
                "\"marker_rms_px\": %.3f, \"view_model\": \"%s\", \"light\": [%.6f, %.6f, "
                "%.6f], \"camera\": [%.6f, %.6f, %.6f], ",
                p->page + 1, p->markers, p->markers_on_page, p->rms_px,
                p->close ? "pose" : "distant", p->light[0], p->light[1], p->light[2], p->view[0],
                p->view[1], p->view[2]);
        if (p->close) {
            /* From the page's centre, in mm. */
            double c[3] = {(p->camera[0] - 0.5 * p->page_w) * r->mm_per_px,
                           (p->camera[1] + 0.5 * p->page_h) * r->mm_per_px,
                           p->camera[2] * r->mm_per_px};
            fprintf(fp,
                    "\"camera_given\": [%.6f, %.6f, %.6f], \"pose_off_deg\": %.2f, "
                    "\"focal_length_px\": %.1f, \"camera_mm\": [%.1f, %.1f, %.1f], "
                    "\"distance_mm\": %.1f, \"half_angle_range_deg\": [%.3f, %.3f], ",
                    p->given[0], p->given[1], p->given[2], p->pose_deg, p->focal_px, c[0], c[1],
                    c[2], sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), p->half_range[0],
                    p->half_range[1]);
        }
        fprintf(fp,
                "\"half_angle_deg\": %.3f, \"exposure_scale\": %.6g, \"patches_sampled\": %zu, "
                "\"samples_clipped\": %llu}%s\n",
                p->half_deg, p->scale, p->patches, (unsigned long long)p->clipped,
                i + 1 < r->photos ? "," : "");
    }
    fprintf(fp, "  ],\n  \"references\": {\"white\": ");
    write_ward(fp, &r->white);
    fprintf(fp, ", \"metal\": ");
    write_ward(fp, &r->metal);
    fprintf(fp, "},\n  \"unit\": {\"white_rho_d\": %.6g},\n", r->config.white_rho_d);
    size_t worst = 0;
    for (size_t k = 1; k < K; k++)
        if (r->residual[k] > r->residual[worst])
            worst = k;
    float ink[4];
    gp_gamut_sample_ink(r->gamut, worst, ink);
    fprintf(fp,
            "  \"residual\": {\"median\": %.4g, \"p95\": %.4g, \"max\": %.4g, \"worst_ink\": "
            "[%g, %g, %g, %g]},\n",
            (double)sorted[K / 2], (double)sorted[(size_t)(0.95 * (double)(K - 1))],
            (double)sorted[K - 1], (double)ink[0], (double)ink[1], (double)ink[2], (double)ink[3]);
    fprintf(fp, "  \"residual_per_combination\": [");
    for (size_t k = 0; k < K; k++)
        fprintf(fp, "%s%.4g", k ? (k % 16 ? ", " : ",\n    ") : "\n    ", (double)r->residual[k]);
    fprintf(fp, "\n  ],\n  \"photos_per_combination\": [");
    for (size_t k = 0; k < K; k++)
        fprintf(fp, "%s%u", k ? (k % 32 ? ", " : ",\n    ") : "\n    ", (unsigned)r->used[k]);
    fprintf(fp, "\n  ]\n}\n");
}

gp_status
gp_fit_report_write(gp_ctx *ctx, const gp_fit_result *r, const char *layout_path, const char *path)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!r || !path)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_fit_report_write: bad arguments");
    float *sorted = gp__alloc_array(ctx, r->combinations, sizeof *sorted);
    double *halves = gp__alloc_array(ctx, (size_t)r->photos, sizeof *halves);
    if (!sorted || !halves) {
        gp__free(ctx, sorted);
        gp__free(ctx, halves);
        return GP_ERR_NOMEM;
    }
    memcpy(sorted, r->residual, r->combinations * sizeof *sorted);
    qsort(sorted, r->combinations, sizeof *sorted, cmp_float);
    for (int i = 0; i < r->photos; i++)
        halves[i] = r->info[i].half_deg;
    qsort(halves, (size_t)r->photos, sizeof *halves, gp__fit_cmp_double);
    gp__atomic a;
    gp_status st = gp__atomic_begin(ctx, path, &a);
    if (st == GP_OK) {
        write_report(a.fp, r, layout_path, sorted, halves);
        st = gp__atomic_commit(ctx, &a);
    }
    gp__free(ctx, sorted);
    gp__free(ctx, halves);
    return st;
}

/* ---- a job's separation against the chart's ---- */

/* The fit report beside a gamut, as `glossprint fit` names it (GAMUT.csv -> GAMUT.json).
 * Owned: gp__free; NULL when out of memory (reported). */
static char *
report_beside(gp_ctx *ctx, const char *gamut_path)
{
    const char *slash = strrchr(gamut_path, '/'), *dot = strrchr(gamut_path, '.');
    size_t stem =
        dot && (!slash || dot > slash + 1) ? (size_t)(dot - gamut_path) : strlen(gamut_path);
    char *p = gp__alloc(ctx, stem + sizeof ".json");
    if (p) {
        memcpy(p, gamut_path, stem);
        memcpy(p + stem, ".json", sizeof ".json");
    }
    return p;
}

/* Appends "name recorded / job's" to `out` when they differ; counts it. */
static void
differs(char *out, size_t cap, int *count, const char *name, const char *chart, const char *job)
{
    if (strcmp(chart, job) == 0)
        return;
    size_t n = strlen(out);
    snprintf(out + n, cap - n, "%s%s %s (this job: %s)", *count ? ", " : "", name, chart, job);
    (*count)++;
}

int
gp_fit_separation_check(gp_ctx *ctx, const char *gamut_path, const gp_separate_config *job)
{
    if (!ctx || !gamut_path || !job)
        return 0;
    char *path = report_beside(ctx, gamut_path);
    if (!path)
        return 0;
    json_object *root = NULL, *sep = NULL;
    int count = 0;
    if (access(path, R_OK) == 0 &&
        gp__json_read_file(ctx, path, "a fit report", false, &root) == GP_OK &&
        json_object_object_get_ex(root, "separation", &sep) &&
        json_object_is_type(sep, json_type_object)) {
        json_object *v;
        char chart[512], mine[512], why[2048] = "";
        const struct {
            const char *key, *name, *job;
        } texts[] = {
            {"press_profile", "press profile",
             job->press_profile ? job->press_profile : GP_SEPARATE_DEFAULT_PRESS_PROFILE},
            {"ink_profile", "ink profile", job->ink_profile ? job->ink_profile : "sRGB (built in)"},
            {"white_name", "white", job->white_name ? job->white_name : "White"},
        };
        for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++)
            if (json_object_object_get_ex(sep, texts[i].key, &v) &&
                json_object_is_type(v, json_type_string))
                differs(why, sizeof why, &count, texts[i].name, json_object_get_string(v),
                        texts[i].job);
        const struct {
            const char *key, *name;
            double job;
        } numbers[] = {
            {"intent", "intent", job->intent},
            {"black_point_compensation", "black-point compensation", job->black_point_compensation},
            {"tac_percent", "ink limit (%, 0: the profile's)", job->tac_percent},
        };
        for (size_t i = 0; i < sizeof numbers / sizeof numbers[0]; i++) {
            if (!json_object_object_get_ex(sep, numbers[i].key, &v))
                continue;
            double c = json_object_is_type(v, json_type_boolean) ? json_object_get_boolean(v)
                                                                 : json_object_get_double(v);
            snprintf(chart, sizeof chart, "%g", c);
            snprintf(mine, sizeof mine, "%g", numbers[i].job);
            differs(why, sizeof why, &count, numbers[i].name, chart, mine);
        }
        if (count)
            gp__warn(ctx, gamut_path,
                     "the gamut was measured on a chart separated with other settings: %s; the "
                     "press will not print this job as the gamut predicts (docs/calibration.md)",
                     why);
    } else {
        gp_ctx_clear_error(ctx);
    }
    json_object_put(root);
    gp__free(ctx, path);
    return count;
}
