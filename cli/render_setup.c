/* SPDX-License-Identifier: MIT */
/*
 * What render and report share: they look at a print that `glossprint print` made, so its
 * report JSON (beside the ink map by default) supplies the viewing, the gamut, the exposures and
 * the input, and the command line overrides any of them.
 */
#include "render_setup.h"
#include "viewing_opts.h"

#include <errno.h>
#include <json-c/json.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static bool
file_exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

static char *
dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}

/* INKS.tif -> INKS.json, as `print` names its report. */
static char *
json_beside(const char *inkmap)
{
    size_t len = strlen(inkmap);
    const char *dot = strrchr(inkmap, '.'), *slash = strrchr(inkmap, '/');
    if (dot && (!slash || dot > slash) && dot != inkmap)
        len = (size_t)(dot - inkmap);
    char *p = malloc(len + sizeof ".json");
    if (p) {
        memcpy(p, inkmap, len);
        memcpy(p + len, ".json", sizeof ".json");
    }
    return p;
}

/* A report JSON being read: a value that is there must be right, or the command stops with
 * exit 2 naming the file and the key; only a value that is missing keeps its default. */
typedef struct json_reader {
    const char *path;
    bool bad; /* an error was printed */
} json_reader;

static bool
reject(json_reader *r, const char *key, const char *why)
{
    if (!r->bad)
        cli_error(CLI_BAD_INPUT, "%s: %s: %s", r->path, key, why);
    r->bad = true;
    return false;
}

/* A number at `key` in [lo, hi]: false if missing (nothing said) or bad (rejected). */
static bool
get_number(json_reader *r, json_object *o, const char *key, double lo, double hi, double *out)
{
    json_object *v;
    if (!json_object_object_get_ex(o, key, &v))
        return false;
    if (!json_object_is_type(v, json_type_double) && !json_object_is_type(v, json_type_int))
        return reject(r, key, "not a number");
    double x = json_object_get_double(v);
    if (!isfinite(x) || x < lo || x > hi) {
        char why[128];
        snprintf(why, sizeof why, "%g is out of range (%g to %g)", x, lo, hi);
        return reject(r, key, why);
    }
    *out = x;
    return true;
}

static const char *
get_string(json_reader *r, json_object *o, const char *key)
{
    json_object *v;
    if (!json_object_object_get_ex(o, key, &v) || json_object_is_type(v, json_type_null))
        return NULL;
    if (!json_object_is_type(v, json_type_string)) {
        reject(r, key, "not a string");
        return NULL;
    }
    return json_object_get_string(v);
}

/* One of two words at `key`: 0 or 1, -1 if missing or bad (rejected). */
static int
get_choice(json_reader *r, json_object *o, const char *key, const char *zero, const char *one)
{
    const char *t = get_string(r, o, key);
    if (!t)
        return -1;
    if (strcmp(t, zero) == 0 || strcmp(t, one) == 0)
        return strcmp(t, one) == 0;
    char why[128];
    snprintf(why, sizeof why, "'%.40s' is neither %s nor %s", t, zero, one);
    reject(r, key, why);
    return -1;
}

static void
get_rgb(json_reader *r, json_object *o, const char *key, double out[3])
{
    json_object *v;
    if (!json_object_object_get_ex(o, key, &v))
        return;
    if (!json_object_is_type(v, json_type_array) || json_object_array_length(v) != 3) {
        reject(r, key, "not an array of 3 numbers");
        return;
    }
    double rgb[3];
    for (size_t i = 0; i < 3; i++) {
        json_object *e = json_object_array_get_idx(v, i);
        double x = json_object_get_double(e);
        if ((!json_object_is_type(e, json_type_double) && !json_object_is_type(e, json_type_int)) ||
            !isfinite(x) || x < 0 || x > 1e30) {
            reject(r, key, "not an array of 3 finite numbers >= 0");
            return;
        }
        rgb[i] = x;
    }
    memcpy(out, rgb, sizeof rgb);
}

/* A path the report names: as written if it exists from here, else beside the report (print
 * wrote paths as given on its command line, relative to the folder it ran in). Owned: free. */
static char *
beside_report(const char *report, const char *p)
{
    if (p[0] == '/' || file_exists(p))
        return dup_string(p);
    const char *slash = strrchr(report, '/');
    if (!slash)
        return dup_string(p);
    size_t dir = (size_t)(slash - report) + 1, n = strlen(p) + 1;
    char *joined = malloc(dir + n);
    if (!joined)
        return NULL;
    memcpy(joined, report, dir);
    memcpy(joined + dir, p, n);
    if (file_exists(joined))
        return joined;
    free(joined);
    return dup_string(p);
}

