/* SPDX-License-Identifier: MIT */
/*
 * The report JSON read back through json-c (report.c writes it; docs/report.md): the whole
 * report for render and report (gp_report_read), or only its exposures, for eval --exposures
 * (gp_report_read_exposures). A value that is there must be right; only a missing one keeps
 * its default.
 */
#include "optimize/targets.h"
#include "checked.h"
#include "core/input.h"
#include "core/json_file.h"

#include <json-c/json.h>
#include <math.h>
#include <stddef.h>
#include <string.h>
#include <sys/stat.h>

static bool
is_number(json_object *v)
{
    return json_object_is_type(v, json_type_double) || json_object_is_type(v, json_type_int);
}

/* The exposures of an array, each a finite number of at most GP__EXPOSURE_LIMIT stops. */
static gp_status
read_exposure_array(gp_ctx *ctx, const char *path, json_object *arr, double *exposures, int max,
                    int *count)
{
    if (!json_object_is_type(arr, json_type_array))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "\"exposures\" is not an array of numbers");
    size_t n = json_object_array_length(arr);
    if (n == 0 || n > (size_t)max)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "%zu exposures (expected 1..%d)", n, max);
    for (size_t i = 0; i < n; i++) {
        json_object *v = json_object_array_get_idx(arr, i);
        if (!is_number(v))
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "exposure %zu is not a number", i);
        double d = json_object_get_double(v);
        if (!isfinite(d) || fabs(d) > GP__EXPOSURE_LIMIT)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "exposure %zu is %g (limit +-%g stops)", i,
                            d, GP__EXPOSURE_LIMIT);
        exposures[i] = d;
    }
    *count = (int)n;
    return GP_OK;
}

/* ---- the whole report ---- */

/* A report being read: the file's path for the messages and the context. */
typedef struct reader {
    gp_ctx *ctx;
    const char *path;
} reader;

static gp_status
reject(const reader *r, const char *key, const char *why)
{
    return gp__fail(r->ctx, GP_ERR_BAD_INPUT, r->path, "%s: %s", key, why);
}

/* The value at `key` of `o`, if there is one that is not null. */
static json_object *
member(json_object *o, const char *key)
{
    json_object *v;
    if (!json_object_object_get_ex(o, key, &v) || json_object_is_type(v, json_type_null))
        return NULL;
    return v;
}

/* The object at `key` of the root, or NULL (a section that is not an object is skipped, as a
 * missing one). */
static json_object *
section(json_object *root, const char *key)
{
    json_object *v = member(root, key);
    return v && json_object_is_type(v, json_type_object) ? v : NULL;
}

/* A number at `key` in [lo, hi] into *out if present. */
static gp_status
get_number(const reader *r, json_object *o, const char *key, double lo, double hi, double *out)
{
    json_object *v;
    if (!json_object_object_get_ex(o, key, &v))
        return GP_OK;
    if (!is_number(v))
        return reject(r, key, "not a number");
    double x = json_object_get_double(v);
    if (!isfinite(x) || x < lo || x > hi) {
        char why[128];
        snprintf(why, sizeof why, "%g is out of range (%g to %g)", x, lo, hi);
        return reject(r, key, why);
    }
    *out = x;
    return GP_OK;
}

/* A string at `key` into *out (NULL if absent or null). */
static gp_status
get_string(const reader *r, json_object *o, const char *key, const char **out)
{
    json_object *v = member(o, key);
    *out = NULL;
    if (!v)
        return GP_OK;
    if (!json_object_is_type(v, json_type_string))
        return reject(r, key, "not a string");
    *out = json_object_get_string(v);
    return GP_OK;
}

/* One of two words at `key`: *out 0 or 1, untouched if absent. */
static gp_status
get_choice(const reader *r, json_object *o, const char *key, const char *zero, const char *one,
           int *out)
{
    const char *t;
    gp_status st = get_string(r, o, key, &t);
    if (st != GP_OK || !t)
        return st;
    if (strcmp(t, zero) != 0 && strcmp(t, one) != 0) {
        char why[128];
        snprintf(why, sizeof why, "'%.40s' is neither %s nor %s", t, zero, one);
        return reject(r, key, why);
    }
    *out = strcmp(t, one) == 0;
    return GP_OK;
}

