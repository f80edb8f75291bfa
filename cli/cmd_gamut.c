/* SPDX-License-Identifier: MIT */
/*
 * glossprint gamut: make a gamut with the virtual press, describe one, plot how the whole
 * gamut looks over the frames (the paper's Figure 3b), and write its appearance table.
 */
#include "cli.h"
#include "viewing_opts.h"
#include "arg_loop.h"
#include "context.h"
#include "json_string.h"
#include "messages.h"
#include "numbers.h"
#include "options.h"
#include "paths.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CMD "gamut"

static const char usage_text[] =
    "usage: glossprint gamut virtual -o FILE.csv [--levels N] [--params FILE]\n"
    "       glossprint gamut info FILE.csv [--json]\n"
    "       glossprint gamut plot FILE.csv -o FILE.png [--size WxH] [--linear] [viewing]\n"
    "       glossprint gamut appearance FILE.csv -o TABLE.csv [viewing]\n"
    "\n"
    "virtual     the virtual press (docs/virtual-press.md): N evenly spaced levels per ink\n"
    "            (2 to 32, default 16: 65,536 samples; 32: 1,048,576, a 160 MB CSV); --params\n"
    "            FILE sets its physical\n"
    "            parameters ('name = value' lines)\n"
    "info        samples, levels per ink and the range of every parameter (--json: as JSON)\n"
    "plot        how every sample looks over the frames: a density of the appearance curves,\n"
    "            frames left to right, appearance bottom to top (log scale from 1e-4 unless\n"
    "            --linear), the R, G and B channels in their colours; default size 640x400\n"
    "appearance  the normalized appearance table as CSV, one row per sample and frame:\n"
    "            r,g,b,w,frame,half_angle_deg,R,G,B\n"
    "\n"
    "FILE.csv is a gamut in the CSV format of docs/gamut-csv.md ('-': standard input); an\n"
    "output of '-' is standard output. Also: --quiet, --threads N, --adapt-white.\n"
    "\n"
    "viewing options:\n";

static const cli_help help = {usage_text, true};

/* What every gamut subcommand parses. */
typedef struct gamut_args {
    const char *sub; /* virtual, info, plot or appearance */
    const char *input;
    const char *output;
    const char *params;
    int levels;
    bool json;
    bool linear;
    int width, height;
    gp_viewing_config viewing;
    cli_common common;
} gamut_args;

/* The options of `glossprint gamut SUB` (cli_args.own), then what every command shares. */
static int
own_option(void *args, int argc, char **argv, int *i)
{
    gamut_args *a = args;
    const char *sub = a->sub, *arg = argv[*i], *next = *i + 1 < argc ? argv[*i + 1] : NULL;
    if (strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0) {
        return cli_option_value(CMD, argc, argv, i, "a file", &a->output);
    } else if (strcmp(sub, "virtual") == 0 && strcmp(arg, "--levels") == 0) {
        long n;
        /* 64 levels would be 2^24 samples, a 2.6 GB CSV and a 4 GB appearance table at 20
         * frames; 256 would be 2^32 samples, 154 GB: no run could use them. */
        if (!next || !cli_parse_int(next, 2, 32, &n))
            return cli_usage_error(CMD, "--levels '%s': expected an integer from 2 to 32",
                                   next ? next : "");
        a->levels = (int)n;
    } else if (strcmp(sub, "virtual") == 0 && strcmp(arg, "--params") == 0) {
        if (!next)
            return cli_usage_error(CMD, "--params needs a file");
        a->params = next;
    } else if (strcmp(sub, "info") == 0 && strcmp(arg, "--json") == 0) {
        a->json = true;
        return -1;
    } else if (strcmp(sub, "plot") == 0 && strcmp(arg, "--linear") == 0) {
        a->linear = true;
        return -1;
    } else if (strcmp(sub, "plot") == 0 && strcmp(arg, "--size") == 0) {
        int w = 0, h = 0;
        char extra;
        if (!next || sscanf(next, "%dx%d%c", &w, &h, &extra) != 2 || w < 16 || h < 16 || w > 8192 ||
            h > 8192)
            return cli_usage_error(CMD, "--size '%s': expected WxH, 16 to 8192 each",
                                   next ? next : "");
        a->width = w;
        a->height = h;
    } else {
        return cli_shared_arg(CMD, argc, argv, i, &a->common, &help, &a->input,
                              strcmp(sub, "virtual") != 0);
    }
    (*i)++; /* past the value */
    return -1;
}

