/* SPDX-License-Identifier: MIT */
/*
 * Fitting a viewing to a gamut: where the sweep can start and where its frames go. Near the
 * mirror direction the glossy surface of every ink reflects the light's highlight, brighter
 * than the white ink; the print first shows an image where its darkest ink falls well below its
 * white. Further out the metal's lobe fades and then the white ink's: past that every ink looks
 * the same relative to the white, and frames there would all show one picture. So the frames
 * are placed where the gamut's appearance changes, each an equal share of the change.
 */
#include "internal.h"

#include <math.h>
#include <string.h>

/* The half-angle steps searched (degrees) and the contrast (white / darkest) that counts: 7
 * puts the virtual press's first frame at 4.5 degrees. Measured over the eight photographs of
 * the test data (docs/seen.md): the frames that showed their own exposure numbered 93 from
 * 5.0 degrees (contrast 16), 117 from 4.75, 122 from 4.5, 103 from 4.25 and 103 from 4.0, where
 * the first frames were veiled (lowest SSIM 0.77 to 0.82 on three photographs). */
#define FIT_STEP_DEG 0.25
#define FIT_CONTRAST 7.0
/* The share of the gamut's change (from the first frame to half_angle_max_deg) by which the
 * press's change counts as done (press_changes_to_deg), the share by which the last frame is
 * placed (docs/seen.md: past it the print's frames stop following the schedule: courtyard's
 * showed one exposure from about 8.5 degrees on), and the display luminance below which a
 * sample counts as black. */
#define CHANGE_DONE 0.97
#define CHANGE_PLACED 0.6
#define CHANGE_FLOOR (1.0 / 256)
/* The colour inks' levels of the sub-gamut whose change is measured (every white level). */
#define CHANGE_LEVELS 4

/* The sub-gamut of `per` levels of every colour ink, evenly among the gamut's (its lowest and
 * highest among them: the most and no colour ink), at every white level, with their Ward
 * lobes. Two levels give the darkest candidates and the white. */
static gp_status
sub_gamut(gp_ctx *ctx, const gp_gamut *gamut, int per, gp_gamut **out)
{
    const gp_gamut_levels *lv = gp_gamut_get_levels(gamut);
    gp_gamut_levels sub = *lv;
    int pick[3][256];
    for (int c = 0; c < 3; c++) {
        sub.count[c] = per < lv->count[c] ? per : lv->count[c];
        for (int i = 0; i < sub.count[c]; i++) {
            pick[c][i] = sub.count[c] == 1 ? 0 : i * (lv->count[c] - 1) / (sub.count[c] - 1);
            sub.value[c][i] = lv->value[c][pick[c][i]];
        }
    }
    gp_status st = gp_gamut_create(ctx, &sub, out);
    if (st != GP_OK)
        return st;
    gp_ward *dst = gp_gamut_samples(*out);
    const gp_ward *src = gp_gamut_samples_const(gamut);
    size_t k = 0;
    for (int r = 0; r < sub.count[0]; r++)
        for (int g = 0; g < sub.count[1]; g++)
            for (int b = 0; b < sub.count[2]; b++)
                for (int w = 0; w < lv->count[3]; w++) {
                    size_t j = (((size_t)pick[0][r] * (size_t)lv->count[1] + (size_t)pick[1][g]) *
                                    (size_t)lv->count[2] +
                                (size_t)pick[2][b]) *
                                   (size_t)lv->count[3] +
                               (size_t)w;
                    dst[k++] = src[j];
                }
    return GP_OK;
}

/* The appearance of a sub-gamut of `per` colour levels under `config` with `steps` frames
 * every FIT_STEP_DEG from `from`, seen as GP_NORMALIZE_WHITE does. */
static gp_status
dense_appearance(gp_ctx *ctx, const gp_viewing_config *config, const gp_gamut *gamut, int per,
                 double from, int steps, gp_viewing **viewing, gp_appearance **appearance)
{
    gp_viewing_config dense = *config;
    dense.frames = steps;
    dense.half_angles_listed = 0;
    dense.half_angle_min_deg = from;
    dense.half_angle_max_deg = from + (steps - 1) * FIT_STEP_DEG;
    dense.normalize = GP_NORMALIZE_WHITE;
    gp_gamut *sub = NULL;
    gp_status st = sub_gamut(ctx, gamut, per, &sub);
    if (st == GP_OK)
        st = gp_viewing_create(ctx, &dense, viewing);
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, sub, *viewing, appearance);
    gp_gamut_destroy(sub);
    return st;
}

static int
steps_between(double lo, double hi)
{
    int steps = (int)floor((hi - lo) / FIT_STEP_DEG + 1e-9) + 1;
    return steps > GP_MAX_FRAMES ? GP_MAX_FRAMES : (steps < 2 ? 2 : steps);
}

/* The first frame: the first half angle at which the darkest sample is at most 1/FIT_CONTRAST
 * of the white, if there is one below half_angle_max_deg. */
