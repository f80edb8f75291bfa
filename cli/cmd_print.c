/* SPDX-License-Identifier: MIT */
/* glossprint print: optimize the ink map that prints an HDR image (Dong 2012, section 3.3). */
#include "cli.h"
#include "viewing_opts.h"
#include "arg_loop.h"
#include "cmd_separate.h"
#include "context.h"
#include "messages.h"
#include "numbers.h"
#include "options.h"
#include "paths.h"
#include "press_setup.h"
#include "rows.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#define CMD "print"

static const char usage_text[] =
    "usage: glossprint print IN -o INKS.tif [options]\n"
    "\n"
    "Optimizes the exposure of every frame and the ink of every pixel so that the print of\n"
    "IN (OpenEXR, Radiance or PFM) sweeps through the image's exposures as the light moves or\n"
    "the print turns (Dong et al. 2012, section 3.3). Writes the ink map (8-bit TIFF: r, g, b\n"
    "and white ink) and a report JSON (exposures, measures, timings).\n"
    "\n"
    "options:\n"
    "  -o, --output FILE       the ink map (.tif), required\n"
    "  --report FILE           the report JSON (default: beside the ink map, .json)\n"
    "  --separate JOB.pdf|JOB.tif  also the shop's file, as `glossprint separate` writes it\n"
    "  --proof PROOF.png       with --separate: also the job's sRGB proof, as `glossprint\n"
    "                          separate --proof` writes it\n"
    "  --gamut FILE.csv        a measured gamut (default: the virtual press, 16 levels)\n"
    "  --method default|paper  ours (default) or the paper's method as written\n"
    "  --iterations N          at most N ink+exposure iterations (default 10)\n"
    "  --exact                 solve every distinct pixel colour (default: a table over\n"
    "                          log-RGB, --bin stops wide)\n"
    "  --bin STOPS             the table's cell width in stops (default 0.25)\n"
    "  --init sweep|minmax|percentile  the exposures: the sweep a viewer sees, held by our\n"
    "                          method (default; docs/seen.md); the darkest/brightest pixel\n"
    "                          at 0.1/0.9 (the paper's, default of --method paper); or\n"
    "                          percentiles of the luminance\n"
    "  --percentile P          the sweep and percentile rules' P, 0 < P < 50 (default 1)\n"
    "  --neighbours M          nearest gamut samples per ink (default 5)\n"
    "  --keep-frames           measure and report the frames where the viewing places them\n"
    "                          (default, with --half-angles auto and our method: moved, the\n"
    "                          inks chosen, to where the print shows each frame's exposure;\n"
    "                          docs/seen.md)\n"
    "  --quiet, --threads N    no progress or notes; threads for parallel work\n"
    "viewing options:\n";

typedef struct print_args {
    cli_common common;
    const char *input, *output, *report, *gamut, *separate, *proof;
    bool init_given;  /* --init: else --method paper starts from the paper's exposures */
    bool keep_frames; /* --keep-frames */
    gp_viewing_config viewing;
    gp_optimize_config opt;
    const char *report_path; /* --report, or beside the ink map (then report_owned); NULL: none */
    char *report_owned;
} print_args;

static const cli_help help = {usage_text, true};

