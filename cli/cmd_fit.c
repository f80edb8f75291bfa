/* SPDX-License-Identifier: MIT */
/*
 * glossprint fit: photographs of a printed chart fitted back into a gamut CSV, with a fit report
 * (docs/calibration.md).
 */
#include "cli.h"
#include "arg_loop.h"
#include "context.h"
#include "messages.h"
#include "numbers.h"
#include "options.h"
#include "paths.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CMD "fit"

static const char usage_text[] =
    "usage: glossprint fit PHOTO... --geometry GEOM.json -o GAMUT.csv\n"
    "                      [--layout CHART-layout.json] [--report FIT.json]\n"
    "\n"
    "Fits a gamut (docs/gamut-csv.md) to photographs of a chart printed from `glossprint\n"
    "chart`: one isotropic Ward lobe per ink combination and colour channel "
    "(docs/calibration.md).\n"
    "\n"
    "PHOTO...          linear HDR photographs of the printed chart (OpenEXR, Radiance, PFM), each\n"
    "                  under one distant light; up to 64\n"
    "--geometry FILE   per photo, the light's and the camera's directions in the print's frame,\n"
    "                  or the scenario and half angle of a distant rig, and optionally the\n"
    "                  camera's focal length, whose pose gives each patch its own view\n"
    "                  (docs/calibration.md)\n"
    "-o FILE           the fitted gamut CSV\n"
    "--layout FILE     the chart's layout JSON, written by `glossprint chart` (default: the\n"
    "                  default chart's layout)\n"
    "--report FILE     the fit report JSON (default: beside the gamut, GAMUT.json)\n"
    "--min-photos N    photographs every page needs (default 6)\n"
    "--white-rho-d X   the gamut's unit: the white ink's mean diffuse albedo (default 0.7);\n"
    "                  no normalized appearance depends on it\n"
    "\n"
    "Also: --quiet, --threads N, --adapt-white.\n";

static const cli_help help = {usage_text, false};

/* What `glossprint fit` parses. */
typedef struct fit_args {
    const char *photos[GP_FIT_MAX_PHOTOS + 1];
    const char *geometry, *output, *layout, *report;
    gp_fit_config config;
    cli_common common;
} fit_args;

/* The options of `glossprint fit` (cli_args.own), then what every command shares. */
static int
own_option(void *args, int argc, char **argv, int *i)
{
    fit_args *a = args;
    const char *arg = argv[*i], *next = *i + 1 < argc ? argv[*i + 1] : NULL;
    if (strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0)
        return cli_option_value(CMD, argc, argv, i, "a file", &a->output);
    if (strcmp(arg, "--geometry") == 0)
        return cli_option_value(CMD, argc, argv, i, "a file", &a->geometry);
    if (strcmp(arg, "--layout") == 0)
        return cli_option_value(CMD, argc, argv, i, "a file", &a->layout);
    if (strcmp(arg, "--report") == 0)
        return cli_option_value(CMD, argc, argv, i, "a file", &a->report);
    if (strcmp(arg, "--min-photos") == 0) {
        long n;
        if (!next || !cli_parse_int(next, 3, GP_FIT_MAX_PHOTOS, &n))
            return cli_usage_error(CMD, "--min-photos '%s': expected an integer from 3 to %d",
                                   next ? next : "", GP_FIT_MAX_PHOTOS);
        a->config.min_photos = (int)n;
        (*i)++;
        return -1;
    }
    if (strcmp(arg, "--white-rho-d") == 0) {
        double x;
        if (!next || !cli_parse_double(next, 1e-3, 1.0, &x))
            return cli_usage_error(CMD, "--white-rho-d '%s': expected a number from 0.001 to 1",
                                   next ? next : "");
        a->config.white_rho_d = x;
        (*i)++;
        return -1;
    }
    return cli_shared_arg(CMD, argc, argv, i, &a->common, &help, a->photos, GP_FIT_MAX_PHOTOS + 1);
}

