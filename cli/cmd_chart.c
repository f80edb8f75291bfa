/* SPDX-License-Identifier: MIT */
/* glossprint chart: the calibration chart's pages as ink maps, its layout JSON and, on request,
 * its press files (docs/calibration.md). */
#include "cli.h"
#include "arg_loop.h"
#include "cmd_separate.h"
#include "context.h"
#include "messages.h"
#include "numbers.h"
#include "options.h"
#include "paths.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CMD "chart"

static const char usage_text[] =
    "usage: glossprint chart -o CHART.tif [options]\n\n"
    "Writes the calibration chart: every combination of N levels of the r, g, b and white\n"
    "inks as a square patch, framed by AprilTag markers (black ink on white ink, seen at any\n"
    "angle) and by reference blocks of full white ink and of bare metal. Print it exactly as\n"
    "the prints will be printed, photograph it under a few light directions and fit it with\n"
    "`glossprint fit` (docs/calibration.md). A chart larger than the sheet takes several\n"
    "pages: CHART.tif, CHART-p2.tif, ... (and CHART-p2.pdf, ... for --separate).\n\n"
    "  -o, --output CHART.tif  the first page's ink map (TIFF)\n"
    "  --layout FILE.json      the layout (default: CHART-layout.json beside the ink map;\n"
    "                          not CHART.json, which render would read as a print's report)\n"
    "  --levels N              levels per ink, 2 to 16 (default 16: 65,536 patches)\n"
    "  --patch-px P            a patch's side in pixels, 4 to 4096 (default 20)\n"
    "  --dpi D                 pixels per inch, 50 to 4800 (default 700)\n"
    "  --sheet A4|A3|WxH       the sheet, portrait, or W x H millimetres (default A4)\n"
    "  --margin-mm M           bare metal around the frame (default 3)\n"
    "  --marker-mm S           a marker's side with its quiet zone (default 8)\n"
    "  --separate JOB.pdf|JOB.tif  also each page's press file, as `print --separate`\n"
    "                          writes a print's (the same profile, intent and ink limit)\n"
    "  --quiet, --threads N, --help\n";

static const cli_help help = {usage_text, false};

typedef struct chart_args {
    cli_common common;
    const char *output, *layout, *separate;
    gp_chart_config cfg;
} chart_args;

static bool
parse_sheet(const char *s, gp_chart_config *cfg)
{
    if (strcmp(s, "A4") == 0 || strcmp(s, "a4") == 0) {
        cfg->sheet_w_mm = 210;
        cfg->sheet_h_mm = 297;
        return true;
    }
    if (strcmp(s, "A3") == 0 || strcmp(s, "a3") == 0) {
        cfg->sheet_w_mm = 297;
        cfg->sheet_h_mm = 420;
        return true;
    }
    const char *x = strchr(s, 'x');
    if (!x || x == s)
        return false;
    char w[64];
    size_t n = (size_t)(x - s);
    if (n >= sizeof w)
        return false;
    memcpy(w, s, n);
    w[n] = '\0';
    return cli_parse_double(w, 20, 5000, &cfg->sheet_w_mm) &&
           cli_parse_double(x + 1, 20, 5000, &cfg->sheet_h_mm);
}

static int
own_arg(void *user, int argc, char **argv, int *i)
{
    chart_args *a = user;
    const char *arg = argv[*i], *val = NULL;
    long n;
    if (strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0)
        return cli_option_value(CMD, argc, argv, i, "CHART.tif", &a->output);
    if (strcmp(arg, "--layout") == 0)
        return cli_option_value(CMD, argc, argv, i, "FILE.json", &a->layout);
    if (strcmp(arg, "--separate") == 0)
        return cli_option_value(CMD, argc, argv, i, ".pdf or .tif file", &a->separate);
    if (strcmp(arg, "--levels") == 0) {
        int rc = cli_option_value(CMD, argc, argv, i, "number of levels", &val);
        if (rc >= 0)
            return rc;
        if (!cli_parse_int(val, 2, GP_CHART_MAX_LEVELS, &n))
            return cli_usage_error(CMD, "--levels must be 2 to %d, not '%s'", GP_CHART_MAX_LEVELS,
                                   val);
        a->cfg.levels = (int)n;
        return -1;
    }
    if (strcmp(arg, "--patch-px") == 0) {
        int rc = cli_option_value(CMD, argc, argv, i, "size in pixels", &val);
        if (rc >= 0)
            return rc;
        if (!cli_parse_int(val, 4, 4096, &n))
            return cli_usage_error(CMD, "--patch-px must be 4 to 4096, not '%s'", val);
        a->cfg.patch_px = (int)n;
        return -1;
    }
    struct {
        const char *name, *what;
        double lo, hi, *field;
    } numbers[] = {
        {"--dpi", "resolution", 50, 4800, &a->cfg.dpi},
        {"--margin-mm", "margin in mm", 0, 100, &a->cfg.margin_mm},
        {"--marker-mm", "marker size in mm", 2, 200, &a->cfg.marker_mm},
    };
    for (size_t k = 0; k < sizeof numbers / sizeof numbers[0]; k++) {
        if (strcmp(arg, numbers[k].name) != 0)
            continue;
        int rc = cli_option_value(CMD, argc, argv, i, numbers[k].what, &val);
        if (rc >= 0)
            return rc;
        if (!cli_parse_double(val, numbers[k].lo, numbers[k].hi, numbers[k].field))
            return cli_usage_error(CMD, "%s must be %g to %g, not '%s'", numbers[k].name,
                                   numbers[k].lo, numbers[k].hi, val);
        return -1;
    }
    if (strcmp(arg, "--sheet") == 0) {
        int rc = cli_option_value(CMD, argc, argv, i, "sheet", &val);
        if (rc >= 0)
            return rc;
        if (!parse_sheet(val, &a->cfg))
            return cli_usage_error(CMD,
                                   "--sheet must be A4, A3 or WxH millimetres (20 to 5000), "
                                   "not '%s'",
                                   val);
        return -1;
    }
    return cli_shared_arg(CMD, argc, argv, i, &a->common, &help, NULL, 0);
}