/* Parses argv[2..] of `glossprint gamut SUB ...` into a fresh `a`; returns -1 to go on, else an
 * exit code. */
static int
parse_args(const char *sub, int argc, char **argv, gamut_args *a)
{
    memset(a, 0, sizeof *a);
    a->sub = sub;
    a->viewing = (gp_viewing_config)GP_VIEWING_INIT;
    a->levels = 16;
    a->width = 640;
    a->height = 400;
    bool takes_viewing = strcmp(sub, "plot") == 0 || strcmp(sub, "appearance") == 0;
    const cli_args spec = {.cmd = CMD,
                           .viewing = takes_viewing ? &a->viewing : NULL,
                           .own = own_option,
                           .own_args = a};
    int rc = cli_parse_args(&spec, argc, argv, 2);
    if (rc >= 0)
        return rc;
    if (strcmp(sub, "virtual") != 0 && !a->input)
        return cli_usage_error(CMD, "%s needs a gamut file", sub);
    if (strcmp(sub, "info") != 0 && !a->output)
        return cli_usage_error(CMD, "%s needs -o FILE", sub);
    const char *inputs[3] = {a->input, a->params, a->viewing.probe_path};
    const char *hit = a->output ? cli_overwritten_input(a->output, inputs, 3) : NULL;
    if (hit)
        return cli_usage_error(CMD, "the output %s would overwrite the input %s", a->output, hit);
    return -1;
}

static int
run_virtual(gp_ctx *ctx, const gamut_args *a)
{
    gp_press_params p;
    gp_press_params_default(&p);
    gp_status st = GP_OK;
    if (a->params)
        st = gp_press_params_load(ctx, a->params, &p);
    gp_gamut *g = NULL;
    if (st == GP_OK)
        st = gp_gamut_virtual(ctx, &p, a->levels, &g);
    if (st == GP_OK)
        st = gp_gamut_save(ctx, g, a->output);
    gp_gamut_destroy(g);
    return st == GP_OK ? CLI_OK : cli_fail(ctx, st);
}

static int
run_info(gp_ctx *ctx, const gamut_args *a)
{
    gp_gamut *g;
    gp_status st = gp_gamut_load(ctx, a->input, &g);
    if (st != GP_OK)
        return cli_fail(ctx, st);
    static const char *const inks = "rgbw";
    static const char *const params[9] = {"rd_r", "rd_g",    "rd_b",    "rs_r",   "rs_g",
                                          "rs_b", "alpha_r", "alpha_g", "alpha_b"};
    double lo[9], hi[9];
    for (int i = 0; i < 9; i++) {
        lo[i] = HUGE_VAL;
        hi[i] = -HUGE_VAL;
    }
    const gp_ward *s = gp_gamut_samples_const(g);
    size_t n = gp_gamut_sample_count(g);
    for (size_t k = 0; k < n; k++)
        for (int ch = 0; ch < 3; ch++) {
            const double v[3] = {s[k].rho_d[ch], s[k].rho_s[ch], s[k].alpha[ch]};
            for (int q = 0; q < 3; q++) {
                int i = q * 3 + ch;
                lo[i] = v[q] < lo[i] ? v[q] : lo[i];
                hi[i] = v[q] > hi[i] ? v[q] : hi[i];
            }
        }
    const gp_gamut_levels *lv = gp_gamut_get_levels(g);
    if (a->json) {
        printf("{\"path\": ");
        cli_json_string(stdout, a->input);
        printf(", \"samples\": %zu, \"levels\": {", n);
        for (int c = 0; c < 4; c++) {
            printf("%s\"%c\": [", c ? ", " : "", inks[c]);
            for (int i = 0; i < lv->count[c]; i++)
                printf("%s%.9g", i ? ", " : "", (double)lv->value[c][i]);
            printf("]");
        }
        printf("}, \"range\": {");
        for (int i = 0; i < 9; i++)
            printf("%s\"%s\": [%.9g, %.9g]", i ? ", " : "", params[i], lo[i], hi[i]);
        printf("}}\n");
    } else {
        printf("%s: %zu samples, %d x %d x %d x %d levels (r x g x b x w)\n", a->input, n,
               lv->count[0], lv->count[1], lv->count[2], lv->count[3]);
        for (int c = 0; c < 4; c++) {
            printf("  %c levels:", inks[c]);
            for (int i = 0; i < lv->count[c]; i++)
                printf(" %g", (double)lv->value[c][i]);
            printf("\n");
        }
        printf("  %-8s %12s %12s\n", "param", "min", "max");
        for (int i = 0; i < 9; i++)
            printf("  %-8s %12.6g %12.6g\n", params[i], lo[i], hi[i]);
    }
    gp_gamut_destroy(g);
    if (fflush(stdout) != 0)
        return cli_error(CLI_IO, "cannot write to standard output: %s", strerror(errno));
    return CLI_OK;
}

