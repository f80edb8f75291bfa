/* SPDX-License-Identifier: MIT */
/*
 * What render and report share: they look at a print that `glossprint print` made, so its
 * report JSON (beside the ink map by default) supplies the viewing, the gamut, the exposures and
 * the input, and the command line overrides any of them.
 */
#include "render_setup.h"
#include "viewing_opts.h"
#include "context.h"
#include "messages.h"
#include "paths.h"
#include "report_pair.h"

#include <errno.h>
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

const char *
cli_setup_overwritten(const cli_setup_args *a, const char *output)
{
    const char *inputs[5] = {a->inkmap, a->hdr, a->json, a->gamut, a->exposures};
    return cli_overwritten_input(output, inputs, 5);
}

static int
failed(gp_ctx *ctx, gp_status st)
{
    return cli_error(cli_exit_code(st), "%s", gp_ctx_last_error(ctx));
}

/* Reads the report JSON (gp_report_read) and keeps its text for the HTML report. */
static int
load_json(gp_ctx *ctx, const char *path, cli_setup *s, gp_report_info *info)
{
    size_t size;
    gp_status st = gp_file_read(ctx, path, 0, &s->json_text, &size);
    if (st == GP_OK)
        st = gp_report_read(ctx, path, info);
    if (st != GP_OK)
        return failed(ctx, st);
    if (info->probe_path) {
        s->probe_path = dup_string(info->probe_path);
        if (!s->probe_path)
            return cli_error(CLI_IO, "%s: out of memory", path);
    }
    s->viewing_config.probe_path = s->probe_path;
    s->init_rule = info->init;
    s->init_percentile = info->percentile;
    return CLI_OK;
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
    gp_report_info info = GP_REPORT_INFO_INIT;
    info.viewing = &s->viewing_config; /* the report's viewing, over GP_VIEWING_INIT */
    int rc = CLI_OK;
    if (json) {
        s->json_path = dup_string(json);
        rc = load_json(ctx, json, s, &info);
        if (rc == CLI_OK)
            rc = cli_check_pair(ctx, a->inkmap, json, &info, a->json == NULL);
    }
    const char *json_gamut = info.gamut_path, *json_input = info.input_path;
    const int json_levels = info.gamut_levels;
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
        int n = info.exposure_count;
        memcpy(s->exposures, info.exposures, sizeof s->exposures);
        /* --exposures, or a report without them: the reader's own message */
        st = a->exposures || n == 0
                 ? gp_report_read_exposures(ctx, exp_path, s->exposures, GP_MAX_FRAMES, &n)
                 : GP_OK;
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
    if (rc != CLI_OK)
        cli_setup_free(s);
    gp_report_info_clear(ctx, &info);
    return rc;
}

gp_ctx *
cli_setup_open(const char *cmd, const cli_common *common, const cli_setup_args *a, int argc,
               char **argv, bool want_hdr_default, cli_setup *s, int *rc)
{
    gp_ctx *ctx = cli_ctx_create(common);
    *rc = CLI_IO;
    if (!ctx)
        return NULL;
    /* Messages without a file of their own (out of memory while optimizing) name this one. */
    gp_ctx_set_subject(ctx, a->inkmap);
    *rc = cli_setup_load(ctx, cmd, a, argc, argv, want_hdr_default, s);
    if (*rc != CLI_OK) {
        gp_ctx_destroy(ctx);
        return NULL;
    }
    return ctx;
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
    /* linear between the two frames around h (the frames need not be evenly spaced) */
    if (h <= gp_viewing_half_angle_deg(s->viewing, 0))
        return e[0];
    for (int i = 0; i + 1 < T; i++) {
        double h0 = gp_viewing_half_angle_deg(s->viewing, i);
        double h1 = gp_viewing_half_angle_deg(s->viewing, i + 1);
        if (h <= h1) {
            double u = (h - h0) / (h1 - h0);
            return e[i] * (1 - u) + e[i + 1] * u;
        }
    }
    return e[T - 1];
}