/* print's own options (cli_args.own), then what every command shares. */
static int
own_option(void *args, int argc, char **argv, int *i)
{
    print_args *a = args;
    const char *arg = argv[*i], *val = *i + 1 < argc ? argv[*i + 1] : NULL;
    long n;
    double d;
    if (strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0) {
        return cli_option_value(CMD, argc, argv, i, "a file", &a->output);
    } else if (strcmp(arg, "--report") == 0) {
        return cli_option_value(CMD, argc, argv, i, "a file", &a->report);
    } else if (strcmp(arg, "--separate") == 0) {
        if (!val || !*val)
            return cli_usage_error(CMD, "--separate needs a .pdf or .tif file");
        a->separate = val;
    } else if (strcmp(arg, "--proof") == 0) {
        return cli_option_value(CMD, argc, argv, i, "a .png file", &a->proof);
    } else if (strcmp(arg, "--gamut") == 0) {
        return cli_option_value(CMD, argc, argv, i, "a CSV file", &a->gamut);
    } else if (strcmp(arg, "--method") == 0) {
        if (val && strcmp(val, "paper") == 0)
            a->opt.method = GP_METHOD_PAPER;
        else if (val && strcmp(val, "default") == 0)
            a->opt.method = GP_METHOD_DEFAULT;
        else
            return cli_usage_error(CMD, "--method '%s': expected default or paper", val ? val : "");
    } else if (strcmp(arg, "--iterations") == 0) {
        if (!cli_parse_int(val, 1, 1000, &n))
            return cli_usage_error(CMD, "--iterations '%s': expected an integer from 1 to 1000",
                                   val ? val : "");
        a->opt.iterations = (int)n;
    } else if (strcmp(arg, "--keep-frames") == 0) {
        a->keep_frames = true;
        return -1;
    } else if (strcmp(arg, "--exact") == 0) {
        a->opt.exact = 1;
        return -1;
    } else if (strcmp(arg, "--bin") == 0) {
        if (!cli_parse_double(val, 1e-3, 2, &d))
            return cli_usage_error(CMD, "--bin '%s': expected stops from 0.001 to 2",
                                   val ? val : "");
        a->opt.bin_stops = d;
    } else if (strcmp(arg, "--init") == 0) {
        a->init_given = true;
        if (val && strcmp(val, "sweep") == 0)
            a->opt.init = GP_INIT_SWEEP;
        else if (val && strcmp(val, "minmax") == 0)
            a->opt.init = GP_INIT_MINMAX;
        else if (val && strcmp(val, "percentile") == 0)
            a->opt.init = GP_INIT_PERCENTILE;
        else
            return cli_usage_error(CMD, "--init '%s': expected sweep, minmax or percentile",
                                   val ? val : "");
    } else if (strcmp(arg, "--percentile") == 0) {
        if (!cli_parse_double(val, 0, 50, &d) || d <= 0 || d >= 50)
            return cli_usage_error(CMD, "--percentile '%s': expected a number in (0, 50)",
                                   val ? val : "");
        a->opt.percentile = d;
    } else if (strcmp(arg, "--neighbours") == 0 || strcmp(arg, "--neighbors") == 0) {
        if (!cli_parse_int(val, 1, 16, &n))
            return cli_usage_error(CMD, "%s '%s': expected an integer from 1 to 16", arg,
                                   val ? val : "");
        a->opt.neighbours = (int)n;
    } else {
        return cli_shared_arg(CMD, argc, argv, i, &a->common, &help, &a->input, 1);
    }
    (*i)++; /* past the value */
    return -1;
}

/* The report's path once the ink map's is known: it may not replace an input or the map, nor
 * be the separation's report. On an exit code, a->report_owned is freed. */
static int
check_report(print_args *a)
{
    a->report_path = cli_report_path(a->report, a->output, &a->report_owned);
    const char *taken[4] = {a->input, a->gamut, a->output, a->viewing.probe_path};
    const char *hit = a->report_path ? cli_overwritten_input(a->report_path, taken, 4) : NULL;
    int rc = -1;
    if (hit)
        rc = cli_usage_error(CMD, "the report %s would overwrite %s", a->report_path, hit);
    /* the separation's report (JOB-pdf.json) may not be the print's (--report) */
    char *sep_report = a->separate && rc < 0 ? cli_job_report_beside(a->separate) : NULL;
    const char *mine[1] = {a->report_path};
    if (sep_report && a->report_path && cli_overwritten_input(sep_report, mine, 1))
        rc = cli_usage_error(CMD,
                             "the separation's report and the print's would both be %s: name the "
                             "job differently, or the print's report with --report",
                             a->report_path);
    free(sep_report);
    if (rc >= 0) {
        free(a->report_owned);
        a->report_owned = NULL;
        a->report_path = NULL;
    }
    return rc;
}

