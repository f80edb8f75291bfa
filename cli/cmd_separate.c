/* SPDX-License-Identifier: MIT */
/* glossprint separate: an ink map as a file a print shop can run, PDF/X-4 or TIFF (docs/press.md).
 */
#include "cli.h"
#include "arg_loop.h"
#include "cmd_separate.h"
#include "context.h"
#include "messages.h"
#include "numbers.h"
#include "paths.h"
#include "report_pair.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CMD "separate"

static const char usage_text[] =
    "usage: glossprint separate INKS.tif -o JOB.pdf|JOB.tif [options]\n"
    "\n"
    "Converts the ink map's RGB to the press's CMYK through Little CMS and carries the white\n"
    "ink through as a named spot colour. JOB.pdf is a PDF/X-4 with one DeviceN image (Cyan,\n"
    "Magenta, Yellow, Black, White) and the press profile as its output intent; JOB.tif is a\n"
    "separated TIFF with the white as a Photoshop spot channel. Also writes a report JSON with\n"
    "the transform's parameters and the coverage limit. See docs/press.md.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE        the job (.pdf or .tif), required\n"
    "  --report FILE            the report JSON (default: beside the job, JOB.pdf ->\n"
    "                           JOB-pdf.json, JOB.tif -> JOB-tif.json)\n"
    "  --ink-profile FILE.icc   the ink map's RGB (default: sRGB)\n"
    "  --press-profile FILE.icc the press's CMYK (default: Ghostscript's default_cmyk.icc,\n"
    "                           a stand-in: ask the shop for theirs)\n"
    "  --intent NAME            perceptual, relative (default), saturation or absolute\n"
    "  --no-bpc                 no black-point compensation (default: on)\n"
    "  --tac PERCENT            total area coverage limit, 100-400 (default: the profile's)\n"
    "  --bits 8|16              bits per sample (default 8)\n"
    "  --dpi N                  pixels per inch of the print (default 700)\n"
    "  --width-mm MM            the print's width (sets the resolution instead of --dpi)\n"
    "  --bleed-mm MM            PDF: bleed on each side, edge pixels repeated (default 0)\n"
    "  --condition NAME         PDF: the output condition (default: the profile's name)\n"
    "  --white-name NAME        the white's spot name (default White)\n"
    "  --white-alternate C,M,Y,K  what a RIP that does not know the spot prints, percent\n"
    "                           (default 0,0,0,0: nothing)\n"
    "  --silver                 Color-Logic form: a 'CL 4713 SILVER' separation = 1 - white\n"
    "  --tiff photoshop|multiink  TIFF: the white as a Photoshop spot channel (default) or\n"
    "                           the TIFF 6 InkSet/InkNames form\n"
    "  --compression deflate|lzw  TIFF compression (default deflate)\n"
    "  --title TEXT             PDF: the document's title (default: the job's name)\n"
    "  --slug                   PDF: a 12.7 mm slug below the bleed, outside the trim: the\n"
    "                           job, press profile, ink limit, white and date\n"
    "  --proof FILE.png         also an sRGB proof: the CMYK back through the press profile\n"
    "                           (relative colorimetric, absolute under --intent absolute),\n"
    "                           over the white where it is printed and a metal grey where\n"
    "                           it is not\n"
    "  --quiet, --threads N     no notes; threads for parallel work\n";

typedef struct separate_args {
    cli_common common;
    const char *input, *output, *report;
    gp_separate_config cfg;
    const char *report_path; /* --report, or beside the job (then report_owned); NULL: none */
    char *report_owned;
} separate_args;

char *
cli_job_report_beside(const char *job_path)
{
    char *plain = cli_report_beside(job_path);
    const char *dot = cli_path_extension(job_path);
    if (!plain || !dot[0] || !dot[1])
        return plain;
    free(plain);
    /* JOB.pdf -> JOB-pdf.json: the job's extension, its dot a dash, before the report's */
    size_t n = strlen(dot) + 1;
    char *insert = malloc(n), *p = NULL;
    if (insert) {
        snprintf(insert, n, "-%s", dot + 1);
        p = cli_path_renamed(job_path, insert, ".json");
    }
    free(insert);
    return p;
}

static bool
parse_cmyk(const char *s, double out[4])
{
    if (!s)
        return false;
    char buf[128];
    snprintf(buf, sizeof buf, "%s", s);
    char *save = NULL, *tok = strtok_r(buf, ",", &save);
    for (int k = 0; k < 4; k++, tok = strtok_r(NULL, ",", &save)) {
        double v;
        if (!tok || !cli_parse_double(tok, 0, 100, &v))
            return false;
        out[k] = v / 100.0;
    }
    return tok == NULL;
}