/* An array of n numbers in [lo, hi] (n at most GP_MAX_FRAMES), when the key is there. */
static gp_status
get_numbers(const reader *r, json_object *o, const char *key, size_t n, double lo, double hi,
            const char *why_length, const char *why_value, double *out)
{
    json_object *v;
    if (!json_object_object_get_ex(o, key, &v))
        return GP_OK;
    if (!json_object_is_type(v, json_type_array) || json_object_array_length(v) != n)
        return reject(r, key, why_length);
    double got[GP_MAX_FRAMES];
    for (size_t i = 0; i < n; i++) {
        json_object *e = json_object_array_get_idx(v, i);
        double x = json_object_get_double(e);
        if (!is_number(e) || !isfinite(x) || x < lo || x > hi)
            return reject(r, key, why_value);
        got[i] = x;
    }
    memcpy(out, got, n * sizeof *out);
    return GP_OK;
}

static gp_status
get_rgb(const reader *r, json_object *o, const char *key, double out[3])
{
    return get_numbers(r, o, key, 3, 0, 1e30, "not an array of 3 numbers",
                       "not an array of 3 finite numbers >= 0", out);
}

static bool
file_exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

/* A path the report names, as gp_report_read documents, into *out (NULL for none or ""). */
static gp_status
get_path(const reader *r, json_object *o, const char *key, char **out)
{
    const char *p;
    gp_status st = get_string(r, o, key, &p);
    if (st != GP_OK || !p || !*p)
        return st;
    const char *slash = strrchr(r->path, '/');
    if (p[0] != '/' && !file_exists(p) && slash) {
        size_t dir = (size_t)(slash - r->path) + 1, n = strlen(p) + 1, total;
        if (!gp__size_add(dir, n, &total))
            return gp__fail(r->ctx, GP_ERR_LIMIT, r->path, "%s: too long", key);
        char *joined = gp__alloc(r->ctx, total);
        if (!joined)
            return r->ctx->last_status;
        memcpy(joined, r->path, dir);
        memcpy(joined + dir, p, n);
        if (file_exists(joined)) {
            *out = joined;
            return GP_OK;
        }
        gp__free(r->ctx, joined);
    }
    *out = gp__strdup(r->ctx, p);
    return *out ? GP_OK : r->ctx->last_status;
}

/* The report's viewing, over the defaults. */
static gp_status
read_viewing(const reader *r, json_object *vw, gp_report_info *info)
{
    gp_viewing_config *c = info->viewing;
    int k = -1;
    double frames = -1;
    gp_status st = get_choice(r, vw, "scenario", "light", "tilt", &k);
    if (st == GP_OK && k >= 0)
        c->scenario = k ? GP_SCENARIO_TILT : GP_SCENARIO_LIGHT;
    if (st == GP_OK)
        st = get_number(r, vw, "frames", 1, GP_MAX_FRAMES, &frames);
    if (st == GP_OK && frames >= 0) {
        if (frames != floor(frames))
            return reject(r, "frames", "not a whole number");
        c->frames = (int)frames;
    }
    if (st == GP_OK)
        st = get_number(r, vw, "view_angle_deg", -89.999, 89.999, &c->view_angle_deg);
    if (st == GP_OK)
        st = get_number(r, vw, "separation_deg", 0, 179.999, &c->separation_deg);
    if (st == GP_OK)
        st = get_number(r, vw, "half_angle_min_deg", -89.999, 89.999, &c->half_angle_min_deg);
    if (st == GP_OK)
        st = get_number(r, vw, "half_angle_max_deg", -89.999, 89.999, &c->half_angle_max_deg);
    /* the frames where the print was made: a placement fitted to its gamut is not remade */
    json_object *listed;
    if (st == GP_OK && json_object_object_get_ex(vw, "half_angles_deg", &listed)) {
        st = get_numbers(r, vw, "half_angles_deg", (size_t)c->frames, -89.999, 89.999,
                         "not an array of one half angle per frame",
                         "not an array of half angles in (-90, 90) degrees", c->half_angles_deg);
        for (int t = 1; st == GP_OK && t < c->frames; t++)
            if (!(c->half_angles_deg[t] > c->half_angles_deg[t - 1]))
                return reject(r, "half_angles_deg", "not strictly rising");
        c->half_angles_listed = 1;
        c->half_angles_auto = 0;
        c->half_angle_min_auto = 0;
    }
    /* how the frames were placed: moved to where the print shows them, or not */
    const char *placed = NULL;
    if (st == GP_OK)
        st = get_string(r, vw, "half_angles", &placed);
    if (st == GP_OK && placed && strcmp(placed, "where shown") != 0 &&
        strcmp(placed, "auto") != 0 && strcmp(placed, "listed") != 0 && strcmp(placed, "even") != 0)
        return reject(r, "half_angles", "not one of where shown, auto, listed or even");
    if (st == GP_OK && placed && c->half_angles_listed &&
        c->size >= offsetof(gp_viewing_config, frames_where_shown) + sizeof(int))
        c->frames_where_shown = strcmp(placed, "where shown") == 0;
    if (st == GP_OK)
        st = get_rgb(r, vw, "light_rgb", c->light_rgb);
    if (st == GP_OK)
        st = get_number(r, vw, "ambient_ratio", 0, 1e6, &c->ambient_ratio);
    if (st == GP_OK)
        st = get_rgb(r, vw, "ambient_rgb", c->ambient_rgb);
    if (st == GP_OK)
        st = get_number(r, vw, "probe_rotate_deg", -1e6, 1e6, &c->probe_rotate_deg);
    if (st == GP_OK)
        st = get_path(r, vw, "probe", &info->probe_path);
    c->probe_path = info->probe_path;
    const char *t = NULL;
    if (st == GP_OK)
        st = get_string(r, vw, "normalize", &t);
    if (st == GP_OK && t && !gp_normalize_parse(t, &c->normalize))
        return reject(r, "normalize", "not one of white, global and frame");
    return st;
}