/* What plot and appearance show: the gamut, the options' viewing and its appearance table. */
typedef struct gamut_look {
    gp_gamut *gamut;
    gp_viewing *viewing;
    gp_appearance *appearance;
} gamut_look;

/* Loads the gamut and computes its appearance under the options' viewing; whatever was made is
 * in `look` for look_free, on failure too. */
static gp_status
look_load(gp_ctx *ctx, const gamut_args *a, gamut_look *look)
{
    memset(look, 0, sizeof *look);
    gp_status st = gp_gamut_load(ctx, a->input, &look->gamut);
    if (st == GP_OK)
        st = gp_viewing_create(ctx, &a->viewing, &look->viewing);
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, look->gamut, look->viewing, &look->appearance);
    return st;
}

static void
look_free(gamut_look *look)
{
    gp_appearance_destroy(look->appearance);
    gp_viewing_destroy(look->viewing);
    gp_gamut_destroy(look->gamut);
}

static int
run_appearance(gp_ctx *ctx, const gamut_args *a)
{
    gamut_look look;
    gp_status st = look_load(ctx, a, &look);
    if (st == GP_OK)
        st = gp_appearance_save_csv(ctx, look.gamut, look.viewing, look.appearance, a->output);
    look_free(&look);
    return st == GP_OK ? CLI_OK : cli_fail(ctx, st);
}

/* The plot's row of an appearance value: 0 at the top (value 1). */
static double
plot_y(double v, bool linear, int height)
{
    double f;
    if (linear) {
        f = v;
    } else {
        /* four decades: 1e-4 at the bottom */
        f = v > 1e-4 ? 1 + log10(v) / 4 : 0;
    }
    f = f < 0 ? 0 : (f > 1 ? 1 : f);
    return (1 - f) * (height - 1);
}

