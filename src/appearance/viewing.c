/* SPDX-License-Identifier: MIT */
/*
 * Viewing conditions (Dong 2012, Sec. 3.2): the two scenarios, the frames' geometry, the
 * lighting, and the checks that name the setting and the frame that make no sense.
 */
#include "internal.h"
#include "appearance/probe.h"
#include "appearance/viewing.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

struct gp_viewing {
    gp_ctx *ctx;
    gp_viewing_config config; /* probe_path points at probe_path below */
    char *probe_path;
    gp__probe *probe;
    int frames;
    double half_deg[GP_MAX_FRAMES];
    double light_deg[GP_MAX_FRAMES]; /* in the print's frame */
    double view_deg[GP_MAX_FRAMES];
    double tilt_deg[GP_MAX_FRAMES]; /* how far the print has turned toward the viewer */
};

static bool
finite_nonneg3(const double v[3])
{
    for (int i = 0; i < 3; i++)
        if (!isfinite(v[i]) || v[i] < 0)
            return false;
    return true;
}

/* Checks everything but the frames' geometry. */
static gp_status
check_config(gp_ctx *ctx, const gp_viewing_config *c)
{
    const char *who = "viewing";
    for (int t = 0; c->half_angles_listed && t < c->frames && t < GP_MAX_FRAMES; t++)
        if (!isfinite(c->half_angles_deg[t]) || fabs(c->half_angles_deg[t]) >= 90 ||
            (t > 0 && !(c->half_angles_deg[t] > c->half_angles_deg[t - 1])))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, who,
                            "half_angles_deg[%d] = %g: the listed half angles must be finite, "
                            "within (-90, 90) and strictly rising",
                            t, c->half_angles_deg[t]);
    if (c->scenario != GP_SCENARIO_LIGHT && c->scenario != GP_SCENARIO_TILT)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who, "scenario %d is neither light nor tilt",
                        (int)c->scenario);
    if (c->frames < 1 || c->frames > GP_MAX_FRAMES)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who, "frames is %d (must be 1 to %d)", c->frames,
                        GP_MAX_FRAMES);
    if (!isfinite(c->half_angle_min_deg) || !isfinite(c->half_angle_max_deg) ||
        fabs(c->half_angle_min_deg) >= 90 || fabs(c->half_angle_max_deg) >= 90)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who,
                        "half_angle_min_deg %g and half_angle_max_deg %g must be finite and "
                        "within (-90, 90)",
                        c->half_angle_min_deg, c->half_angle_max_deg);
    if (c->frames > 1 && !(c->half_angle_max_deg > c->half_angle_min_deg))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who,
                        "half_angle_max_deg %g is not above half_angle_min_deg %g (with %d "
                        "frames)",
                        c->half_angle_max_deg, c->half_angle_min_deg, c->frames);
    if (c->scenario == GP_SCENARIO_LIGHT &&
        (!isfinite(c->view_angle_deg) || fabs(c->view_angle_deg) >= 90))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who,
                        "view_angle_deg %g puts the viewer at or below the horizon (must be "
                        "within (-90, 90))",
                        c->view_angle_deg);
    if (c->scenario == GP_SCENARIO_TILT &&
        (!isfinite(c->separation_deg) || c->separation_deg < 0 || c->separation_deg >= 180))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who, "separation_deg %g must be in [0, 180)",
                        c->separation_deg);
    if (!finite_nonneg3(c->light_rgb))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who,
                        "light_rgb (%g, %g, %g) must be finite and >= 0", c->light_rgb[0],
                        c->light_rgb[1], c->light_rgb[2]);
    if (!isfinite(c->ambient_ratio) || c->ambient_ratio < 0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who, "ambient_ratio %g must be finite and >= 0",
                        c->ambient_ratio);
    if (!finite_nonneg3(c->ambient_rgb))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who,
                        "ambient_rgb (%g, %g, %g) must be finite and >= 0", c->ambient_rgb[0],
                        c->ambient_rgb[1], c->ambient_rgb[2]);
    if (!isfinite(c->probe_rotate_deg))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who, "probe_rotate_deg must be finite");
    if (!gp_normalize_name(c->normalize))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who,
                        "normalize %d is none of global, frame and white", (int)c->normalize);
    double light = c->light_rgb[0] + c->light_rgb[1] + c->light_rgb[2];
    double ambient = c->ambient_ratio * (c->ambient_rgb[0] + c->ambient_rgb[1] + c->ambient_rgb[2]);
    if (!(light > 0) && !(ambient > 0))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, who,
                        "light_rgb and ambient_ratio * ambient_rgb are all 0: nothing lights the "
                        "print");
    return GP_OK;
}

/* Frame t's half angle as a config gives it: listed, or evenly spaced from min to max. */
static double
config_half_angle(const gp_viewing_config *c, int t)
{
    if (c->half_angles_listed)
        return c->half_angles_deg[t];
    return c->frames == 1
               ? c->half_angle_min_deg
               : c->half_angle_min_deg +
                     (c->half_angle_max_deg - c->half_angle_min_deg) * t / (c->frames - 1);
}