/* Page p's name: the first page's as given, page p + 1 > 1 with "-pN" before the extension.
 * Owned: free; NULL when out of memory. */
static char *
page_name(const char *first, int p)
{
    char insert[16] = "";
    if (p > 0)
        snprintf(insert, sizeof insert, "-p%d", p + 1);
    return cli_path_renamed(first, insert, NULL);
}

static void
free_names(char **names, int n)
{
    for (int i = 0; names && i < n; i++)
        free(names[i]);
    free(names);
}

/* Every page's name for `first`, or NULL (out of memory, reported). */
static char **
page_names(const char *first, int pages)
{
    char **names = calloc((size_t)pages, sizeof *names);
    for (int p = 0; names && p < pages; p++)
        if (!(names[p] = page_name(first, p))) {
            free_names(names, p);
            names = NULL;
        }
    if (!names)
        cli_error(CLI_IO, "%s: out of memory", first);
    return names;
}

/* Refuses a run whose outputs would overwrite each other: the pages, the layout and the press
 * files. */
static int
check_outputs(char *const *inks, char *const *jobs, int pages, const char *layout)
{
    for (int p = 0; p < pages; p++) {
        const char *mine[2] = {inks[p], jobs ? jobs[p] : NULL};
        if (cli_overwritten_input(layout, mine, 2))
            return cli_usage_error(CMD, "the layout %s would overwrite %s", layout, inks[p]);
        if (jobs && cli_overwritten_input(jobs[p], (const char *const *)inks, pages))
            return cli_usage_error(CMD, "--separate %s would overwrite a page's ink map", jobs[p]);
    }
    return CLI_OK;
}

static int
run(gp_ctx *ctx, chart_args *a, const char *layout)
{
    gp_chart *chart;
    gp_status st = gp_chart_create(ctx, &a->cfg, &chart);
    if (st != GP_OK)
        return cli_fail(ctx, st);
    const int pages = gp_chart_pages(chart);
    char **inks = page_names(a->output, pages);
    char **jobs = a->separate && inks ? page_names(a->separate, pages) : NULL;
    int rc = !inks || (a->separate && !jobs) ? CLI_IO : check_outputs(inks, jobs, pages, layout);
    for (int p = 0; p < pages && rc == CLI_OK; p++) {
        gp_inkmap *map;
        st = gp_chart_page_inkmap(ctx, chart, p, &map);
        if (st == GP_OK)
            st = gp_inkmap_write(ctx, map, inks[p]);
        rc = st == GP_OK ? CLI_OK : cli_fail(ctx, st);
        if (rc == CLI_OK && jobs)
            rc = cli_separate_inkmap(ctx, map, inks[p], jobs[p], a->cfg.dpi, a->common.quiet);
        gp_inkmap_destroy(map);
    }
    gp_separate_config sep = GP_SEPARATE_INIT;
    sep.dpi = a->cfg.dpi;
    if (rc == CLI_OK) {
        st = gp_chart_layout_write(ctx, chart, (const char *const *)inks, jobs ? &sep : NULL,
                                   layout);
        rc = st == GP_OK ? CLI_OK : cli_fail(ctx, st);
    }
    rc = cli_finish(ctx, rc);
    if (rc == CLI_OK && !a->common.quiet) {
        int32_t w, h;
        gp_chart_page_size(chart, 0, &w, &h);
        size_t markers;
        gp_chart_page_markers(chart, 0, &markers);
        cli_line("glossprint: %s: chart of %zu combinations (%d levels a ink) on %d page%s of "
                 "%d x %d pixels at %g dpi (%g x %g mm), %zu markers a page; layout %s%s%s",
                 a->output, gp_chart_combinations(chart), a->cfg.levels, pages,
                 pages > 1 ? "s" : "", (int)w, (int)h, a->cfg.dpi, a->cfg.sheet_w_mm,
                 a->cfg.sheet_h_mm, markers, layout, jobs ? "; press files from " : "",
                 jobs ? jobs[0] : "");
    }
    free_names(inks, pages);
    free_names(jobs, pages);
    gp_chart_destroy(chart);
    return rc;
}

int
cmd_chart(int argc, char **argv)
{
    chart_args a = {{false, 0, false}, NULL, NULL, NULL, GP_CHART_INIT};
    cli_args spec = {CMD, NULL, NULL, own_arg, &a};
    int rc = cli_parse_args(&spec, argc, argv, 1);
    if (rc >= 0)
        return rc;
    if (!a.output)
        return cli_usage_error(CMD, "needs -o CHART.tif");
    if (strcmp(a.output, "-") == 0)
        return cli_usage_error(CMD, "the chart's pages go to files, not to standard output");
    char *owned = a.layout ? NULL : cli_path_renamed(a.output, "-layout", ".json");
    const char *layout = a.layout ? a.layout : owned;
    if (!layout)
        return cli_error(CLI_IO, "%s: out of memory", a.output);
    gp_ctx *ctx = cli_ctx_create(&a.common);
    rc = ctx ? run(ctx, &a, layout) : CLI_IO;
    gp_ctx_destroy(ctx);
    free(owned);
    return rc;
}
