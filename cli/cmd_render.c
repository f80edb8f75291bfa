/* SPDX-License-Identifier: MIT */
/* glossprint render: the simulated print as images, a frame sequence, an animated WebP or a
 * contact sheet, alone or side by side with the target exposures. */
#include "cli.h"
#include "render_setup.h"
#include "viewing_opts.h"
#include "arg_loop.h"
#include "context.h"
#include "messages.h"
#include "numbers.h"
#include "options.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define CMD "render"
#define MAX_OUTPUTS 16
/* A strip of the streamed render holds about this many pixels (4 bytes of inks and 12 of RGB
 * each): large enough for every thread to have rows, small beside any print. */
#define STRIP_PIXELS (1 << 20)

static const char usage_text[] =
    "usage: glossprint render INKS.tif -o OUT [-o OUT ...] [options]\n"
    "\n"
    "Simulates the print of an ink map: every pixel's appearance is the blend of the gamut\n"
    "samples around its ink (the ink really printed), under the print's viewing or any other.\n"
    "Each frame is shown as the viewing's normalization says (docs/seen.md): by default as a\n"
    "viewer adapted to the print's white sees it, brighter inks clipping as glare; under\n"
    "--normalize global with one fixed exposure, as in the paper's photographs.\n"
    "--auto-exposure exposes each frame by itself. The print's report JSON (INKS.json beside\n"
    "the ink map, from glossprint print) gives the viewing, the gamut and the exposures;\n"
    "options override them.\n"
    "\n"
    "OUT by its extension (repeat -o for several):\n"
    "  .png .tif         one frame, sRGB\n"
    "  .exr .hdr .pfm    one frame, linear: the normalized appearance itself\n"
    "  .webp             every frame, an animated WebP that sweeps forth and back\n"
    "  NAME%03d.png      a printf pattern (%d with optional width): every frame, numbered by\n"
    "                    frame, in the pattern's format\n"
    "\n"
    "options:\n"
    "  -o, --output OUT        an output, as above (at least one, or --contact-sheet)\n"
    "  --frame T               render only frame T of the viewing (one-frame outputs: default 0);\n"
    "                          alone in image files, it is rendered in strips (little memory)\n"
    "  --half-angle DEG        render only this half angle, any angle, on the print's scale\n"
    "  --contact-sheet FILE    every frame in a grid, labelled with its half angle (PNG, sRGB)\n"
    "  --columns N             the contact sheet's columns (default: about square)\n"
    "  --tile-width W          the contact sheet's tile width in pixels (default 192)\n"
    "  --side-by-side IN       each frame shows IN at the frame's target exposure, the print,\n"
    "                          and their difference in false colour with a scale bar\n"
    "  --diff-max X            the difference at the top of the scale (default 0.25)\n"
    "  --exposures FILE.json   the targets' exposures (default: the report JSON's; without\n"
    "                          one, the initial schedule)\n"
    "  --resize                scale IN to the ink map's size when they differ\n"
    "  --auto-exposure         expose every frame by itself (PNG, TIFF, WebP, contact sheet)\n"
    "  --fps N                 the WebP's frames per second (default 10)\n"
    "  --quality Q             the WebP's lossy quality, 0 to 100 (default 90)\n"
    "  --lossless              a lossless WebP\n"
    "  --json FILE             the print's report JSON (default: INKS.json, if it exists)\n"
    "  --gamut FILE.csv        a measured gamut (default: the report's, or the virtual press)\n"
    "  --quiet, --threads N    no notes; threads for parallel work\n"
    "viewing options (over the report's):\n";

typedef enum out_kind { OUT_IMAGE, OUT_SEQUENCE, OUT_WEBP } out_kind;

typedef struct render_args {
    cli_common common;
    cli_setup_args setup;
    const char *outputs[MAX_OUTPUTS];
    int noutputs;
    const char *contact;
    long frame;        /* -1: all */
    double half_angle; /* NAN: none */
    bool has_half_angle;
    long columns, tile_width, fps;
    double quality, diff_max;
    bool lossless, auto_exposure;
} render_args;

static const cli_help help = {usage_text, true};

