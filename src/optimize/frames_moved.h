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
#include "measure/shown.h"

/* The samples pass 1 keeps for the sweep: at most this many pixels per side of each block of
 * the shown measure's small copies, so every pixel on images up to 1024 pixels on their
 * longer side (bench/RESULTS.md, "Frames moved inside the print"). */
#define GP__FRAMES_MOVED_SAMPLES 8

/* The gamut's table for the inks of a print, a few frames at a time, for the sweep and then
 * the moved frames: made for the samples the inks blend only (the grid of model `grid`, a
 * model of the same gamut at any frames, says which), once (its memory touched once). */
typedef struct gp__inks_table {
    uint8_t *needed;     /* one byte a sample of the gamut */
    gp_appearance *held; /* NULL until the first frames */
} gp__inks_table;

/* The table for the 8-bit inks q[c], c < count. */
gp_status gp__inks_table_init(gp_ctx *ctx, const gp__model *grid, const uint8_t *q, size_t count,
                              gp__inks_table *out);
void gp__inks_table_free(gp_ctx *ctx, gp__inks_table *table);

/* The frames of `viewing` (at the schedule `exposures`) moved to where the print of inks q (4
 * bytes per colour of `colors`, key `key`) shows each frame's exposure, measured on `samples`
 * through gp_viewing_sweep_config's sweep, into `moved` (gp_viewing_where_shown;
 * frames_where_shown set). A print that shows no exposure anywhere gets its viewing's frames
 * (frames_where_shown 0). `table`: for the inks q. *targets gets the candidates' targets the
 * sweep made, for the shown measure of `exposures` (GP__SHOWN_REACH), to give pass 2's
 * measure (gp__measure_setup.shown_targets; the caller destroys them), or NULL. */
gp_status gp__frames_where_shown(gp_ctx *ctx, const gp_gamut *gamut, gp__inks_table *table,
                                 const gp_viewing *viewing, const double *exposures, double key,
                                 const gp__colors *colors, const uint8_t *q,
                                 const gp__samples *samples, gp_viewing_config *moved,
                                 gp__shown_targets **targets);

/* The appearance in every frame of the listed viewing `config` of the 8-bit inks q[c], c <
 * count (those `table` is for), into real (count * 3 frames floats). */
gp_status gp__inks_seen(gp_ctx *ctx, const gp_gamut *gamut, gp__inks_table *table,
                        const gp_viewing_config *config, const uint8_t *q, size_t count,
                        float *real);

#endif /* GP_OPTIMIZE_FRAMES_MOVED_H */