/* The report's viewing, over the defaults; a field it lacks keeps its default. */
static void
viewing_from_json(json_reader *r, json_object *vw, cli_setup *s)
{
    gp_viewing_config *c = &s->viewing_config;
    double x;
    int k = get_choice(r, vw, "scenario", "light", "tilt");
    if (k >= 0)
        c->scenario = k ? GP_SCENARIO_TILT : GP_SCENARIO_LIGHT;
    if (get_number(r, vw, "frames", 1, 256, &x)) {
        if (x != floor(x))
            reject(r, "frames", "not a whole number");
        c->frames = (int)x;
    }
    if (get_number(r, vw, "view_angle_deg", -89.999, 89.999, &x))
        c->view_angle_deg = x;
    if (get_number(r, vw, "separation_deg", 0, 179.999, &x))
        c->separation_deg = x;
    if (get_number(r, vw, "half_angle_min_deg", -89.999, 89.999, &x))
        c->half_angle_min_deg = x;
    if (get_number(r, vw, "half_angle_max_deg", -89.999, 89.999, &x))
        c->half_angle_max_deg = x;
    get_rgb(r, vw, "light_rgb", c->light_rgb);
    if (get_number(r, vw, "ambient_ratio", 0, 1e6, &x))
        c->ambient_ratio = x;
    get_rgb(r, vw, "ambient_rgb", c->ambient_rgb);
    if (get_number(r, vw, "probe_rotate_deg", -1e6, 1e6, &x))
        c->probe_rotate_deg = x;
    const char *t = get_string(r, vw, "probe");
    if (t && *t) {
        s->probe_path = beside_report(r->path, t);
        c->probe_path = s->probe_path;
    }
    t = get_string(r, vw, "normalize");
    if (t && !gp_normalize_parse(t, &c->normalize))
        reject(r, "normalize", "not one of white, global and frame");
}

int
cli_setup_parse(cli_setup_args *a, const char *cmd, int argc, char **argv, int *i)
{
    const char *arg = argv[*i], *val = *i + 1 < argc ? argv[*i + 1] : NULL;
    gp_viewing_config scratch = GP_VIEWING_INIT;
    int at = *i;
    cli_viewing_result r = cli_viewing_parse(&scratch, cmd, argc, argv, i);
    if (r == CLI_VIEWING_ERROR)
        return -1;
    if (r == CLI_VIEWING_HANDLED) {
        if (a->viewing_argc == CLI_SETUP_MAX_VIEWING_ARGS) {
            cli_usage_error(cmd, "too many viewing options");
            return -1;
        }
        a->viewing_argi[a->viewing_argc++] = at;
        return 1;
    }
    const char **slot = strcmp(arg, "--json") == 0        ? &a->json
                        : strcmp(arg, "--gamut") == 0     ? &a->gamut
                        : strcmp(arg, "--exposures") == 0 ? &a->exposures
                                                          : NULL;
    if (slot) {
        if (!val || !*val) {
            cli_usage_error(cmd, "%s needs a file", arg);
            return -1;
        }
        *slot = val;
        (*i)++;
        return 1;
    }
    if (strcmp(arg, "--resize") == 0) {
        a->resize = true;
        return 1;
    }
    return 0;
}

static int
failed(gp_ctx *ctx, gp_status st)
{
    return cli_error(cli_exit_code(st), "%s", gp_ctx_last_error(ctx));
}

/* The virtual press's levels in the report: four equal whole numbers from 2 to 256. */
static void
levels_from_json(json_reader *r, json_object *lv, int *levels)
{
    const char *why = "not an array of 4 equal levels from 2 to 256";
    if (!json_object_is_type(lv, json_type_array) || json_object_array_length(lv) != 4) {
        reject(r, "gamut.levels", why);
        return;
    }
    int n0 = 0;
    for (size_t i = 0; i < 4; i++) {
        json_object *e = json_object_array_get_idx(lv, i);
        if (!json_object_is_type(e, json_type_int)) {
            reject(r, "gamut.levels", why);
            return;
        }
        int64_t n = json_object_get_int64(e);
        if (n < 2 || n > 256 || (i > 0 && n != n0)) {
            reject(r, "gamut.levels", why);
            return;
        }
        n0 = (int)n;
    }
    *levels = n0;
}