/* Parses the command line into a fresh `a`; returns -1 to go on, else an exit code. */
static int
parse_args(int argc, char **argv, print_args *a)
{
    memset(a, 0, sizeof *a);
    a->viewing = (gp_viewing_config)GP_VIEWING_INIT;
    a->opt = (gp_optimize_config)GP_OPTIMIZE_INIT;
    const cli_args spec = {.cmd = CMD, .viewing = &a->viewing, .own = own_option, .own_args = a};
    int rc = cli_parse_args(&spec, argc, argv, 1);
    if (rc >= 0)
        return rc;
    if (!a->input)
        return cli_usage_error(CMD, "needs an HDR image");
    /* the paper's method as written starts from the paper's exposures */
    if (a->opt.method == GP_METHOD_PAPER && !a->init_given)
        a->opt.init = GP_INIT_MINMAX;
    if (!a->output)
        return cli_usage_error(CMD, "needs -o INKS.tif");
    const char *inputs[3] = {a->input, a->gamut, a->viewing.probe_path};
    const char *hit = cli_overwritten_input(a->output, inputs, 3);
    if (hit)
        return cli_usage_error(CMD, "the output %s would overwrite the input %s", a->output, hit);
    if (a->proof && !a->separate)
        return cli_usage_error(CMD, "--proof is the separation's: it needs --separate JOB.pdf");
    const char *proof_taken[4] = {a->input, a->gamut, a->viewing.probe_path, a->report};
    hit = a->proof ? cli_overwritten_input(a->proof, proof_taken, 4) : NULL;
    if (hit)
        return cli_usage_error(CMD, "the proof %s would overwrite %s", a->proof, hit);
    gp_format named = gp_format_from_path(a->output);
    if (named != GP_FORMAT_UNKNOWN && named != GP_FORMAT_TIFF)
        return cli_usage_error(CMD, "the ink map is a TIFF: name it .tif, not '%s'", a->output);
    return check_report(a);
}

/* Where pass 2's inks go: the ink map, and the press's files if asked for. */
typedef struct print_sink {
    gp_inkmap_writer *inks;
    cli_separation *separation;
    int separate_rc; /* the separation's exit code: it prints its own errors */
} print_sink;

static gp_status
write_rows(void *user, int32_t y0, int32_t rows, const uint8_t *inks)
{
    (void)y0;
    print_sink *sink = user;
    gp_status st = gp_inkmap_writer_write(sink->inks, rows, inks);
    if (st == GP_OK && sink->separation) {
        sink->separate_rc = cli_separate_rows(sink->separation, rows, inks);
        if (sink->separate_rc != CLI_OK)
            return GP_ERR_IO;
    }
    return st;
}