/* A frame-sequence pattern has exactly one %d, with an optional zero flag and width. */
static bool
is_pattern(const char *path)
{
    return strchr(path, '%') != NULL;
}

static bool
valid_pattern(const char *path)
{
    int conversions = 0;
    for (const char *p = path; *p; p++) {
        if (*p != '%')
            continue;
        p++;
        while (*p >= '0' && *p <= '9')
            p++;
        if (*p != 'd')
            return false;
        conversions++;
    }
    return conversions == 1;
}

static out_kind
kind_of(const char *path)
{
    if (is_pattern(path))
        return OUT_SEQUENCE;
    const char *dot = strrchr(path, '.');
    if (dot && strcasecmp(dot, ".webp") == 0)
        return OUT_WEBP;
    return OUT_IMAGE;
}

static bool
linear_format(gp_format f)
{
    return f == GP_FORMAT_OPENEXR || f == GP_FORMAT_RGBE || f == GP_FORMAT_PFM;
}

/* render's own options (cli_args.own), then what every command shares. */
static int
own_option(void *args, int argc, char **argv, int *i)
{
    render_args *a = args;
    const char *arg = argv[*i], *val = *i + 1 < argc ? argv[*i + 1] : NULL;
    if (strcmp(arg, "-o") == 0 || strcmp(arg, "--output") == 0) {
        const char *out;
        int rc = cli_option_value(CMD, argc, argv, i, "a file", &out);
        if (rc >= 0)
            return rc;
        if (a->noutputs == MAX_OUTPUTS)
            return cli_usage_error(CMD, "at most %d outputs", MAX_OUTPUTS);
        a->outputs[a->noutputs++] = out;
        return -1;
    } else if (strcmp(arg, "--contact-sheet") == 0 || strcmp(arg, "--side-by-side") == 0) {
        const char **slot = arg[2] == 'c' ? &a->contact : &a->setup.hdr;
        return cli_option_value(CMD, argc, argv, i, "a file", slot);
    } else if (strcmp(arg, "--frame") == 0) {
        if (!cli_parse_int(val, 0, 255, &a->frame))
            return cli_usage_error(CMD, "--frame needs a frame number from 0 to 255");
    } else if (strcmp(arg, "--half-angle") == 0) {
        if (!cli_parse_double(val, -89.999, 89.999, &a->half_angle))
            return cli_usage_error(CMD, "--half-angle needs degrees in (-90, 90)");
        a->has_half_angle = true;
    } else if (strcmp(arg, "--columns") == 0 || strcmp(arg, "--tile-width") == 0 ||
               strcmp(arg, "--fps") == 0) {
        long *slot = arg[2] == 'c' ? &a->columns : (arg[2] == 't' ? &a->tile_width : &a->fps);
        long hi = arg[2] == 'c' ? 256 : (arg[2] == 't' ? 16384 : 1000);
        if (!cli_parse_int(val, 1, hi, slot))
            return cli_usage_error(CMD, "%s needs a number from 1 to %ld", arg, hi);
    } else if (strcmp(arg, "--quality") == 0) {
        if (!cli_parse_double(val, 0, 100, &a->quality))
            return cli_usage_error(CMD, "--quality needs a number from 0 to 100");
    } else if (strcmp(arg, "--diff-max") == 0) {
        if (!cli_parse_double(val, 1e-6, 1e6, &a->diff_max))
            return cli_usage_error(CMD, "--diff-max needs a number > 0");
    } else if (strcmp(arg, "--lossless") == 0) {
        a->lossless = true;
        return -1;
    } else if (strcmp(arg, "--auto-exposure") == 0) {
        a->auto_exposure = true;
        return -1;
    } else {
        return cli_shared_arg(CMD, argc, argv, i, &a->common, &help, &a->setup.inkmap, 1);
    }
    (*i)++; /* past the value */
    return -1;
}