/* Reads the report JSON: the viewing, the gamut's path or levels, the input, the init rule. */
static int
load_json(gp_ctx *ctx, const char *path, cli_setup *s, char **gamut_path, int *levels,
          char **input_path)
{
    size_t size;
    gp_status st = gp_file_read(ctx, path, 0, &s->json_text, &size);
    if (st != GP_OK)
        return failed(ctx, st);
    json_tokener *tok = json_tokener_new();
    if (!tok)
        return cli_error(CLI_IO, "%s: out of memory", path);
    json_object *root =
        size <= INT32_MAX ? json_tokener_parse_ex(tok, s->json_text, (int)size) : NULL;
    enum json_tokener_error jerr = json_tokener_get_error(tok);
    size_t end = json_tokener_get_parse_end(tok);
    json_tokener_free(tok);
    if (!root || jerr != json_tokener_success || !json_object_is_type(root, json_type_object)) {
        json_object_put(root);
        return cli_error(CLI_BAD_INPUT, "%s: not a report JSON (%s)", path,
                         root && jerr == json_tokener_success ? "not an object"
                                                              : json_tokener_error_desc(jerr));
    }
    for (size_t i = end; i < size; i++)
        if (!strchr(" \t\r\n", s->json_text[i])) {
            json_object_put(root);
            return cli_error(CLI_BAD_INPUT, "%s: text after the JSON object at byte %zu", path, i);
        }
    json_reader r = {path, false};
    json_object *o;
    if (json_object_object_get_ex(root, "viewing", &o) && json_object_is_type(o, json_type_object))
        viewing_from_json(&r, o, s);
    if (json_object_object_get_ex(root, "gamut", &o) && json_object_is_type(o, json_type_object)) {
        const char *g = get_string(&r, o, "path");
        json_object *lv;
        if (g && *g)
            *gamut_path = beside_report(path, g);
        else if (json_object_object_get_ex(o, "levels", &lv))
            levels_from_json(&r, lv, levels);
    }
    if (json_object_object_get_ex(root, "input", &o) && json_object_is_type(o, json_type_object)) {
        const char *in = get_string(&r, o, "path");
        if (in && *in)
            *input_path = beside_report(path, in);
    }
    if (json_object_object_get_ex(root, "method", &o) && json_object_is_type(o, json_type_object)) {
        int k = get_choice(&r, o, "init", "minmax", "percentile");
        double p;
        if (k == 1)
            s->init_rule = GP_INIT_PERCENTILE;
        if (get_number(&r, o, "percentile", 1e-9, 49.999999, &p))
            s->init_percentile = p;
    }
    json_object_put(root);
    return r.bad ? CLI_BAD_INPUT : CLI_OK;
}

