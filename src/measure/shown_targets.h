/* SPDX-License-Identifier: MIT */
/*
 * The shown measure's candidates' targets (shown_targets.c): each candidate exposure's target,
 * the image's small copy at that exposure clipped at white, as display luminances and their
 * SSIM reference, made when a search first asks for it and shared by every search of the same
 * image copy (docs/seen.md, "What the print shows"). Private to the library; never installed.
 */
#ifndef GP_MEASURE_SHOWN_TARGETS_H
#define GP_MEASURE_SHOWN_TARGETS_H

#include "internal.h"
#include "measure/display_encode.h"
#include "measure/shown.h"

#ifdef _OPENMP
#include <omp.h>
#endif

struct gp__shown_targets {
    gp_ctx *ctx;
    int count;
    double first; /* candidate k is first + k GP__SHOWN_STEP stops */
    double key;
    int32_t sw, sh;
    float *image; /* sw * sh * 3: the image's small copy they are of */
    gp__encode_table *tab;
    bool *informative;
    float *display; /* count * n */
    float *ref;     /* count * gp__ssim_reference_floats */
    /* made when a search first asks for one (the search asks for about three in four of the
     * measure's candidates: courtyard 101 of 162): ready[k] once candidate k's are, written
     * under its lock */
    int *ready;
#ifdef _OPENMP
    omp_lock_t *locks;
#endif
};

static inline double
gp__shown_targets_exposure(const gp__shown_targets *tg, int k)
{
    return tg->first + k * GP__SHOWN_STEP;
}

/* The first candidate and the number of them for the schedule `exposures` widened by reach. */
void gp__shown_grid(const double *exposures, int frames, double reach, double *first, int *count);

/* The targets of the grid of `exposures` widened by reach, of the sw x sh image copy (copied)
 * at key, none made yet. */
gp_status gp__shown_targets_make(gp_ctx *ctx, const float *image, int32_t sw, int32_t sh,
                                 const double *exposures, int frames, double reach, double key,
                                 gp__shown_targets **out);

/* Target k made if no search has made it yet (work: gp__ssim_between_floats). */
void gp__shown_target_ready(gp__shown_targets *tg, int k, float *work);

/* Whether tg serves a search of the sw x sh image copy `image` for candidates [first, first +
 * count) at key: of the same copy to the bit, with those candidates among its own (*offset:
 * where). */
bool gp__shown_targets_serve(const gp__shown_targets *tg, const float *image, int32_t sw,
                             int32_t sh, double first, int count, double key, int *offset);

/* gp__display_luminance of n colours (3 floats each) scaled by u, into out. */
void gp__shown_display_scaled(const gp__encode_table *tab, const float *rgb, size_t n, float u,
                              float *out);

#endif /* GP_MEASURE_SHOWN_TARGETS_H */