/* Parses the command line into a fresh `a`; returns -1 to go on, else an exit code. */
static int
parse_args(int argc, char **argv, render_args *a)
{
    memset(a, 0, sizeof *a);
    a->frame = -1;
    a->quality = 90;
    a->diff_max = 0.25;
    const cli_args spec = {.cmd = CMD, .setup = &a->setup, .own = own_option, .own_args = a};
    int rc = cli_parse_args(&spec, argc, argv, 1);
    if (rc >= 0)
        return rc;
    if (a->noutputs == 0 && !a->contact)
        return cli_usage_error(CMD, "needs an output (-o OUT or --contact-sheet FILE)");
    if (a->frame >= 0 && a->has_half_angle)
        return cli_usage_error(CMD, "--frame and --half-angle exclude each other");
    for (int k = 0; k <= a->noutputs; k++) {
        const char *out = k < a->noutputs ? a->outputs[k] : a->contact;
        if (!out)
            continue;
        if (k < a->noutputs && kind_of(out) == OUT_SEQUENCE && !valid_pattern(out))
            return cli_usage_error(
                CMD, "'%s': a frame pattern needs exactly one %%d (e.g. f%%03d.png)", out);
        if (k < a->noutputs && kind_of(out) != OUT_WEBP) {
            char probe[4200];
            snprintf(probe, sizeof probe, "%s", out);
            if (gp_format_from_path(probe) == GP_FORMAT_UNKNOWN)
                return cli_usage_error(CMD,
                                       "cannot tell the format of '%s' (use .png, .tif, .exr, "
                                       ".hdr, .pfm or .webp)",
                                       out);
        }
        if (k == a->noutputs && gp_format_from_path(out) != GP_FORMAT_PNG)
            return cli_usage_error(CMD, "the contact sheet '%s' must be a .png", out);
        if (cli_setup_overwritten(&a->setup, out))
            return cli_usage_error(CMD, "the output '%s' would overwrite an input", out);
    }
    return -1;
}

/* The frames to show: the print's (possibly one), or one at any half angle. */
typedef struct frames {
    int count;
    int index[256];       /* the viewing's frame number of each, for names */
    double half[256];     /* its half angle */
    gp_image *print[256]; /* the simulated print, linear */
    gp_image *shown[256]; /* what the outputs show: the print or the composition */
    double stops[256];    /* the exposure of `shown` in the display outputs */
} frames;

static gp_status
render_frames(gp_ctx *ctx, const render_args *a, const cli_setup *s, frames *f)
{
    const int T = gp_viewing_frames(s->viewing);
    gp_status st = GP_OK;
    if (a->has_half_angle) {
        /* A one-frame viewing at that half angle, on the print's scale (gp_render_gain). */
        gp_viewing_config one = s->viewing_config;
        one.frames = 1;
        one.half_angle_min_deg = one.half_angle_max_deg = a->half_angle;
        one.half_angles_listed = 0;
        gp_viewing *vw = NULL;
        gp_appearance *ap = NULL;
        st = gp_viewing_create(ctx, &one, &vw);
        if (st == GP_OK)
            st = gp_appearance_compute(ctx, s->gamut, vw, &ap);
        if (st == GP_OK)
            st = gp_render_frame(ctx, s->gamut, ap, s->inkmap, 0,
                                 gp_render_gain(ap, 0, s->appearance, one.normalize), &f->print[0]);
        gp_appearance_destroy(ap);
        gp_viewing_destroy(vw);
        f->count = 1;
        f->index[0] = 0;
        f->half[0] = a->half_angle;
    } else if (a->frame >= 0) {
        f->count = 1;
        f->index[0] = (int)a->frame;
        f->half[0] = gp_viewing_half_angle_deg(s->viewing, (int)a->frame);
        st = gp_render_frame(ctx, s->gamut, s->appearance, s->inkmap, (int)a->frame, 1.0,
                             &f->print[0]);
    } else {
        f->count = T;
        for (int t = 0; t < T; t++) {
            f->index[t] = t;
            f->half[t] = gp_viewing_half_angle_deg(s->viewing, t);
        }
        st = gp_render_frames(ctx, s->gamut, s->appearance, s->inkmap, NULL, f->print);
    }
    for (int i = 0; st == GP_OK && i < f->count; i++) {
        double stops = a->auto_exposure ? gp_render_auto_exposure(f->print[i]) : 0;
        if (!s->hdr) {
            f->stops[i] = stops;
            continue;
        }
        gp_image *target = NULL;
        st = gp_render_target(ctx, s->hdr, s->key, cli_setup_exposure_at(s, f->half[i]), &target);
        if (st == GP_OK) {
            gp_compose_options o = GP_COMPOSE_INIT;
            o.diff_max = a->diff_max;
            o.print_stops = stops;
            st = gp_render_compose(ctx, target, f->print[i], &o, &f->shown[i]);
        }
        gp_image_destroy(target);
        f->stops[i] = 0;
    }
    return st;
}