static int
parse_intent(const char *s)
{
    static const char *const names[4] = {"perceptual", "relative", "saturation", "absolute"};
    for (int i = 0; s && i < 4; i++)
        if (strcmp(s, names[i]) == 0)
            return i;
    return -1;
}

/* Parses one option of the separation at argv[*i]: 1 if it was one, 0 if not, -1 on a usage
 * error already printed. */
static int
parse_option(gp_separate_config *c, int argc, char **argv, int *i)
{
    const char *arg = argv[*i], *val = *i + 1 < argc ? argv[*i + 1] : NULL;
    double d;
    long n;
    const char **str = NULL;
    if (strcmp(arg, "--ink-profile") == 0)
        str = &c->ink_profile;
    else if (strcmp(arg, "--press-profile") == 0)
        str = &c->press_profile;
    else if (strcmp(arg, "--condition") == 0)
        str = &c->condition;
    else if (strcmp(arg, "--white-name") == 0)
        str = &c->white_name;
    else if (strcmp(arg, "--title") == 0)
        str = &c->title;
    else if (strcmp(arg, "--proof") == 0)
        str = &c->proof;
    if (str) {
        if (!val || !*val)
            return cli_usage_error(CMD, "%s needs a value", arg), -1;
        *str = val;
    } else if (strcmp(arg, "--intent") == 0) {
        if ((c->intent = parse_intent(val)) < 0)
            return cli_usage_error(CMD,
                                   "--intent '%s': expected perceptual, relative, saturation "
                                   "or absolute",
                                   val ? val : ""),
                   -1;
    } else if (strcmp(arg, "--tac") == 0) {
        if (!cli_parse_double(val, 100, 400, &d))
            return cli_usage_error(CMD, "--tac '%s': expected a percentage from 100 to 400",
                                   val ? val : ""),
                   -1;
        c->tac_percent = d;
    } else if (strcmp(arg, "--bits") == 0) {
        if (!cli_parse_int(val, 8, 16, &n) || (n != 8 && n != 16))
            return cli_usage_error(CMD, "--bits '%s': expected 8 or 16", val ? val : ""), -1;
        c->bits = (int)n;
    } else if (strcmp(arg, "--dpi") == 0) {
        if (!cli_parse_double(val, 1, 100000, &d))
            return cli_usage_error(CMD, "--dpi '%s': expected 1 to 100000", val ? val : ""), -1;
        c->dpi = d;
    } else if (strcmp(arg, "--width-mm") == 0) {
        if (!cli_parse_double(val, 0.001, 1e6, &d))
            return cli_usage_error(CMD, "--width-mm '%s': expected a positive length",
                                   val ? val : ""),
                   -1;
        c->width_mm = d;
    } else if (strcmp(arg, "--bleed-mm") == 0) {
        if (!cli_parse_double(val, 0, 100, &d))
            return cli_usage_error(CMD, "--bleed-mm '%s': expected 0 to 100", val ? val : ""), -1;
        c->bleed_mm = d;
    } else if (strcmp(arg, "--white-alternate") == 0) {
        if (!parse_cmyk(val, c->white_alternate))
            return cli_usage_error(CMD, "--white-alternate '%s': expected C,M,Y,K in percent",
                                   val ? val : ""),
                   -1;
    } else if (strcmp(arg, "--tiff") == 0) {
        if (val && strcmp(val, "photoshop") == 0)
            c->tiff_form = GP_SEPARATE_TIFF_PHOTOSHOP;
        else if (val && strcmp(val, "multiink") == 0)
            c->tiff_form = GP_SEPARATE_TIFF_MULTIINK;
        else
            return cli_usage_error(CMD, "--tiff '%s': expected photoshop or multiink",
                                   val ? val : ""),
                   -1;
    } else if (strcmp(arg, "--compression") == 0) {
        if (val && (strcmp(val, "deflate") == 0 || strcmp(val, "lzw") == 0))
            c->tiff_lzw = strcmp(val, "lzw") == 0;
        else
            return cli_usage_error(CMD, "--compression '%s': expected deflate or lzw",
                                   val ? val : ""),
                   -1;
    } else if (strcmp(arg, "--no-bpc") == 0) {
        c->black_point_compensation = 0;
        return 1;
    } else if (strcmp(arg, "--silver") == 0) {
        c->silver = 1;
        return 1;
    } else if (strcmp(arg, "--slug") == 0) {
        c->slug = 1;
        return 1;
    } else {
        return 0;
    }
    (*i)++;
    return 1;
}

static const cli_help help = {usage_text, false};

/* separate's own options (cli_args.own): the job, its report and the separation's; then what
 * every command shares. */