static int
run_plot(gp_ctx *ctx, const gamut_args *a)
{
    gamut_look look;
    gp_status st = look_load(ctx, a, &look);
    const gp_appearance *app = look.appearance;
    const int W = a->width, H = a->height;
    uint32_t *hist = NULL;
    gp_image *img = NULL;
    if (st == GP_OK) {
        hist = calloc((size_t)W * (size_t)H, 3 * sizeof *hist);
        if (!hist)
            st = GP_ERR_NOMEM; /* a failure of the command's own, below */
    }
    if (st == GP_OK) {
        const float *A = gp_appearance_table(app);
        const int T = gp_appearance_frames(app);
        const long n = (long)gp_appearance_samples(app);
        /* Each sample's curve per channel, column by column, with the vertical run between
         * neighbouring columns filled so that steep curves stay connected. */
#pragma omp parallel for schedule(static) num_threads(a->common.threads > 0 ? a->common.threads : 2)
        for (int ch = 0; ch < 3; ch++)
            for (long k = 0; k < n; k++) {
                const float *row = A + (size_t)k * (size_t)T * 3;
                /* the curve is drawn straight between the frames' points on the plot's axis */
                double py[GP_MAX_FRAMES];
                for (int t = 0; t < T; t++)
                    py[t] = plot_y(row[(size_t)t * 3 + (size_t)ch], a->linear, H);
                int prev = -1;
                for (int x = 0; x < W; x++) {
                    double ft = T > 1 ? (double)x * (T - 1) / (W - 1) : 0;
                    int t0 = (int)ft;
                    if (t0 > T - 2)
                        t0 = T > 1 ? T - 2 : 0;
                    double f = T > 1 ? ft - t0 : 0;
                    double yf = T > 1 ? py[t0] + (py[t0 + 1] - py[t0]) * f : py[0];
                    int y = (int)(yf + 0.5);
                    int lo = prev < 0 ? y : (prev < y ? prev + 1 : y);
                    int hi = prev < 0 ? y : (prev > y ? prev - 1 : y);
                    if (lo > hi) {
                        int tmp = lo;
                        lo = hi;
                        hi = tmp;
                    }
                    /* column-major per channel: the vertical runs are contiguous */
                    uint32_t *col = hist + ((size_t)ch * (size_t)W + (size_t)x) * (size_t)H;
                    for (int yy = lo; yy <= hi; yy++)
                        col[yy]++;
                    prev = y;
                }
            }
        st = gp_image_create(ctx, W, H, &img);
    }
    if (st == GP_OK) {
        uint32_t top = 1;
        for (size_t i = 0; i < (size_t)W * (size_t)H * 3; i++)
            top = hist[i] > top ? hist[i] : top;
        float *px = gp_image_pixels(img);
        /* log density, so a single curve still shows beside where thousands overlap; the
         * values are display values, so undo the sRGB curve the writer applies */
        for (int ch = 0; ch < 3; ch++)
            for (int x = 0; x < W; x++)
                for (int y = 0; y < H; y++) {
                    uint32_t c = hist[((size_t)ch * (size_t)W + (size_t)x) * (size_t)H + (size_t)y];
                    double d = c ? 0.15 + 0.85 * log1p(c) / log1p(top) : 0;
                    px[((size_t)y * (size_t)W + (size_t)x) * 3 + (size_t)ch] =
                        gp_srgb_decode((float)d);
                }
        /* faint grid lines: every frame boundary of 5 and each decade */
        for (int x = 0; x < W; x++)
            for (int dec = 1; dec < 4 && !a->linear; dec++) {
                int y = (int)lround(dec * (H - 1) / 4.0);
                float *p = px + ((size_t)y * (size_t)W + (size_t)x) * 3;
                for (int c = 0; c < 3; c++)
                    p[c] = p[c] > 0.02f ? p[c] : 0.02f;
            }
        st = gp_image_write(ctx, img, a->output, NULL);
    }
    gp_image_destroy(img);
    bool no_plot = st == GP_ERR_NOMEM && !hist;
    free(hist);
    look_free(&look);
    if (no_plot)
        return cli_error(CLI_IO, "%s: out of memory for a %dx%d plot", a->output, W, H);
    return st == GP_OK ? CLI_OK : cli_fail(ctx, st);
}

int
cmd_gamut(int argc, char **argv)
{
    if (argc < 2) {
        cli_help_print(&help, stderr);
        return CLI_USAGE;
    }
    const char *sub = argv[1];
    if (strcmp(sub, "--help") == 0 || strcmp(sub, "-h") == 0 || strcmp(sub, "help") == 0) {
        cli_help_print(&help, stdout);
        return CLI_OK;
    }
    int (*run)(gp_ctx *, const gamut_args *) = NULL;
    if (strcmp(sub, "virtual") == 0)
        run = run_virtual;
    else if (strcmp(sub, "info") == 0)
        run = run_info;
    else if (strcmp(sub, "plot") == 0)
        run = run_plot;
    else if (strcmp(sub, "appearance") == 0)
        run = run_appearance;
    else
        return cli_usage_error(CMD, "unknown subcommand '%s' (virtual, info, plot, appearance)",
                               sub);
    gamut_args a;
    int code = parse_args(sub, argc, argv, &a);
    if (code >= 0)
        return code;
    gp_ctx *ctx = cli_ctx_create(&a.common);
    if (!ctx)
        return CLI_IO;
    gp_ctx_set_subject(ctx, a.input ? a.input : a.output);
    code = cli_finish(ctx, run(ctx, &a));
    gp_ctx_destroy(ctx);
    return code;
}
