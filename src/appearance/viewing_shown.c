/* SPDX-License-Identifier: MIT */
/*
 * Frames where a print shows them (docs/seen.md, "Sampled where it shows them"). The print is
 * seen as a continuous sweep: between its frames the viewer sees every angle too. Measured
 * densely, the sweep of the default print covers its schedule where its frames do not: a frame
 * can sit where the sweep stalls, and the sweep can reach beyond the last frame. So the frames
 * can be moved, the ink map unchanged, to where the sweep shows each frame's own exposure.
 */
#include "internal.h"

#include <math.h>

/* The sweep: SWEEP_STEP_DEG apart, from SWEEP_BEFORE_DEG before the first frame's half angle to
 * SWEEP_AFTER_DEG after the last (bench/RESULTS.md, 2026-12-24: at 1/4 degree interior's frames
 * landed off their exposures where its sweep is steep; 1 degree before and 3 after cover where
 * the eight photographs of the test data show their schedules, 3.5 to 8.2 degrees). */
#define SWEEP_STEP_DEG 0.125
#define SWEEP_BEFORE_DEG 1.0
#define SWEEP_AFTER_DEG 3.0
/* A half angle's bound (a viewing's are within (-90, 90)). */
#define SWEEP_LIMIT_DEG 89.0
/* Consecutive moved frames at least this far apart (a listed viewing must rise strictly). */
#define MOVED_MIN_STEP_DEG 1e-3

/* `config` made a listed viewing of `frames` frames at its half_angles_deg, as written. */
static void
list_frames(gp_viewing_config *config, int frames)
{
    config->frames = frames;
    config->half_angle_min_auto = 0;
    config->half_angles_auto = 0;
    config->half_angles_listed = 1;
    config->half_angle_min_deg = config->half_angles_deg[0];
    config->half_angle_max_deg = config->half_angles_deg[frames - 1];
}

gp_status
gp_viewing_sweep_config(gp_ctx *ctx, const gp_viewing *viewing, const double *exposures,
                        gp_viewing_config *swept, double *swept_exposures)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!viewing || !exposures || !swept || !swept_exposures)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_viewing_sweep_config: bad arguments");
    const int frames = gp_viewing_frames(viewing);
    double highest = exposures[0], lowest = exposures[0];
    for (int t = 1; t < frames; t++) {
        highest = exposures[t] > highest ? exposures[t] : highest;
        lowest = exposures[t] < lowest ? exposures[t] : lowest;
    }
    /* the swept exposures run the way the schedule does */
    const bool falling = exposures[0] >= exposures[frames - 1];
    const double first = falling ? highest : lowest, last = falling ? lowest : highest;
    double lo = gp_viewing_half_angle_deg(viewing, 0), hi = lo;
    for (int t = 1; t < frames; t++) {
        const double a = gp_viewing_half_angle_deg(viewing, t);
        lo = a < lo ? a : lo;
        hi = a > hi ? a : hi;
    }
    /* not through the mirror direction (0) from frames on one side of it, nor to the horizon */
    const double floor_deg = lo >= 0 ? 0 : -SWEEP_LIMIT_DEG;
    lo = lo - SWEEP_BEFORE_DEG > floor_deg ? lo - SWEEP_BEFORE_DEG : floor_deg;
    hi = hi + SWEEP_AFTER_DEG < SWEEP_LIMIT_DEG ? hi + SWEEP_AFTER_DEG : SWEEP_LIMIT_DEG;
    int steps = hi > lo ? (int)floor((hi - lo) / SWEEP_STEP_DEG + 1e-9) + 1 : 1;
    steps = steps > GP_MAX_FRAMES ? GP_MAX_FRAMES : steps;
    *swept = *gp_viewing_get_config(viewing);
    for (int k = 0; k < steps; k++) {
        swept->half_angles_deg[k] = lo + k * SWEEP_STEP_DEG;
        swept_exposures[k] = steps > 1 ? first + (last - first) * k / (steps - 1) : first;
    }
    list_frames(swept, steps);
    return GP_OK;
}

/* The next sample at or after k that shows an exposure (n when none does). */
static int
next_shown(const double *shown_ssim, int n, int k)
{
    while (k < n && !(shown_ssim[k] > 0))
        k++;
    return k;
}

gp_status
gp_viewing_where_shown(gp_ctx *ctx, const gp_viewing_config *swept, const double *shown,
                       const double *shown_ssim, const double *exposures, int frames,
                       gp_viewing_config *config)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!swept || !shown || !shown_ssim || !exposures || !config || frames < 1 ||
        frames > GP_MAX_FRAMES || !swept->half_angles_listed || swept->frames < 1 ||
        swept->frames > GP_MAX_FRAMES)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_viewing_where_shown: bad arguments");
    const int n = swept->frames;
    const double *at = swept->half_angles_deg;
    const int first = next_shown(shown_ssim, n, 0);
    if (first == n)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, NULL,
                        "the print shows no exposure at any half angle from %g to %g degrees",
                        at[0], at[n - 1]);
    /* in sign * exposure the schedule falls from the first frame to the last; the sweep is
     * followed up to where it shows its lowest (the first such sample) */
    const double sign = exposures[0] >= exposures[frames - 1] ? 1 : -1;
    int reach = first;
    for (int k = first; k < n; k = next_shown(shown_ssim, n, k + 1))
        if (sign * shown[k] < sign * shown[reach])
            reach = k;
    double prev = at[first];
    for (int t = 0; t < frames; t++) {
        const double e = sign * exposures[t];
        double theta = NAN;
        /* the first step of the sweep, from the previous frame on, that passes e */
        for (int k = first, k2; k < reach; k = k2) {
            k2 = next_shown(shown_ssim, n, k + 1);
            const double a = sign * shown[k], b = sign * shown[k2];
            if (at[k2] <= prev || !(a >= e && e >= b))
                continue;
            const double f = a > b ? (a - e) / (a - b) : 0;
            const double here = at[k] + f * (at[k2] - at[k]);
            theta = here > prev ? here : prev;
            break;
        }
        /* beyond the sweep's reach: at its brightest end or at its darkest */
        if (isnan(theta))
            theta = e > sign * shown[first] ? prev : at[reach];
        if (t > 0 && theta < prev + MOVED_MIN_STEP_DEG)
            theta = prev + MOVED_MIN_STEP_DEG;
        config->half_angles_deg[t] = theta;
        prev = theta;
    }
    list_frames(config, frames);
    return GP_OK;
}