static int
own_option(void *args, int argc, char **argv, int *i)
{
    separate_args *a = args;
    const char *arg = argv[*i];
    if (strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0 || strcmp(arg, "--report") == 0) {
        if (*i + 1 >= argc)
            return cli_usage_error(CMD, "%s needs a file", arg);
        *(strcmp(arg, "--report") == 0 ? &a->report : &a->output) = argv[++*i];
        return -1;
    }
    int r = parse_option(&a->cfg, argc, argv, i);
    if (r != 0)
        return r > 0 ? -1 : CLI_USAGE;
    return cli_shared_arg(CMD, argc, argv, i, &a->common, &help, &a->input, 1);
}

/* Parses the command line into a fresh `a`, with the report's path; returns -1 to go on, else
 * an exit code (a->report_owned then freed). */
static int
parse_args(int argc, char **argv, separate_args *a)
{
    memset(a, 0, sizeof *a);
    a->cfg = (gp_separate_config)GP_SEPARATE_INIT;
    const cli_args spec = {.cmd = CMD, .own = own_option, .own_args = a};
    int rc = cli_parse_args(&spec, argc, argv, 1);
    if (rc >= 0)
        return rc;
    if (!a->input)
        return cli_usage_error(CMD, "needs an ink map (INKS.tif)");
    if (!a->output)
        return cli_usage_error(CMD, "needs -o JOB.pdf or -o JOB.tif");
    a->report_owned = a->report ? NULL : cli_job_report_beside(a->output);
    a->report_path = a->report ? a->report : a->report_owned;
    const char *inputs[3] = {a->input, a->cfg.ink_profile, a->cfg.press_profile};
    const char *hit = cli_overwritten_input(a->output, inputs, 3);
    const char *taken[4] = {a->input, a->cfg.ink_profile, a->cfg.press_profile, a->output};
    const char *rhit = a->report_path ? cli_overwritten_input(a->report_path, taken, 4) : NULL;
    const char *proof_taken[5] = {a->input, a->cfg.ink_profile, a->cfg.press_profile, a->output,
                                  a->report_path};
    const char *phit =
        a->cfg.proof && !hit && !rhit ? cli_overwritten_input(a->cfg.proof, proof_taken, 5) : NULL;
    if (phit) {
        free(a->report_owned);
        a->report_owned = NULL;
        a->report_path = NULL;
        return cli_usage_error(CMD, "the proof %s would overwrite %s", a->cfg.proof, phit);
    }
    /* INKS.tif -o INKS.pdf: both reports would be INKS.json (print --separate refuses it too) */
    char *inks_report = hit || rhit ? NULL : cli_report_beside(a->input);
    const char *mine[1] = {a->report_path};
    bool clash = inks_report && a->report_path && cli_overwritten_input(inks_report, mine, 1);
    free(inks_report);
    if (!hit && !rhit && !clash)
        return -1;
    rc = hit    ? cli_usage_error(CMD, "the output %s would overwrite the input %s", a->output, hit)
         : rhit ? cli_usage_error(CMD, "the report %s would overwrite %s", a->report_path, rhit)
                : cli_usage_error(CMD,
                                  "the separation's report %s would replace the ink map's report: "
                                  "name the job differently, or its report with --report",
                                  a->report_path);
    free(a->report_owned);
    a->report_owned = NULL;
    a->report_path = NULL;
    return rc;
}

/* The line on what was written, "" when quiet: kept until the outputs are in place (a commit
 * that fails must not follow a line that says the job was written). */
static void
done_line(char *line, size_t n, const char *output, const gp_separation_info *info, bool quiet)
{
    line[0] = '\0';
    if (!quiet)
        snprintf(line, n,
                 "glossprint: %s: %s %dx%d, %.1f x %.1f mm at %.0f dpi, %s, TAC %.0f%% (%llu "
                 "pixels limited, max %.0f%%)",
                 output, info->format == GP_SEPARATE_PDF ? "PDF/X-4" : "TIFF", (int)info->width,
                 (int)info->height, info->width_mm, info->height_mm, info->dpi, info->white_name,
                 info->tac_percent, (unsigned long long)info->pixels_limited,
                 info->max_coverage_percent);
}

/* Separates the ink map file and writes the report. */
static int
run(gp_ctx *ctx, const char *input, const char *output, const char *report,
    const gp_separate_config *cfg, bool quiet, char done[CLI_DONE_LINE])
{
    gp_separation_info info = GP_SEPARATION_INFO_INIT;
    int rc = cli_check_report_beside(ctx, input);
    if (rc != CLI_OK)
        return rc;
    cli_check_gamut_separation(ctx, input, cfg);
    gp_status st = gp_separate_file(ctx, input, output, cfg, &info);
    if (st == GP_OK && report)
        st = gp_separation_info_write(ctx, &info, input, output, report);
    if (st != GP_OK)
        return cli_fail(ctx, st);
    done_line(done, CLI_DONE_LINE, output, &info, quiet);
    return CLI_OK;
}