/* The virtual press's levels: four equal whole numbers from 2 to 256. */
static gp_status
read_levels(const reader *r, json_object *lv, int *levels)
{
    const char *why = "not an array of 4 equal levels from 2 to 256";
    if (!json_object_is_type(lv, json_type_array) || json_object_array_length(lv) != 4)
        return reject(r, "gamut.levels", why);
    int n0 = 0;
    for (size_t i = 0; i < 4; i++) {
        json_object *e = json_object_array_get_idx(lv, i);
        int64_t n = json_object_is_type(e, json_type_int) ? json_object_get_int64(e) : 0;
        if (n < 2 || n > 256 || (i > 0 && n != n0))
            return reject(r, "gamut.levels", why);
        n0 = (int)n;
    }
    *levels = n0;
    return GP_OK;
}

static gp_status
read_report(const reader *r, json_object *root, gp_report_info *info)
{
    gp_status st = GP_OK;
    json_object *o, *lv;
    if ((o = section(root, "viewing")) != NULL)
        st = read_viewing(r, o, info);
    if (st == GP_OK && (o = section(root, "gamut")) != NULL) {
        st = get_path(r, o, "path", &info->gamut_path);
        if (st == GP_OK && !info->gamut_path && json_object_object_get_ex(o, "levels", &lv))
            st = read_levels(r, lv, &info->gamut_levels);
    }
    if (st == GP_OK && (o = section(root, "input")) != NULL)
        st = get_path(r, o, "path", &info->input_path);
    if (st == GP_OK && (o = section(root, "method")) != NULL) {
        const char *t = NULL;
        st = get_string(r, o, "init", &t);
        if (st == GP_OK && t) {
            if (strcmp(t, "sweep") == 0)
                info->init = GP_INIT_SWEEP;
            else if (strcmp(t, "percentile") == 0)
                info->init = GP_INIT_PERCENTILE;
            else if (strcmp(t, "minmax") == 0)
                info->init = GP_INIT_MINMAX;
            else
                return reject(r, "init", "not one of sweep, minmax and percentile");
        }
        if (st == GP_OK)
            st = get_number(r, o, "percentile", 1e-9, 49.999999, &info->percentile);
    }
    if (st == GP_OK && (o = section(root, "inkmap")) != NULL) {
        st = get_path(r, o, "path", &info->inkmap_path);
        const char *d = NULL;
        if (st == GP_OK)
            st = get_string(r, o, "sha256", &d);
        if (st == GP_OK && d) {
            size_t n = strspn(d, "0123456789abcdef");
            if (n != GP_SHA256_HEX_SIZE - 1 || d[n])
                return reject(r, "inkmap.sha256", "not 64 lowercase hexadecimal digits");
            memcpy(info->inkmap_sha256, d, GP_SHA256_HEX_SIZE);
        }
    }
    if (st == GP_OK && json_object_object_get_ex(root, "exposures", &o))
        st = read_exposure_array(r->ctx, r->path, o, info->exposures, GP_MAX_FRAMES,
                                 &info->exposure_count);
    return st;
}