static gp_status
fit_first(gp_ctx *ctx, gp_viewing_config *config, const gp_gamut *gamut)
{
    double lo = config->half_angle_min_deg, hi = config->half_angle_max_deg;
    const int steps = steps_between(lo, hi);
    gp_viewing *viewing = NULL;
    gp_appearance *appearance = NULL;
    gp_status st = dense_appearance(ctx, config, gamut, 2, lo, steps, &viewing, &appearance);
    if (st == GP_OK) {
        const float *table = gp_appearance_table(appearance);
        size_t n = gp_appearance_samples(appearance);
        for (int t = 0; t < steps; t++) {
            double darkest = HUGE_VAL;
            for (size_t k = 0; k < n; k++) {
                double y = gp_luminance(table + (k * (size_t)steps + (size_t)t) * 3);
                darkest = y < darkest ? y : darkest;
            }
            double at = gp_viewing_half_angle_deg(viewing, t);
            if (darkest * FIT_CONTRAST <= 1.0 && at < hi) {
                config->half_angle_min_deg = at;
                break;
            }
        }
    }
    gp_appearance_destroy(appearance);
    gp_viewing_destroy(viewing);
    return st;
}

/* A sample's display luminance in stops, relative to the white, clipped at 1 and CHANGE_FLOOR. */
static double
stops_of(const float *rgb)
{
    double y = gp_luminance(rgb);
    y = y < CHANGE_FLOOR ? CHANGE_FLOOR : (y > 1 ? 1 : y);
    return log2(y);
}

/* The first step (at least 1) by which the cumulative change reaches `share`. */
static int
step_reaching(const double *cum, int steps, double share)
{
    int k = 1;
    while (k < steps - 1 && cum[k] < share)
        k++;
    return k;
}

/* Where the gamut changes, from the first frame to half_angle_max_deg, and the frames placed
 * over it (when half_angles_auto is set). */
static gp_status
fit_change(gp_ctx *ctx, gp_viewing_config *config, const gp_gamut *gamut)
{
    const double lo = config->half_angle_min_deg, hi = config->half_angle_max_deg;
    const int steps = steps_between(lo, hi);
    gp_viewing *viewing = NULL;
    gp_appearance *appearance = NULL;
    gp_status st =
        dense_appearance(ctx, config, gamut, CHANGE_LEVELS, lo, steps, &viewing, &appearance);
    double *cum = st == GP_OK ? gp__calloc_array(ctx, (size_t)steps, sizeof *cum) : NULL;
    const size_t n = st == GP_OK ? gp_appearance_samples(appearance) : 0, T = (size_t)steps;
    /* every sample's stops at every step, once each and side by side (a logarithm each: 1.3 ms
     * of the virtual press's fit on one thread), then each step's change in the samples' order */
    double *stops = st == GP_OK ? gp__alloc_array(ctx, (n ? n : 1) * T, sizeof *stops) : NULL;
    if (st == GP_OK && (!cum || !stops))
        st = ctx->last_status;
    if (st == GP_OK) {
        const float *table = gp_appearance_table(appearance);
        const int64_t all = (int64_t)(n * T);
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
        for (int64_t i = 0; i < all; i++)
            stops[i] = stops_of(table + (size_t)i * 3);
        for (int t = 1; t < steps; t++) {
            double change = 0;
            for (size_t k = 0; k < n; k++)
                change += fabs(stops[k * T + (size_t)t] - stops[k * T + (size_t)t - 1]);
            cum[t] = cum[t - 1] + change / (double)n;
        }
        const double total = cum[steps - 1];
        const int done = step_reaching(cum, steps, CHANGE_DONE * total);
        const int last = step_reaching(cum, steps, CHANGE_PLACED * total);
        const double angle_last = gp_viewing_half_angle_deg(viewing, last);
        config->press_changes_from_deg = lo;
        config->press_changes_to_deg = gp_viewing_half_angle_deg(viewing, done);
        if (config->half_angles_auto && total > 0) {
            /* frame t at the half angle where the change reaches t / (T - 1) of cum[last],
             * linear between the dense steps */
            const int frames = config->frames;
            int j = 0;
            for (int t = 0; t < frames; t++) {
                double want = cum[last] * t / (frames - 1);
                while (j + 1 < last && cum[j + 1] < want)
                    j++;
                double d = cum[j + 1] - cum[j], u = d > 0 ? (want - cum[j]) / d : 0;
                u = u < 0 ? 0 : (u > 1 ? 1 : u);
                config->half_angles_deg[t] =
                    gp_viewing_half_angle_deg(viewing, j) + u * FIT_STEP_DEG;
            }
            config->half_angles_deg[0] = lo;
            config->half_angles_deg[frames - 1] = angle_last;
            /* a step of no change (a flat stretch of the gamut) still moves the frame */
            for (int t = 1; t < frames; t++)
                if (!(config->half_angles_deg[t] > config->half_angles_deg[t - 1]))
                    config->half_angles_deg[t] = config->half_angles_deg[t - 1] + 1e-3;
            if (config->half_angles_deg[frames - 1] < hi + 1e-3) {
                config->half_angles_listed = 1;
                config->half_angle_max_deg = config->half_angles_deg[frames - 1];
            }
        }
    }
    gp__free(ctx, cum);
    gp__free(ctx, stops);
    gp_appearance_destroy(appearance);
    gp_viewing_destroy(viewing);
    return st;
}

gp_status
gp_viewing_fit_gamut(gp_ctx *ctx, gp_viewing_config *config, const gp_gamut *gamut)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!config || !gamut)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_viewing_fit_gamut: bad arguments");
    if (config->frames < 2 || config->half_angles_listed ||
        !(config->half_angle_max_deg > config->half_angle_min_deg))
        return GP_OK;
    gp_status st = config->half_angle_min_auto ? fit_first(ctx, config, gamut) : GP_OK;
    if (st == GP_OK && config->half_angle_max_deg > config->half_angle_min_deg)
        st = fit_change(ctx, config, gamut);
    return st;
}