int
cli_setup_load(gp_ctx *ctx, const char *cmd, const cli_setup_args *a, int argc, char **argv,
               bool want_hdr_default, cli_setup *s)
{
    memset(s, 0, sizeof *s);
    s->ctx = ctx;
    s->viewing_config = (gp_viewing_config)GP_VIEWING_INIT;
    s->init_rule = GP_INIT_MINMAX;
    s->init_percentile = 1.0;
    gp_status st = a->stream_inkmap ? gp_inkmap_reader_open(ctx, a->inkmap, &s->reader)
                                    : gp_inkmap_read(ctx, a->inkmap, &s->inkmap);
    if (st != GP_OK)
        return failed(ctx, st);
    s->width = s->reader ? gp_inkmap_reader_width(s->reader) : gp_inkmap_width(s->inkmap);
    s->height = s->reader ? gp_inkmap_reader_height(s->reader) : gp_inkmap_height(s->inkmap);
    char *beside = a->json ? NULL : json_beside(a->inkmap);
    const char *json = a->json ? a->json : (beside && file_exists(beside) ? beside : NULL);
    char *json_gamut = NULL, *json_input = NULL;
    int json_levels = 16, rc = CLI_OK;
    if (json) {
        s->json_path = dup_string(json);
        rc = load_json(ctx, json, s, &json_gamut, &json_levels, &json_input);
    }
    free(beside);
    /* The command line's viewing options win over the report's. */
    for (int k = 0; rc == CLI_OK && k < a->viewing_argc; k++) {
        int i = a->viewing_argi[k];
        if (cli_viewing_parse(&s->viewing_config, cmd, argc, argv, &i) != CLI_VIEWING_HANDLED)
            rc = CLI_USAGE;
    }
    if (rc == CLI_OK) {
        const char *g = a->gamut ? a->gamut : json_gamut;
        st = g ? gp_gamut_load(ctx, g, &s->gamut)
               : gp_gamut_virtual(ctx, NULL, json_levels, &s->gamut);
        if (g)
            snprintf(s->gamut_name, sizeof s->gamut_name, "%s", g);
        else
            snprintf(s->gamut_name, sizeof s->gamut_name, "virtual press, %d levels", json_levels);
        if (st == GP_OK)
            st = gp_viewing_create(ctx, &s->viewing_config, &s->viewing);
        if (st == GP_OK)
            st = gp_appearance_compute(ctx, s->gamut, s->viewing, &s->appearance);
        if (st != GP_OK)
            rc = failed(ctx, st);
    }
    const char *hdr = a->hdr;
    if (rc == CLI_OK && !hdr && want_hdr_default && json_input && file_exists(json_input))
        hdr = json_input;
    else if (rc == CLI_OK && !hdr && want_hdr_default && json_input)
        cli_note("warning: %s: its input %s is not found: no targets or measures (--hdr IN "
                 "names it)",
                 s->json_path, json_input);
    gp_image *image = NULL;
    if (rc == CLI_OK && hdr) {
        s->hdr_path = dup_string(hdr);
        st = gp_image_read(ctx, hdr, &image);
        const int32_t w = s->width, h = s->height;
        if (st == GP_OK && (gp_image_width(image) != w || gp_image_height(image) != h)) {
            if (a->resize) {
                st = gp_image_resize(ctx, image, w, h, &s->hdr);
            } else {
                rc = cli_error(CLI_BAD_INPUT,
                               "%s: the ink map is %dx%d and %s is %dx%d: sizes differ (--resize "
                               "scales the image to the ink map)",
                               a->inkmap, (int)w, (int)h, hdr, (int)gp_image_width(image),
                               (int)gp_image_height(image));
            }
            gp_image_destroy(image);
        } else if (st == GP_OK) {
            s->hdr = image;
        }
        if (st == GP_OK && rc == CLI_OK)
            st = gp_exposures_initial(ctx, s->hdr, gp_viewing_frames(s->viewing), s->init_rule,
                                      s->init_percentile, s->initial, &s->key);
        if (st == GP_OK)
            s->have_initial = rc == CLI_OK;
        else if (rc == CLI_OK)
            rc = failed(ctx, st);
    }
    const int T = s->viewing ? gp_viewing_frames(s->viewing) : 0;
    const char *exp_path = a->exposures ? a->exposures : s->json_path;
    if (rc == CLI_OK && exp_path) {
        int n = 0;
        st = gp_report_read_exposures(ctx, exp_path, s->exposures, 256, &n);
        if (st != GP_OK)
            rc = failed(ctx, st);
        else if (n != T && !a->exposures)
            s->have_exposures = false; /* the report's frames are not these: no targets */
        else if (n != T)
            rc = cli_error(CLI_BAD_INPUT, "%s: %d exposures for the viewing's %d frames", exp_path,
                           n, T);
        else
            s->have_exposures = true;
    }
    free(json_gamut);
    free(json_input);
    if (rc != CLI_OK)
        cli_setup_free(s);
    return rc;
}

void
cli_setup_free(cli_setup *s)
{
    gp_image_destroy(s->hdr);
    gp_appearance_destroy(s->appearance);
    gp_viewing_destroy(s->viewing);
    gp_gamut_destroy(s->gamut);
    gp_inkmap_destroy(s->inkmap);
    gp_inkmap_reader_close(s->reader);
    free(s->json_path);
    gp_file_free(s->ctx, s->json_text);
    free(s->hdr_path);
    free(s->probe_path);
    memset(s, 0, sizeof *s);
}

double
cli_setup_exposure_at(const cli_setup *s, double h)
{
    const double *e = s->have_exposures ? s->exposures : s->initial;
    const int T = gp_viewing_frames(s->viewing);
    if (T == 1)
        return e[0];
    double h0 = gp_viewing_half_angle_deg(s->viewing, 0);
    double h1 = gp_viewing_half_angle_deg(s->viewing, T - 1);
    double x = (h - h0) / (h1 - h0) * (T - 1);
    if (x <= 0)
        return e[0];
    if (x >= T - 1)
        return e[T - 1];
    int i = (int)x;
    double u = x - i;
    return e[i] * (1 - u) + e[i + 1] * u;
}