/* Frees the paths of `info` whose fields lie within its first `size` bytes (`inside`) or past
 * them (!inside), and forgets them. */
static void
clear_paths(gp_ctx *ctx, gp_report_info *info, size_t size, bool inside)
{
    char **paths[4] = {&info->probe_path, &info->gamut_path, &info->input_path, &info->inkmap_path};
    for (int i = 0; i < 4; i++) {
        size_t end = (size_t)((char *)paths[i] - (char *)info) + sizeof(char *);
        if ((end <= size) == inside) {
            gp__free(ctx, *paths[i]);
            *paths[i] = NULL;
        }
    }
}

gp_status
gp_report_read(gp_ctx *ctx, const char *path, gp_report_info *info)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    /* An output struct: the caller's size says how many of its fields to fill. */
    size_t given = info ? info->size : 0;
    if (!path || !gp__output_size_ok(given, sizeof(gp_report_info)))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "gp_report_read: bad arguments (initialize the info with "
                        "GP_REPORT_INFO_INIT)");
    /* The caller's viewing, if its struct has room for the pointer and gives one. */
    gp_viewing_config *viewing =
        given >= offsetof(gp_report_info, viewing) + sizeof info->viewing ? info->viewing : NULL;
    if (viewing && !gp__output_size_ok(viewing->size, sizeof *viewing))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "gp_report_read: bad arguments (initialize the info's viewing with "
                        "GP_VIEWING_INIT)");
    gp_report_info full = GP_REPORT_INFO_INIT;
    gp_viewing_config full_viewing = GP_VIEWING_INIT;
    full.viewing = &full_viewing;
    json_object *root;
    gp_status st = gp__json_read_file(ctx, path, "a report JSON", false, &root);
    if (st != GP_OK)
        return st;
    reader r = {ctx, path};
    st = read_report(&r, root, &full);
    json_object_put(root);
    if (st != GP_OK) {
        clear_paths(ctx, &full, 0, false);
        return st;
    }
    /* The paths the caller's struct has no room for are not handed over. */
    clear_paths(ctx, &full, given, false);
    if (viewing) {
        full_viewing.probe_path = full.probe_path;
        gp__output_copy(viewing, &full_viewing);
    }
    full.viewing = viewing;
    memcpy(info, &full, given);
    info->size = given;
    return GP_OK;
}

void
gp_report_info_clear(gp_ctx *ctx, gp_report_info *info)
{
    if (!ctx || !info || info->size <= sizeof info->size)
        return;
    size_t size = info->size < sizeof *info ? info->size : sizeof *info;
    clear_paths(ctx, info, size, true);
    if (offsetof(gp_report_info, viewing) + sizeof info->viewing <= size && info->viewing &&
        info->viewing->size >= offsetof(gp_viewing_config, probe_path) + sizeof(char *))
        info->viewing->probe_path = NULL;
}

/* ---- the exposures only ---- */

gp_status
gp_report_read_exposures(gp_ctx *ctx, const char *path, double *exposures, int max, int *count)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!path || !exposures || !count || max < 1)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_report_read_exposures: bad arguments");
    *count = 0;
    json_object *root;
    gp_status st = gp__json_read_file(ctx, path, "JSON", true, &root);
    if (st != GP_OK)
        return st;
    json_object *arr = root;
    if (json_object_is_type(root, json_type_object) &&
        !json_object_object_get_ex(root, "exposures", &arr))
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "no \"exposures\" array in the report");
    if (st == GP_OK)
        st = read_exposure_array(ctx, path, arr, exposures, max, count);
    json_object_put(root);
    return st;
}
