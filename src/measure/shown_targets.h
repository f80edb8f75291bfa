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
    /* made when a search first asks for one (the search asks for about half of the measure's
     * candidates: interior's print 90 of 162): ready[k] once candidate k's are, written under
     * its lock, into the next of the slots, in the order they are made (the memory touched is
     * that of the targets made) */
    int *ready;
    int *slot;       /* count: candidate k's slot */
    int slots_taken; /* taken in turn, atomically */
    size_t per_slot; /* n + gp__ssim_reference_floats: the display luminances, then the
                        reference */
    float *store;    /* count slots */
#ifdef _OPENMP
    omp_lock_t *locks;
#endif
};

static inline double
gp__shown_targets_exposure(const gp__shown_targets *tg, int k)
{
    return tg->first + k * GP__SHOWN_STEP;
}

/* Candidate k's display luminances (sw * sh), and their SSIM reference, once it is ready. */
static inline const float *
gp__shown_target_display(const gp__shown_targets *tg, int k)
{
    return tg->store + (size_t)tg->slot[k] * tg->per_slot;
}

static inline const float *
gp__shown_target_ref(const gp__shown_targets *tg, int k)
{
    return gp__shown_target_display(tg, k) + (size_t)tg->sw * (size_t)tg->sh;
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
