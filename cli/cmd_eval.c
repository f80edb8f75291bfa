/* SPDX-License-Identifier: MIT */
/* glossprint eval: score any ink map against an HDR image under a gamut and a viewing. */
#include "cli.h"
#include "viewing_opts.h"
#include "arg_loop.h"
#include "context.h"
#include "messages.h"
#include "options.h"
#include "paths.h"
#include "press_setup.h"
#include "report_pair.h"
#include "rows.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CMD "eval"

static const char usage_text[] =
    "usage: glossprint eval INKS.tif --hdr IN [options]\n"
    "\n"
    "Scores an ink map (ours, another tool's, a conventional print of a tone-mapped picture)\n"
    "against the HDR image IN: the realized appearance of every pixel's ink in every frame,\n"
    "against the targets at exposures fitted to that ink map alone (the exact least-squares\n"
    "fit with the clamp) or given with --exposures. Writes the same report JSON as print\n"
    "(to standard output unless --report).\n"
    "\n"
    "options:\n"
    "  --hdr IN                the HDR image, required\n"
    "  --exposures FILE.json   a report (its \"exposures\", and its frames when print moved\n"
    "                          them to where it shows them, unless --half-angles is given)\n"
    "                          or a JSON array, one per frame\n"
    "  --resize                scale IN to the ink map's size when they differ\n"
    "  --frames-where-shown    measure the ink map through its sweep (half angles 1/8 degree\n"
    "                          apart around its frames) and move every frame to where the\n"
    "                          sweep shows the frame's exposure (needs --exposures; the\n"
    "                          report's viewing lists the moved frames; docs/seen.md)\n"
    "  --report FILE           where the report JSON goes (default: standard output)\n"
    "  --gamut FILE.csv        a measured gamut (default: the virtual press, 16 levels)\n"
    "  --quiet, --threads N    no notes; threads for parallel work\n"
    "viewing options:\n";

typedef struct eval_args {
    cli_common common;
    const char *inkmap, *hdr, *exposures, *report, *gamut;
    bool resize, where_shown;
    gp_viewing_config viewing;
} eval_args;

static const cli_help help = {usage_text, true};

/* eval's own options (cli_args.own), then what every command shares. */
static int
own_option(void *args, int argc, char **argv, int *i)
{
    eval_args *a = args;
    const char *arg = argv[*i];
    const char **slot = strcmp(arg, "--hdr") == 0         ? &a->hdr
                        : strcmp(arg, "--exposures") == 0 ? &a->exposures
                        : strcmp(arg, "--report") == 0    ? &a->report
                        : strcmp(arg, "--gamut") == 0     ? &a->gamut
                                                          : NULL;
    if (slot)
        return cli_option_value(CMD, argc, argv, i, "a file", slot);
    if (strcmp(arg, "--resize") == 0) {
        a->resize = true;
        return -1;
    }
    if (strcmp(arg, "--frames-where-shown") == 0) {
        a->where_shown = true;
        return -1;
    }
    return cli_shared_arg(CMD, argc, argv, i, &a->common, &help, &a->inkmap, 1);
}

/* Parses the command line into a fresh `a`; returns -1 to go on, else an exit code. */
static int
parse_args(int argc, char **argv, eval_args *a)
{
    memset(a, 0, sizeof *a);
    a->viewing = (gp_viewing_config)GP_VIEWING_INIT;
    const cli_args spec = {.cmd = CMD, .viewing = &a->viewing, .own = own_option, .own_args = a};
    int rc = cli_parse_args(&spec, argc, argv, 1);
    if (rc >= 0)
        return rc;
    if (!a->inkmap)
        return cli_usage_error(CMD, "needs an ink map");
    if (!a->hdr)
        return cli_usage_error(CMD, "needs --hdr IN");
    if (a->where_shown && !a->exposures)
        return cli_usage_error(CMD, "--frames-where-shown needs --exposures (the frames' own)");
    /* the sweep and the moved frames are viewings of their own, each loading the probe */
    if (a->where_shown && a->viewing.probe_path && strcmp(a->viewing.probe_path, "-") == 0)
        return cli_usage_error(CMD, "--frames-where-shown reads the probe more than once: give "
                                    "it as a file, not -");
    if (a->report) {
        const char *inputs[5] = {a->inkmap, a->hdr, a->exposures, a->gamut, a->viewing.probe_path};
        const char *hit = cli_overwritten_input(a->report, inputs, 5);
        if (hit)
            return cli_usage_error(CMD, "the report %s would overwrite the input %s", a->report,
                                   hit);
    }
    return -1;
}

/* --frames-where-shown: the ink map measured through its sweep (gp_viewing_sweep_config), and
 * the press's viewing replaced by the frames moved to where the sweep shows their exposures. */
static gp_status
move_frames(gp_ctx *ctx, cli_press *press, int32_t width, int32_t height, gp_read_rows_fn rows,
            void *rows_user, gp_inkmap_reader *inks, const double *exposures, int frames)
{
    gp_viewing_config swept, moved;
    gp_viewing *sweep_viewing = NULL;
    gp_appearance *sweep_appearance = NULL;
    gp_solution *sol = NULL;
    double swept_exposures[GP_MAX_FRAMES];
    gp_status st = gp_viewing_sweep_config(ctx, press->viewing, exposures, &swept, swept_exposures);
    if (st == GP_OK)
        st = gp_viewing_create(ctx, &swept, &sweep_viewing);
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, press->gamut, sweep_viewing, &sweep_appearance);
    if (st == GP_OK)
        st = gp_evaluate_rows(ctx, width, height, rows, rows_user, cli_ink_rows, inks, press->gamut,
                              sweep_appearance, swept_exposures, &sol);
    if (st == GP_OK) {
        const gp_seen *seen = &gp_solution_metrics(sol)->seen;
        moved = *gp_viewing_get_config(press->viewing);
        st = gp_viewing_where_shown(ctx, &swept, seen->shown_exposure_per_frame,
                                    seen->shown_ssim_per_frame, exposures, frames, &moved);
    }
    if (st == GP_OK)
        st = cli_press_view_at(ctx, press, &moved);
    gp_solution_destroy(sol);
    gp_appearance_destroy(sweep_appearance);
    gp_viewing_destroy(sweep_viewing);
    return st;
}