/* The frames' geometry (docs/design.md, "The model": viewing), with a check of each frame. */
static gp_status
set_frames(gp_ctx *ctx, gp_viewing *vw)
{
    const gp_viewing_config *c = &vw->config;
    vw->frames = c->frames;
    for (int t = 0; t < c->frames; t++) {
        double th = config_half_angle(c, t);
        double l, v, tilt;
        if (c->scenario == GP_SCENARIO_LIGHT) {
            v = c->view_angle_deg;
            l = 2 * th - v;
            tilt = 0;
        } else {
            v = c->separation_deg / 2 - th;
            l = -(c->separation_deg / 2 + th);
            tilt = th;
        }
        vw->half_deg[t] = th;
        vw->light_deg[t] = l;
        vw->view_deg[t] = v;
        vw->tilt_deg[t] = tilt;
        if (fabs(l) >= 90)
            return gp__fail(
                ctx, GP_ERR_INVALID_ARG, "viewing",
                "frame %d (half angle %g degrees): the light is at %g degrees from "
                "the normal, at or below the horizon (%s %g, half_angle_%s_deg %g)",
                t, th, l, c->scenario == GP_SCENARIO_LIGHT ? "view_angle_deg" : "separation_deg",
                c->scenario == GP_SCENARIO_LIGHT ? c->view_angle_deg : c->separation_deg,
                th >= 0 ? "max" : "min", th >= 0 ? c->half_angle_max_deg : c->half_angle_min_deg);
        if (fabs(v) >= 90)
            return gp__fail(ctx, GP_ERR_INVALID_ARG, "viewing",
                            "frame %d (half angle %g degrees): the view is at %g degrees from "
                            "the normal, at or below the horizon (separation_deg %g, "
                            "half_angle_%s_deg %g)",
                            t, th, v, c->separation_deg, th >= 0 ? "max" : "min",
                            th >= 0 ? c->half_angle_max_deg : c->half_angle_min_deg);
    }
    return GP_OK;
}

gp_status
gp_viewing_create(gp_ctx *ctx, const gp_viewing_config *config, gp_viewing **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !config || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_viewing_create: bad arguments")
                   : GP_ERR_INVALID_ARG;
    gp_viewing_config full = GP_VIEWING_INIT;
    if (!gp__options_prefix(&full, config, sizeof full))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, "viewing",
                        "gp_viewing_config.size is %zu, expected up to %zu (use GP_VIEWING_INIT)",
                        config->size, sizeof(gp_viewing_config));
    if (full.half_angles_listed && full.frames >= 1 && full.frames <= GP_MAX_FRAMES) {
        full.half_angle_min_deg = full.half_angles_deg[0];
        full.half_angle_max_deg = full.half_angles_deg[full.frames - 1];
    }
    config = &full;
    gp_status st = check_config(ctx, config);
    if (st != GP_OK)
        return st;
    gp_viewing *vw = gp__calloc_array(ctx, 1, sizeof *vw);
    if (!vw)
        return ctx->last_status;
    vw->ctx = ctx;
    vw->config = *config;
    vw->config.probe_path = NULL;
    st = set_frames(ctx, vw);
    if (st == GP_OK && config->probe_path) {
        vw->probe_path = gp__strdup(ctx, config->probe_path);
        if (!vw->probe_path)
            st = ctx->last_status;
        vw->config.probe_path = vw->probe_path;
        double scale[3];
        for (int c = 0; c < 3; c++)
            scale[c] = config->ambient_ratio * config->ambient_rgb[c];
        if (st == GP_OK)
            st = gp__probe_load(ctx, config->probe_path, config->probe_rotate_deg, scale,
                                &vw->probe);
    }
    if (st != GP_OK) {
        gp_viewing_destroy(vw);
        return st;
    }
    *out = vw;
    return GP_OK;
}

void
gp_viewing_destroy(gp_viewing *viewing)
{
    if (!viewing)
        return;
    gp_ctx *ctx = viewing->ctx;
    gp__probe_destroy(viewing->probe);
    gp__free(ctx, viewing->probe_path);
    gp__free(ctx, viewing);
}

const gp_viewing_config *
gp_viewing_get_config(const gp_viewing *viewing)
{
    return &viewing->config;
}

int
gp_viewing_frames(const gp_viewing *viewing)
{
    return viewing->frames;
}

double
gp_viewing_half_angle_deg(const gp_viewing *viewing, int t)
{
    if (t < 0 || t >= viewing->frames)
        return NAN;
    return viewing->half_deg[t];
}

void
gp_viewing_angles_deg(const gp_viewing *viewing, int t, double *theta_light, double *theta_view)
{
    bool ok = t >= 0 && t < viewing->frames;
    if (theta_light)
        *theta_light = ok ? viewing->light_deg[t] : NAN;
    if (theta_view)
        *theta_view = ok ? viewing->view_deg[t] : NAN;
}

const gp__probe *
gp__viewing_probe(const gp_viewing *viewing)
{
    return viewing->probe;
}

double
gp__viewing_tilt(const gp_viewing *viewing, int t)
{
    return viewing->tilt_deg[t] * PI / 180;
}

const char *
gp_normalize_name(gp_normalize normalize)
{
    switch (normalize) {
    case GP_NORMALIZE_GLOBAL:
        return "global";
    case GP_NORMALIZE_FRAME:
        return "frame";
    case GP_NORMALIZE_WHITE:
        return "white";
    }
    return NULL;
}

int
gp_normalize_parse(const char *name, gp_normalize *out)
{
    const gp_normalize all[] = {GP_NORMALIZE_GLOBAL, GP_NORMALIZE_FRAME, GP_NORMALIZE_WHITE};
    for (size_t i = 0; name && i < sizeof all / sizeof all[0]; i++)
        if (strcmp(name, gp_normalize_name(all[i])) == 0) {
            *out = all[i];
            return 1;
        }
    return 0;
}
