/* SPDX-License-Identifier: MIT */
/* glossprint report: one self-contained HTML file about a print, with a live WebGL viewer. */
#include "cli.h"
#include "render_setup.h"
#include "viewing_opts.h"
#include "arg_loop.h"
#include "context.h"
#include "messages.h"
#include "numbers.h"
#include "options.h"

#include <stdio.h>
#include <string.h>

#define CMD "report"

static const char usage_text[] =
    "usage: glossprint report INKS.tif -o REPORT.html [options]\n"
    "\n"
    "Writes one self-contained HTML file (everything embedded, nothing fetched) that a print\n"
    "shop can send to a client: the input as a tone-mapped thumbnail, the ink map's channels,\n"
    "the gamut, the viewing and the measures; plots of the exposure schedule, the error per\n"
    "frame, the appearance of a few pixels against their targets and the gamut; and a live\n"
    "viewer (WebGL2) that renders the print as the light moves or the print turns, with the\n"
    "model of glossprint render. The print's report JSON (INKS.json beside the ink map) gives\n"
    "the viewing, the gamut, the exposures and the input; options override them.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE       the report (.html), required\n"
    "  --hdr IN                the HDR image (default: the report JSON's input, if present)\n"
    "  --exposures FILE.json   the print's exposures (default: the report JSON's)\n"
    "  --resize                scale IN to the ink map's size when they differ\n"
    "  --title TEXT            the report's title (default: the ink map's name)\n"
    "  --viewer-max N          the viewer's longest side in pixels (default 1024)\n"
    "  --json FILE             the print's report JSON (default: INKS.json, if it exists)\n"
    "  --gamut FILE.csv        a measured gamut (default: the report's, or the virtual press)\n"
    "  --quiet, --threads N    no notes; threads for parallel work\n"
    "viewing options (over the report's):\n";

typedef struct report_args {
    cli_common common;
    cli_setup_args setup;
    const char *output, *title;
    long viewer_max;
} report_args;

static const cli_help help = {usage_text, true};

/* report's own options (cli_args.own), then what every command shares. */
static int
own_option(void *args, int argc, char **argv, int *i)
{
    report_args *a = args;
    const char *arg = argv[*i];
    if (strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0 || strcmp(arg, "--hdr") == 0 ||
        strcmp(arg, "--title") == 0) {
        const char **slot =
            arg[2] == 'h' ? &a->setup.hdr : (arg[2] == 't' ? &a->title : &a->output);
        return cli_option_value(CMD, argc, argv, i, "a value", slot);
    }
    if (strcmp(arg, "--viewer-max") == 0) {
        if (!cli_parse_int(*i + 1 < argc ? argv[*i + 1] : NULL, 16, 8192, &a->viewer_max))
            return cli_usage_error(CMD, "--viewer-max needs a number from 16 to 8192");
        (*i)++;
        return -1;
    }
    return cli_shared_arg(CMD, argc, argv, i, &a->common, &help, &a->setup.inkmap, 1);
}

/* Parses the command line into a fresh `a`; returns -1 to go on, else an exit code. */
static int
parse_args(int argc, char **argv, report_args *a)
{
    memset(a, 0, sizeof *a);
    const cli_args spec = {.cmd = CMD, .setup = &a->setup, .own = own_option, .own_args = a};
    int rc = cli_parse_args(&spec, argc, argv, 1);
    if (rc >= 0)
        return rc;
    if (!a->output)
        return cli_usage_error(CMD, "needs -o REPORT.html");
    if (cli_setup_overwritten(&a->setup, a->output))
        return cli_usage_error(CMD, "the report '%s' would overwrite an input", a->output);
    return -1;
}

int
cmd_report(int argc, char **argv)
{
    report_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    cli_setup s;
    gp_ctx *ctx = cli_setup_open(CMD, &a.common, &a.setup, argc, argv, true, &s, &rc);
    if (!ctx)
        return rc;
    gp_metrics metrics = GP_METRICS_INIT;
    gp_status st = GP_OK;
    if (s.hdr && s.have_exposures)
        st = gp_metrics_compute(ctx, s.hdr, s.gamut, s.appearance, s.inkmap, s.exposures, &metrics);
    if (st == GP_OK) {
        const char *slash = strrchr(a.setup.inkmap, '/');
        gp_report_html_source src = GP_REPORT_HTML_INIT;
        src.title = a.title ? a.title : (slash ? slash + 1 : a.setup.inkmap);
        src.inkmap_path = a.setup.inkmap;
        src.inkmap = s.inkmap;
        src.gamut_name = s.gamut_name;
        src.gamut = s.gamut;
        src.viewing = s.viewing;
        src.appearance = s.appearance;
        src.hdr_path = s.hdr_path;
        src.hdr = s.hdr;
        src.key = s.key;
        src.exposures = s.have_exposures ? s.exposures : NULL;
        src.initial_exposures = s.have_initial ? s.initial : NULL;
        src.metrics = s.hdr && s.have_exposures ? &metrics : NULL;
        src.report_json = s.json_text;
        src.viewer_max = (int32_t)a.viewer_max;
        st = gp_report_html_write(ctx, a.output, &src);
    }
    if (st != GP_OK)
        rc = cli_error(cli_exit_code(st), "%s", gp_ctx_last_error(ctx));
    rc = cli_finish(ctx, rc);
    cli_setup_free(&s);
    gp_ctx_destroy(ctx);
    return rc;
}
