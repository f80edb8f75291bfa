/* SPDX-License-Identifier: MIT */
/*
 * A print's frames moved, its inks chosen, to where its sweep shows each frame's exposure
 * (frames_moved.c).
 */
#ifndef GP_OPTIMIZE_FRAMES_MOVED_H
#define GP_OPTIMIZE_FRAMES_MOVED_H

#include "internal.h"
#include "image/colors.h"
#include "optimize/model.h"
#include "passes/gather.h"

/* The samples pass 1 keeps for the sweep: at most this many pixels per side of each block of
 * the shown measure's small copies, so every pixel on images up to 1024 pixels on their
 * longer side (bench/RESULTS.md, "Frames moved inside the print"). */
#define GP__FRAMES_MOVED_SAMPLES 8

/* The frames of `viewing` (at the schedule `exposures`) moved to where the print of inks q (4
 * bytes per colour of `colors`, key `key`) shows each frame's exposure, measured on `samples`
 * through gp_viewing_sweep_config's sweep, into `moved` (gp_viewing_where_shown;
 * frames_where_shown set). A print that shows no exposure anywhere gets its viewing's frames
 * (frames_where_shown 0). `grid`: a model of the same gamut (its grid says which samples an
 * ink blends). */
gp_status gp__frames_where_shown(gp_ctx *ctx, const gp_gamut *gamut, const gp__model *grid,
                                 const gp_viewing *viewing, const double *exposures, double key,
                                 const gp__colors *colors, const uint8_t *q,
                                 const gp__samples *samples, gp_viewing_config *moved);

/* The appearance in every frame of the listed viewing `config` of the 8-bit inks q[c], c <
 * count, into real (count * 3 frames floats), through the gamut's table made for a few frames
 * at a time and for the samples the inks blend only (by the grid of model `grid`, a model of
 * the same gamut at any frames). */
gp_status gp__inks_seen(gp_ctx *ctx, const gp_gamut *gamut, const gp__model *grid,
                        const gp_viewing_config *config, const uint8_t *q, size_t count,
                        float *real);

#endif /* GP_OPTIMIZE_FRAMES_MOVED_H */