/* Whether the one frame asked for is rendered strip by strip, with the memory of a few strips
 * whatever the print's size: one frame (--frame or --half-angle) shown alone in image files.
 * The composition, the animation, the contact sheet and --auto-exposure (the whole frame's
 * histogram comes before the first row can be written) keep whole images. */
static bool
streams(const render_args *a)
{
    if ((a->frame < 0 && !a->has_half_angle) || a->setup.hdr || a->contact || a->auto_exposure)
        return false;
    for (int k = 0; k < a->noutputs; k++)
        if (kind_of(a->outputs[k]) == OUT_WEBP)
            return false;
    return true;
}

/* Reads the ink map, renders frame t with `gain` and writes every output, a strip at a time. */
static gp_status
stream_strips(gp_ctx *ctx, const render_args *a, const cli_setup *s, const gp_appearance *ap, int t,
              double gain, int index)
{
    const int32_t w = s->width, h = s->height;
    int32_t strip = STRIP_PIXELS / w < 1 ? 1 : STRIP_PIXELS / w;
    strip = strip > h ? h : strip;
    /* The strip buffers, from the library so that a failure is reported like any other. */
    gp_inkmap *inks = NULL;
    gp_image *rgb = NULL;
    gp_image_writer *writers[MAX_OUTPUTS] = {NULL};
    gp_status st = gp_inkmap_create(ctx, w, strip, &inks);
    if (st == GP_OK)
        st = gp_image_create(ctx, w, strip, &rgb);
    for (int k = 0; st == GP_OK && k < a->noutputs; k++) {
        char path[4200];
        /* A pattern was checked to hold exactly one %d. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
        snprintf(path, sizeof path, a->outputs[k], index);
#pragma GCC diagnostic pop
        gp_write_options wo = GP_WRITE_OPTIONS_INIT;
        st =
            gp_image_writer_open(ctx, kind_of(a->outputs[k]) == OUT_SEQUENCE ? path : a->outputs[k],
                                 w, h, &wo, &writers[k]);
    }
    for (int32_t y0 = 0; st == GP_OK && y0 < h; y0 += strip) {
        int32_t rows = h - y0 < strip ? h - y0 : strip;
        st = gp_inkmap_reader_read(s->reader, y0, rows, gp_inkmap_data(inks));
        if (st == GP_OK)
            st = gp_render_frame_rows(ctx, s->gamut, ap, w, rows, gp_inkmap_data(inks), t, gain,
                                      gp_image_pixels(rgb));
        for (int k = 0; st == GP_OK && k < a->noutputs; k++)
            st = gp_image_writer_write(writers[k], rows, gp_image_pixels(rgb));
    }
    /* All or none: after a failure the others are removed as well. */
    for (int k = 0; k < a->noutputs; k++) {
        gp_status closed = gp_image_writer_close(writers[k], st == GP_OK);
        if (st == GP_OK)
            st = closed;
    }
    gp_inkmap_destroy(inks);
    gp_image_destroy(rgb);
    return st;
}

/* The one frame, streamed: frame --frame of the viewing, or --half-angle on the print's scale. */
static gp_status
render_streamed(gp_ctx *ctx, const render_args *a, const cli_setup *s)
{
    if (!a->has_half_angle)
        return stream_strips(ctx, a, s, s->appearance, (int)a->frame, 1.0, (int)a->frame);
    gp_viewing_config one = s->viewing_config;
    one.frames = 1;
    one.half_angle_min_deg = one.half_angle_max_deg = a->half_angle;
    one.half_angles_listed = 0;
    gp_viewing *vw = NULL;
    gp_appearance *ap = NULL;
    gp_status st = gp_viewing_create(ctx, &one, &vw);
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, s->gamut, vw, &ap);
    if (st == GP_OK)
        st =
            stream_strips(ctx, a, s, ap, 0, gp_render_gain(ap, 0, s->appearance, one.normalize), 0);
    gp_appearance_destroy(ap);
    gp_viewing_destroy(vw);
    return st;
}

