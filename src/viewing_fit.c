/* SPDX-License-Identifier: MIT */
/*
 * Fitting a viewing to a gamut: where the sweep can start. Near the mirror direction the glossy
 * surface of every ink reflects the light's highlight, brighter than the white ink; the print
 * first shows an image where its darkest ink falls well below its white.
 */
#include "internal.h"

#include <math.h>
#include <string.h>

/* The half-angle steps searched (degrees) and the contrast (white / darkest) that counts. */
#define FIT_STEP_DEG 0.25
#define FIT_CONTRAST 16.0

/* The gamut's darkest candidates and its white: the lowest and highest level of every colour
 * ink (the most and no colour ink) at every white level, with their Ward lobes. */
static gp_status
corner_gamut(gp_ctx *ctx, const gp_gamut *gamut, gp_gamut **out)
{
    const gp_gamut_levels *lv = gp_gamut_get_levels(gamut);
    gp_gamut_levels sub = *lv;
    for (int c = 0; c < 3; c++) {
        sub.count[c] = 2;
        sub.value[c][1] = lv->value[c][lv->count[c] - 1];
    }
    gp_status st = gp_gamut_create(ctx, &sub, out);
    if (st != GP_OK)
        return st;
    gp_ward *dst = gp_gamut_samples(*out);
    const gp_ward *src = gp_gamut_samples_const(gamut);
    size_t k = 0;
    for (int r = 0; r < 2; r++)
        for (int g = 0; g < 2; g++)
            for (int b = 0; b < 2; b++)
                for (int w = 0; w < lv->count[3]; w++) {
                    size_t ir = r ? (size_t)lv->count[0] - 1 : 0;
                    size_t ig = g ? (size_t)lv->count[1] - 1 : 0;
                    size_t ib = b ? (size_t)lv->count[2] - 1 : 0;
                    size_t j = ((ir * (size_t)lv->count[1] + ig) * (size_t)lv->count[2] + ib) *
                                   (size_t)lv->count[3] +
                               (size_t)w;
                    dst[k++] = src[j];
                }
    return GP_OK;
}

gp_status
gp_viewing_fit_gamut(gp_ctx *ctx, gp_viewing_config *config, const gp_gamut *gamut)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!config || !gamut)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_viewing_fit_gamut: bad arguments");
    if (!config->half_angle_min_auto || config->frames < 2)
        return GP_OK;
    double lo = config->half_angle_min_deg, hi = config->half_angle_max_deg;
    if (!(hi > lo))
        return GP_OK;
    int steps = (int)floor((hi - lo) / FIT_STEP_DEG) + 1;
    steps = steps > 256 ? 256 : (steps < 2 ? 2 : steps);
    gp_viewing_config dense = *config;
    dense.frames = steps;
    dense.half_angle_max_deg = lo + (steps - 1) * FIT_STEP_DEG;
    if (dense.half_angle_max_deg > hi)
        dense.half_angle_max_deg = hi;
    dense.normalize = GP_NORMALIZE_WHITE;
    gp_gamut *corners = NULL;
    gp_viewing *viewing = NULL;
    gp_appearance *appearance = NULL;
    gp_status st = corner_gamut(ctx, gamut, &corners);
    if (st == GP_OK)
        st = gp_viewing_create(ctx, &dense, &viewing);
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, corners, viewing, &appearance);
    if (st == GP_OK) {
        const float *table = gp_appearance_table(appearance);
        size_t n = gp_appearance_samples(appearance);
        for (int t = 0; t < steps; t++) {
            double darkest = HUGE_VAL;
            for (size_t k = 0; k < n; k++) {
                double y = gp_luminance(table + (k * (size_t)steps + (size_t)t) * 3);
                darkest = y < darkest ? y : darkest;
            }
            if (darkest * FIT_CONTRAST <= 1.0) {
                config->half_angle_min_deg = gp_viewing_half_angle_deg(viewing, t);
                break;
            }
        }
    }
    gp_appearance_destroy(appearance);
    gp_viewing_destroy(viewing);
    gp_gamut_destroy(corners);
    return st;
}
