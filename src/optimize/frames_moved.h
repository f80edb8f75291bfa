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

/* What the sweep leaves for pass 2's shown measure (gp__sweep_left_free frees it). */
typedef struct gp__sampled_groups gp__sampled_groups;
typedef struct gp__sweep_left {
    /* the candidates' targets the sweep made, for the shown measure of the schedule
     * (GP__SHOWN_REACH): gp__measure_setup.shown_targets; or NULL */
    gp__shown_targets *targets;
    /* where the samples are every pixel (step 1) and the frames moved: the pixels' groups by
     * block, from which gp__moved_copies makes the moved frames' small copies; or NULL */
    gp__sampled_groups *groups;
} gp__sweep_left;
void gp__sweep_left_free(gp_ctx *ctx, gp__sweep_left *left);

/* The frames of `viewing` (at the schedule `exposures`) moved to where the print of inks q (4
 * bytes per colour of `colors`, key `key`) shows each frame's exposure, measured on `samples`
 * through gp_viewing_sweep_config's sweep, into `moved` (gp_viewing_where_shown;
 * frames_where_shown set). A print that shows no exposure anywhere gets its viewing's frames
 * (frames_where_shown 0). `table`: for the inks q. *left: what the sweep leaves for pass 2. */
gp_status gp__frames_where_shown(gp_ctx *ctx, const gp_gamut *gamut, gp__inks_table *table,
                                 const gp_viewing *viewing, const double *exposures, double key,
                                 const gp__colors *colors, const uint8_t *q,
                                 const gp__samples *samples, gp_viewing_config *moved,
                                 gp__sweep_left *left);

/* The small copies (gp__shown's blocks, 3 floats each) of the image of `samples` (what the
 * sweep was measured on) and of the frames the colours' appearances real are for (count * 3
 * frames floats, a colour of the print each), from left's groups: in *out, plane 0 the
 * image's, plane 1 + t frame t's (gp__measure_setup.shown_frames); *out NULL where left has no
 * groups. The image's is pass 2's to the bit (both are pass 1's block means); each frame's
 * block mean is that of its pixels as pass 2 would sum them, in another order (the same to
 * float rounding: shown_ssim moves by at most 2.2e-6 on the eight test photographs, the shown
 * exposures not at all). The groups are then freed (left->groups NULL). */
gp_status gp__moved_copies(gp_ctx *ctx, gp__sweep_left *left, const gp__samples *samples,
                           const float *real, int frames, float **out);

/* The appearance in every frame of the listed viewing `config` of the 8-bit inks q[c], c <
 * count (those `table` is for), into real (count * 3 frames floats). */
gp_status gp__inks_seen(gp_ctx *ctx, const gp_gamut *gamut, gp__inks_table *table,
                        const gp_viewing_config *config, const uint8_t *q, size_t count,
                        float *real);

#endif /* GP_OPTIMIZE_FRAMES_MOVED_H */