/* What print --separate's job tracks between the strips of its ink map. */
struct cli_separation {
    gp_ctx *ctx;
    gp_separation_writer *writer;
    const char *inks_path, *job_path; /* borrowed from the caller */
    char *report;                     /* the report beside the job, or NULL */
    bool quiet;
    int failed; /* the exit code of a strip that failed (already printed), or CLI_OK */
};

int
cli_separate_begin(gp_ctx *ctx, const char *inks_path, const char *job_path, const char *proof,
                   int32_t width, int32_t height, double dpi, bool quiet, cli_separation **out)
{
    *out = NULL;
    if (cli_overwritten_input(job_path, &inks_path, 1))
        return cli_usage_error("print", "--separate %s would overwrite the ink map", job_path);
    char *report = cli_job_report_beside(job_path);
    const char *taken[3] = {inks_path, job_path, report};
    if (report && cli_overwritten_input(report, taken, 2)) {
        free(report);
        return cli_usage_error("print", "the separation's report would overwrite %s", inks_path);
    }
    const char *proof_hit = proof ? cli_overwritten_input(proof, taken, 3) : NULL;
    if (proof_hit) {
        free(report);
        return cli_usage_error("print", "the proof %s would overwrite %s", proof, proof_hit);
    }
    cli_separation *s = calloc(1, sizeof *s);
    if (!s) {
        free(report);
        return cli_error(CLI_IO, "%s: out of memory", job_path);
    }
    /* print --separate takes the defaults of `glossprint separate` */
    gp_separate_config cfg = GP_SEPARATE_INIT;
    cfg.proof = proof;
    cfg.dpi = dpi;
    gp_status st = gp_separation_writer_open(ctx, job_path, width, height, &cfg, &s->writer);
    if (st != GP_OK) {
        free(report);
        free(s);
        return cli_fail(ctx, st);
    }
    s->ctx = ctx;
    s->inks_path = inks_path;
    s->job_path = job_path;
    s->report = report;
    s->quiet = quiet;
    *out = s;
    return CLI_OK;
}

int
cli_separate_rows(cli_separation *s, int32_t rows, const uint8_t *inks)
{
    if (s->failed != CLI_OK)
        return s->failed;
    gp_status st = gp_separation_writer_write(s->writer, rows, inks);
    if (st != GP_OK)
        s->failed = cli_fail(s->ctx, st);
    return s->failed;
}

int
cli_separate_end(cli_separation *s, bool commit, char done[CLI_DONE_LINE])
{
    done[0] = '\0';
    if (!s)
        return CLI_OK;
    int rc = s->failed;
    commit = commit && rc == CLI_OK;
    gp_separation_info info = GP_SEPARATION_INFO_INIT;
    gp_status st = gp_separation_writer_close(s->writer, commit, &info);
    if (commit && st == GP_OK && s->report)
        st = gp_separation_info_write(s->ctx, &info, s->inks_path, s->job_path, s->report);
    if (commit && st != GP_OK)
        rc = cli_fail(s->ctx, st);
    else if (commit)
        done_line(done, CLI_DONE_LINE, s->job_path, &info, s->quiet);
    free(s->report);
    free(s);
    return rc;
}

int
cli_separate_inkmap(gp_ctx *ctx, const gp_inkmap *inkmap, const char *inks_path,
                    const char *job_path, double dpi, bool quiet)
{
    cli_separation *s = NULL;
    int rc = cli_separate_begin(ctx, inks_path, job_path, NULL, gp_inkmap_width(inkmap),
                                gp_inkmap_height(inkmap), dpi, quiet, &s);
    if (rc == CLI_OK)
        rc = cli_separate_rows(s, gp_inkmap_height(inkmap), gp_inkmap_data_const(inkmap));
    char done[CLI_DONE_LINE];
    int ended = cli_separate_end(s, rc == CLI_OK, done);
    return rc != CLI_OK ? rc : ended;
}

int
cmd_separate(int argc, char **argv)
{
    separate_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    gp_ctx *ctx = cli_ctx_create(&a.common);
    char done[CLI_DONE_LINE] = "";
    rc = ctx ? cli_finish(ctx,
                          run(ctx, a.input, a.output, a.report_path, &a.cfg, a.common.quiet, done))
             : CLI_IO;
    if (rc == CLI_OK && done[0])
        cli_line("%s", done);
    gp_ctx_destroy(ctx);
    free(a.report_owned);
    return rc;
}