/* Parses argv into a fresh `a`; returns -1 to go on, else an exit code. */
static int
parse_args(int argc, char **argv, fit_args *a)
{
    memset(a, 0, sizeof *a);
    a->config = (gp_fit_config)GP_FIT_INIT;
    const cli_args spec = {.cmd = CMD, .own = own_option, .own_args = a};
    int rc = cli_parse_args(&spec, argc, argv, 1);
    if (rc >= 0)
        return rc;
    if (a->photos[GP_FIT_MAX_PHOTOS])
        return cli_usage_error(CMD, "more than %d photographs", GP_FIT_MAX_PHOTOS);
    if (!a->photos[0])
        return cli_usage_error(CMD, "no photographs given");
    if (!a->geometry)
        return cli_usage_error(CMD, "--geometry GEOM.json is required");
    if (!a->output)
        return cli_usage_error(CMD, "-o GAMUT.csv is required");
    int n = 0;
    while (n < GP_FIT_MAX_PHOTOS && a->photos[n])
        n++;
    const char *inputs[GP_FIT_MAX_PHOTOS + 2];
    for (int i = 0; i < n; i++)
        inputs[i] = a->photos[i];
    inputs[n] = a->geometry;
    inputs[n + 1] = a->layout;
    const char *outs[2] = {a->output, a->report};
    for (int o = 0; o < 2; o++) {
        const char *hit = outs[o] ? cli_overwritten_input(outs[o], inputs, n + 2) : NULL;
        if (hit)
            return cli_usage_error(CMD, "the output %s would overwrite the input %s", outs[o], hit);
    }
    return -1;
}

static int
run(gp_ctx *ctx, const fit_args *a)
{
    int n = 0;
    while (n < GP_FIT_MAX_PHOTOS && a->photos[n])
        n++;
    gp_chart *chart = NULL;
    gp_status st;
    if (a->layout) {
        st = gp_chart_layout_read(ctx, a->layout, &chart);
    } else {
        gp_chart_config cc = GP_CHART_INIT;
        st = gp_chart_create(ctx, &cc, &chart);
    }
    gp_fit_photo photos[GP_FIT_MAX_PHOTOS];
    if (st == GP_OK)
        st = gp_fit_geometry_read(ctx, a->geometry, a->photos, n, photos);
    gp_fit_result *result = NULL;
    gp_fit_config config = a->config;
    config.layout_name = a->layout;
    if (st == GP_OK)
        st = gp_fit_run(ctx, chart, photos, n, &config, &result);
    if (st == GP_OK)
        st = gp_gamut_save(ctx, gp_fit_result_gamut(result), a->output);
    char *owned = NULL;
    const char *report = cli_report_path(a->report, a->output, &owned);
    if (st == GP_OK && report)
        st = gp_fit_report_write(ctx, result, a->layout, report);
    if (st == GP_OK && !a->common.quiet) {
        const gp_gamut *g = gp_fit_result_gamut(result);
        size_t k = gp_gamut_sample_count(g);
        cli_note("fit: %zu combinations from %d photographs, %llu clipped samples left out%s%s", k,
                 n, (unsigned long long)gp_fit_result_clipped(result), report ? "; report " : "",
                 report ? report : "");
    }
    free(owned);
    gp_fit_result_destroy(result);
    gp_chart_destroy(chart);
    return st == GP_OK ? CLI_OK : cli_fail(ctx, st);
}

int
cmd_fit(int argc, char **argv)
{
    fit_args a;
    int code = parse_args(argc, argv, &a);
    if (code >= 0)
        return code;
    gp_ctx *ctx = cli_ctx_create(&a.common);
    if (!ctx)
        return CLI_IO;
    gp_ctx_set_subject(ctx, a.output);
    code = cli_finish(ctx, run(ctx, &a));
    gp_ctx_destroy(ctx);
    return code;
}