static const gp_image *
shown(const frames *f, int i)
{
    return f->shown[i] ? f->shown[i] : f->print[i];
}

static gp_status
write_outputs(gp_ctx *ctx, const render_args *a, const frames *f)
{
    const gp_image *list[256];
    for (int i = 0; i < f->count; i++)
        list[i] = shown(f, i);
    gp_status st = GP_OK;
    for (int k = 0; st == GP_OK && k < a->noutputs; k++) {
        const char *out = a->outputs[k];
        gp_write_options wo = GP_WRITE_OPTIONS_INIT;
        switch (kind_of(out)) {
        case OUT_IMAGE:
            wo.exposure_stops = linear_format(gp_format_from_path(out)) ? 0 : f->stops[0];
            st = gp_image_write(ctx, list[0], out, &wo);
            break;
        case OUT_SEQUENCE:
            for (int i = 0; st == GP_OK && i < f->count; i++) {
                char path[4200];
                /* The pattern was checked to hold exactly one %d. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
                snprintf(path, sizeof path, out, f->index[i]);
#pragma GCC diagnostic pop
                wo.exposure_stops = linear_format(gp_format_from_path(path)) ? 0 : f->stops[i];
                st = gp_image_write(ctx, list[i], path, &wo);
            }
            break;
        case OUT_WEBP: {
            gp_animation_options ao = GP_ANIMATION_INIT;
            ao.frame_ms = (int)(1000 / (a->fps ? a->fps : 10));
            ao.lossless = a->lossless;
            ao.quality = (float)a->quality;
            ao.exposure_stops = f->stops;
            st = gp_animation_write(ctx, list, f->count, out, &ao);
            break;
        }
        }
    }
    if (st == GP_OK && a->contact) {
        gp_image *sheet = NULL;
        st = gp_render_contact_sheet(ctx, list, f->count, f->half, f->stops, (int)a->columns,
                                     (int32_t)a->tile_width, &sheet);
        if (st == GP_OK)
            st = gp_image_write(ctx, sheet, a->contact, NULL);
        gp_image_destroy(sheet);
    }
    return st;
}

int
cmd_render(int argc, char **argv)
{
    render_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    a.setup.stream_inkmap = streams(&a);
    cli_setup s;
    gp_ctx *ctx = cli_setup_open(CMD, &a.common, &a.setup, argc, argv, false, &s, &rc);
    if (!ctx)
        return rc;
    const int T = gp_viewing_frames(s.viewing);
    frames *f = calloc(1, sizeof *f);
    if (!f) {
        rc = cli_error(CLI_IO, "out of memory");
    } else if (a.frame >= T) {
        rc = cli_usage_error(CMD, "--frame %ld: the viewing has frames 0 to %d", a.frame, T - 1);
    } else {
        if (s.hdr && !s.have_exposures && !a.common.quiet)
            fprintf(stderr, "glossprint: note: no exposures given: the targets use the initial "
                            "schedule\n");
        gp_status st;
        if (a.setup.stream_inkmap) {
            st = render_streamed(ctx, &a, &s);
        } else {
            st = render_frames(ctx, &a, &s, f);
            if (st == GP_OK)
                st = write_outputs(ctx, &a, f);
        }
        if (st != GP_OK)
            rc = cli_error(cli_exit_code(st), "%s", gp_ctx_last_error(ctx));
    }
    if (f)
        for (int i = 0; i < f->count; i++) {
            gp_image_destroy(f->print[i]);
            gp_image_destroy(f->shown[i]);
        }
    free(f);
    rc = cli_finish(ctx, rc);
    cli_setup_free(&s);
    gp_ctx_destroy(ctx);
    return rc;
}