int
cmd_eval(int argc, char **argv)
{
    eval_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    gp_ctx *ctx = cli_ctx_create(&a.common);
    if (!ctx)
        return CLI_IO;
    /* Messages without a file of their own (out of memory while optimizing) name this one. */
    gp_ctx_set_subject(ctx, a.inkmap);
    cli_press press;
    cli_press_paths(&press, a.gamut, &a.viewing);
    gp_image_reader *reader = NULL;
    gp_image *image = NULL, *resized = NULL;
    gp_inkmap_reader *inks = NULL;
    gp_solution *sol = NULL;
    double exposures[GP_MAX_FRAMES];
    int nexp = 0;
    double t0 = gp_clock_seconds();
    /* the ink map and the image are read in rows, twice (docs/design.md, "Two passes") */
    gp_status st = gp_inkmap_reader_open(ctx, a.inkmap, &inks);
    if (st == GP_OK)
        st = gp_image_reader_open(ctx, a.hdr, &reader);
    if (st == GP_OK && a.exposures)
        st = gp_report_read_exposures(ctx, a.exposures, exposures, GP_MAX_FRAMES, &nexp);
    if (st == GP_OK && a.exposures) {
        /* the map's own report must be of the same run (a bare array of exposures is no
         * report) */
        gp_report_info info = GP_REPORT_INFO_INIT;
        gp_viewing_config printed = GP_VIEWING_INIT;
        info.viewing = &printed;
        int paired = CLI_OK;
        if (gp_report_read(ctx, a.exposures, &info) == GP_OK)
            paired = cli_check_pair(ctx, a.inkmap, a.exposures, &info, false);
        else
            gp_ctx_clear_error(ctx);
        /* a print whose frames moved to where it shows its exposures is measured there, unless
         * the frames are given */
        if (paired == CLI_OK && printed.frames_where_shown && a.viewing.half_angles_auto &&
            printed.frames == nexp && a.viewing.frames == nexp)
            cli_viewing_where_shown(&a.viewing, &printed);
        gp_report_info_clear(ctx, &info);
        if (paired != CLI_OK) {
            rc = paired;
            goto done;
        }
    }
    int32_t width = inks ? gp_inkmap_reader_width(inks) : 0;
    int32_t height = inks ? gp_inkmap_reader_height(inks) : 0;
    if (st == GP_OK &&
        (gp_image_reader_width(reader) != width || gp_image_reader_height(reader) != height)) {
        if (!a.resize) {
            rc = cli_error(CLI_BAD_INPUT,
                           "%s: the ink map is %dx%d and %s is %dx%d: sizes differ (--resize "
                           "scales the image to the ink map)",
                           a.inkmap, (int)width, (int)height, a.hdr,
                           (int)gp_image_reader_width(reader), (int)gp_image_reader_height(reader));
            goto done;
        }
        /* resampling needs the whole image */
        st = gp_image_create(ctx, gp_image_reader_width(reader), gp_image_reader_height(reader),
                             &image);
        if (st == GP_OK)
            st = gp_image_reader_read(reader, 0, gp_image_height(image), gp_image_pixels(image));
        if (st == GP_OK)
            st = gp_image_resize(ctx, image, width, height, &resized);
    }
    double t1 = gp_clock_seconds();
    if (st == GP_OK)
        st = cli_press_open(ctx, &press, a.gamut, &a.viewing);
    if (st == GP_OK && a.exposures && nexp != gp_viewing_frames(press.viewing)) {
        rc = cli_error(CLI_BAD_INPUT, "%s: %d exposures for %d frames", a.exposures, nexp,
                       gp_viewing_frames(press.viewing));
        goto done;
    }
    gp_read_rows_fn rows = resized ? cli_image_rows : cli_reader_rows;
    void *rows_user = resized ? (void *)resized : (void *)reader;
    double moving_s = 0;
    if (st == GP_OK && a.where_shown) {
        double m0 = gp_clock_seconds();
        st = move_frames(ctx, &press, width, height, rows, rows_user, inks, exposures, nexp);
        moving_s = gp_clock_seconds() - m0;
    }
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, press.gamut, press.viewing, &press.appearance);
    /* the report's appearance seconds are the table's, without the sweep's measuring */
    double t2 = gp_clock_seconds() - moving_s;
    if (st == GP_OK)
        st = gp_evaluate_rows(ctx, width, height, rows, rows_user, cli_ink_rows, inks, press.gamut,
                              press.appearance, a.exposures ? exposures : NULL, &sol);
    if (st == GP_OK)
        st = cli_press_report(ctx, &press, a.report ? a.report : "-", a.hdr, a.gamut, a.inkmap,
                              t1 - t0, t2 - t1, sol);
    rc = st == GP_OK ? CLI_OK : cli_fail(ctx, st);
done:
    rc = cli_finish(ctx, rc);
    gp_solution_destroy(sol);
    cli_press_close(&press);
    gp_inkmap_reader_close(inks);
    gp_image_reader_close(reader);
    gp_image_destroy(resized);
    gp_image_destroy(image);
    gp_ctx_destroy(ctx);
    return rc;
}