int
cmd_print(int argc, char **argv)
{
    print_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    gp_ctx *ctx = cli_ctx_create(&a.common);
    if (!ctx) {
        free(a.report_owned);
        return CLI_IO;
    }
    /* Messages without a file of their own (out of memory while optimizing) name this one. */
    gp_ctx_set_subject(ctx, a.input);
    cli_press press;
    cli_press_paths(&press, a.gamut, &a.viewing);
    gp_image_reader *reader = NULL;
    gp_solution *sol = NULL;
    double t0 = gp_clock_seconds();
    /* the image is read in rows, twice (docs/design.md, "Two passes"): never whole in memory */
    gp_status st = gp_image_reader_open(ctx, a.input, &reader);
    double t1 = gp_clock_seconds();
    if (st == GP_OK)
        st = cli_press_open(ctx, &press, a.gamut, &a.viewing);
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, press.gamut, press.viewing, &press.appearance);
    double t2 = gp_clock_seconds();
    int32_t width = reader ? gp_image_reader_width(reader) : 0;
    int32_t height = reader ? gp_image_reader_height(reader) : 0;
    /* The ink map, and the press's files with it, are written strip by strip as pass 2 makes
     * them; all are held and committed together by cli_finish. */
    print_sink sink = {NULL, NULL, CLI_OK};
    if (st == GP_OK)
        st = gp_inkmap_writer_open(ctx, a.output, width, height, &sink.inks);
    if (st == GP_OK && a.separate) {
        /* print --separate takes separate's defaults: a measured gamut's chart should have too */
        gp_separate_config job = GP_SEPARATE_INIT;
        if (a.gamut)
            (void)gp_fit_separation_check(ctx, a.gamut, &job);
        sink.separate_rc = cli_separate_begin(ctx, a.output, a.separate, a.proof, width, height, 0,
                                              a.common.quiet, &sink.separation);
    }
    /* the frames placed from the gamut move to where this print shows them */
    if (st == GP_OK && !a.keep_frames && a.opt.method == GP_METHOD_DEFAULT &&
        a.viewing.half_angles_auto)
        a.opt.move_frames = press.viewing;
    if (st == GP_OK && sink.separate_rc == CLI_OK)
        st = gp_optimize_rows(ctx, width, height, cli_reader_rows, reader, press.gamut,
                              press.appearance, &a.opt, write_rows, &sink, &sol);
    if (st == GP_OK && gp_solution_moved_viewing(sol))
        st = cli_press_view_at(ctx, &press, gp_solution_moved_viewing(sol));
    bool done = st == GP_OK && sink.separate_rc == CLI_OK;
    gp_status closed = sink.inks ? gp_inkmap_writer_close(sink.inks, done) : GP_OK;
    if (st == GP_OK && sink.separate_rc == CLI_OK)
        st = closed;
    if (st == GP_OK && a.report_path)
        st = cli_press_report(ctx, &press, a.report_path, a.input, a.gamut, a.output, t1 - t0,
                              t2 - t1, sol);
    /* a failed separation has printed its own error */
    rc = sink.separate_rc != CLI_OK ? sink.separate_rc : (st == GP_OK ? CLI_OK : cli_fail(ctx, st));
    char sep_done[CLI_DONE_LINE] = "";
    if (sink.separation) {
        int sep_rc = cli_separate_end(sink.separation, rc == CLI_OK, sep_done);
        rc = rc == CLI_OK ? sep_rc : rc;
    }
    rc = cli_finish(ctx, rc);
    if (rc == CLI_OK && sep_done[0])
        cli_line("%s", sep_done);
    if (rc == CLI_OK && !a.common.quiet) {
        const gp_metrics *m = gp_solution_metrics(sol);
        const gp_seen *seen = &m->seen;
        cli_line("glossprint: %s: shows %d of %d frames at their own exposure (%d distinct, "
                 "%.2f stops); as seen: coverage %.3f, median SSIM %.3f, median CIEDE2000 %.2f, "
                 "%d informative frames, %d distinct in the schedule; rmse %.4f, exposure span "
                 "%.2f of %.2f stops, inversions %.4f, %d iterations, %.2f s",
                 a.output, seen->frames_shown, m->frames, seen->shown_distinct,
                 seen->shown_span_stops, seen->coverage, seen->median_ssim, seen->median_de2000,
                 seen->informative_frames, seen->distinct_exposures, m->rmse,
                 m->exposure_span_stops, m->image_range_stops, m->inversion_rate,
                 gp_solution_iteration_count(sol), gp_clock_seconds() - t0);
        const gp_viewing_config *vc = gp_viewing_get_config(press.viewing);
        if (vc->press_changes_to_deg > vc->press_changes_from_deg)
            cli_line("glossprint: %s: this press changes between half angles of %.2f and %.2f "
                     "degrees; the sweep is at %.2f to %.2f: tilt the print or move the light "
                     "through that range (the half angle is half the angle from the mirror "
                     "direction)",
                     a.output, vc->press_changes_from_deg, vc->press_changes_to_deg,
                     gp_viewing_half_angle_deg(press.viewing, 0),
                     gp_viewing_half_angle_deg(press.viewing, m->frames - 1));
        if (vc->frames_where_shown && vc->shown_reach_stops[0] >= vc->shown_reach_stops[1])
            cli_line("glossprint: %s: turned through its sweep, this print shows exposures from "
                     "%+.2f to %+.2f stops; each frame is where it shows that frame's exposure",
                     a.output, vc->shown_reach_stops[0], vc->shown_reach_stops[1]);
    }
    gp_solution_destroy(sol);
    cli_press_close(&press);
    gp_image_reader_close(reader);
    gp_ctx_destroy(ctx);
    free(a.report_owned);
    return rc;
}
