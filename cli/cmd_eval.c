/* SPDX-License-Identifier: MIT */
/* glossprint eval: score any ink map against an HDR image under a gamut and a viewing. */
#include "cli.h"
#include "viewing_opts.h"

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
    "  --exposures FILE.json   a report (its \"exposures\") or a JSON array, one per frame\n"
    "  --resize                scale IN to the ink map's size when they differ\n"
    "  --report FILE           where the report JSON goes (default: standard output)\n"
    "  --gamut FILE.csv        a measured gamut (default: the virtual press, 16 levels)\n"
    "  --quiet, --threads N    no notes; threads for parallel work\n"
    "viewing options:\n";

typedef struct eval_args {
    cli_common common;
    const char *inkmap, *hdr, *exposures, *report, *gamut;
    bool resize;
    gp_viewing_config viewing;
} eval_args;

static void
usage(FILE *fp)
{
    fputs(usage_text, fp);
    fputs(cli_viewing_help(), fp);
}

static int
parse_args(int argc, char **argv, eval_args *a)
{
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        cli_viewing_result r = cli_viewing_parse(&a->viewing, CMD, argc, argv, &i);
        if (r == CLI_VIEWING_ERROR)
            return CLI_USAGE;
        if (r == CLI_VIEWING_HANDLED)
            continue;
        const char **slot = strcmp(arg, "--hdr") == 0         ? &a->hdr
                            : strcmp(arg, "--exposures") == 0 ? &a->exposures
                            : strcmp(arg, "--report") == 0    ? &a->report
                            : strcmp(arg, "--gamut") == 0     ? &a->gamut
                                                              : NULL;
        if (slot) {
            int rc = cli_option_value(CMD, argc, argv, &i, "a file", slot);
            if (rc >= 0)
                return rc;
        } else if (strcmp(arg, "--resize") == 0) {
            a->resize = true;
        } else {
            int rc = cli_shared_arg(CMD, argc, argv, &i, &a->common, usage, &a->inkmap, 1);
            if (rc >= 0)
                return rc;
        }
    }
    if (!a->inkmap)
        return cli_usage_error(CMD, "needs an ink map");
    if (!a->hdr)
        return cli_usage_error(CMD, "needs --hdr IN");
    if (a->report) {
        const char *inputs[5] = {a->inkmap, a->hdr, a->exposures, a->gamut, a->viewing.probe_path};
        const char *hit = cli_overwritten_input(a->report, inputs, 5);
        if (hit)
            return cli_usage_error(CMD, "the report %s would overwrite the input %s", a->report,
                                   hit);
    }
    return -1;
}

static gp_status
reader_rows(void *reader, int32_t y0, int32_t rows, float *rgb)
{
    return gp_image_reader_read(reader, y0, rows, rgb);
}

static gp_status
image_rows(void *image, int32_t y0, int32_t rows, float *rgb)
{
    size_t row = (size_t)gp_image_width(image) * 3;
    memcpy(rgb, gp_image_pixels_const(image) + (size_t)y0 * row, (size_t)rows * row * sizeof *rgb);
    return GP_OK;
}

static gp_status
ink_rows(void *reader, int32_t y0, int32_t rows, uint8_t *inks)
{
    return gp_inkmap_reader_read(reader, y0, rows, inks);
}

int
cmd_eval(int argc, char **argv)
{
    eval_args a;
    memset(&a, 0, sizeof a);
    a.viewing = (gp_viewing_config)GP_VIEWING_INIT;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    gp_ctx *ctx = cli_ctx_create(&a.common);
    if (!ctx)
        return CLI_IO;
    /* Messages without a file of their own (out of memory while optimizing) name this one. */
    gp_ctx_set_subject(ctx, a.inkmap);
    /* The report names every file by its absolute path, so render and report find them from
     * any folder. */
    char *probe_abs = a.viewing.probe_path ? cli_absolute(a.viewing.probe_path) : NULL;
    char *gamut_abs = a.gamut ? cli_absolute(a.gamut) : NULL;
    if (probe_abs)
        a.viewing.probe_path = probe_abs;
    gp_image_reader *reader = NULL;
    gp_image *image = NULL, *resized = NULL;
    gp_inkmap_reader *inks = NULL;
    gp_gamut *gamut = NULL;
    gp_viewing *viewing = NULL;
    gp_appearance *app = NULL;
    gp_solution *sol = NULL;
    double exposures[GP_MAX_FRAMES];
    int nexp = 0;
    double t0 = cli_seconds();
    /* the ink map and the image are read in rows, twice (docs/design.md, "Two passes") */
    gp_status st = gp_inkmap_reader_open(ctx, a.inkmap, &inks);
    if (st == GP_OK)
        st = gp_image_reader_open(ctx, a.hdr, &reader);
    if (st == GP_OK && a.exposures)
        st = gp_report_read_exposures(ctx, a.exposures, exposures, GP_MAX_FRAMES, &nexp);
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
    double t1 = cli_seconds();
    if (st == GP_OK)
        st =
            a.gamut ? gp_gamut_load(ctx, a.gamut, &gamut) : gp_gamut_virtual(ctx, NULL, 16, &gamut);
    if (st == GP_OK)
        st = gp_viewing_fit_gamut(ctx, &a.viewing, gamut);
    if (st == GP_OK)
        st = gp_viewing_create(ctx, &a.viewing, &viewing);
    if (st == GP_OK && a.exposures && nexp != gp_viewing_frames(viewing)) {
        rc = cli_error(CLI_BAD_INPUT, "%s: %d exposures for %d frames", a.exposures, nexp,
                       gp_viewing_frames(viewing));
        goto done;
    }
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, gamut, viewing, &app);
    double t2 = cli_seconds();
    if (st == GP_OK)
        st = gp_evaluate_rows(ctx, width, height, resized ? image_rows : reader_rows,
                              resized ? (void *)resized : (void *)reader, ink_rows, inks, gamut,
                              app, a.exposures ? exposures : NULL, &sol);
    char *input_abs = NULL;
    if (st == GP_OK) {
        /* Absolute, so that the report finds the image from any folder. */
        input_abs = cli_absolute(a.hdr);
        gp_report_source src = GP_REPORT_SOURCE_INIT;
        src.input_path = input_abs ? input_abs : a.hdr;
        src.gamut_path = gamut_abs ? gamut_abs : a.gamut;
        src.gamut = gamut;
        src.viewing = viewing;
        src.inkmap_path = a.inkmap;
        src.read_s = t1 - t0;
        src.appearance_s = t2 - t1;
        st = gp_report_write(ctx, a.report ? a.report : "-", &src, sol);
    }
    free(input_abs);
    rc = st == GP_OK ? CLI_OK : cli_fail(ctx, st);
done:
    rc = cli_finish(ctx, rc);
    gp_solution_destroy(sol);
    gp_appearance_destroy(app);
    gp_viewing_destroy(viewing);
    gp_gamut_destroy(gamut);
    gp_inkmap_reader_close(inks);
    gp_image_reader_close(reader);
    gp_image_destroy(resized);
    gp_image_destroy(image);
    free(probe_abs);
    free(gamut_abs);
    gp_ctx_destroy(ctx);
    return rc;
}
