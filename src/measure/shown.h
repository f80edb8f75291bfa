/* SPDX-License-Identifier: MIT */
/*
 * The exposure each frame of a print shows (docs/seen.md, "What the print shows"): the
 * candidate exposure whose target the adapted print matches best by SSIM, on box-filtered
 * copies of the image and of the print's frames. Private to the library; never installed.
 */
#ifndef GP_SHOWN_H
#define GP_SHOWN_H

#include "internal.h"

/* The small copies' longer side, at most (pixels). */
#define GP__SHOWN_SIZE 128
/* The candidates' grid (stops) and how far it reaches past the schedule's range. */
#define GP__SHOWN_STEP 0.0625
#define GP__SHOWN_REACH 2.0
/* The search's first scan (stops): every candidate this far apart (shown.c). */
#define GP__SHOWN_COARSE 0.5
/* A frame shows its own exposure when the shown one is at most this far from it (stops). */
#define GP__SHOWN_TOLERANCE 0.5

typedef struct gp__shown gp__shown;

/* The side in pixels of the blocks the small copies of a width x height image average. */
int32_t gp__shown_factor(int32_t width, int32_t height);

/* Collects the small copies of a width x height print of `frames` frames whose groups'
 * appearances are real (groups * 3 frames floats, borrowed until gp__shown_end), holding
 * `held` frames' copies at once: `frames`, or with real NULL (the caller makes the copies)
 * fewer (gp__shown_frame_copy; each frame searched before `held` more are made). */
gp_status gp__shown_begin(gp_ctx *ctx, int32_t width, int32_t height, int frames, int held,
                          const float *real, gp__shown **out);
/* The next `rows` rows (in order from row 0): their pixels (3 floats) and group ids. */
void gp__shown_rows(gp__shown *sh, int32_t rows, const float *rgb, const uint32_t *ids);
/* Instead of the rows, the small copies made by the caller (sh begun with real NULL), each
 * gp__shown_factor's blocks row by row, 3 floats each: the image's, and frame t's (with fewer
 * held than frames, each frame's takes the place of the one `held` frames before it, in the
 * order they are asked for). */
float *gp__shown_image_copy(gp__shown *sh);
float *gp__shown_frame_copy(gp__shown *sh, int t);
/* With every frame held (sh begun with real), before any row: the small copies from `planes`
 * (1 + frames of them, the image's and then each frame's, in the layout above; borrowed until
 * gp__shown_end or gp__shown_abort) instead of from the rows, which are then only counted. */
gp_status gp__shown_use_frames(gp__shown *sh, const float *planes);

/* What the search needs of a frame beside the small copies. */
typedef struct gp__shown_frames {
    const double *exposures; /* the schedule */
    double key;
    const double *gain_cap; /* per frame: the most gain that clips at most 1% of the print */
    bool exhaustive;        /* every candidate of the grid, not the coarse-to-fine search */
    double reach;           /* the candidates: the schedule's range widened by this each way
                               (the measure's is GP__SHOWN_REACH) */
    bool searched_only;     /* at the end, the frames not searched by gp__shown_search keep
                               their own exposure and SSIM 0 (frames_shown and the other counts
                               then mean nothing), instead of being searched */
} gp__shown_frames;

/* The candidates' targets a search makes as it asks for them, which can serve more than one
 * search: made for the schedule `exposures` (frames) widened by `reach`, from sh's image copy
 * (after its last row, or once the caller filled it) at `key`. */
typedef struct gp__shown_targets gp__shown_targets;
gp_status gp__shown_targets_create(gp__shown *sh, const double *exposures, int frames, double reach,
                                   double key, gp__shown_targets **out);
void gp__shown_targets_destroy(gp__shown_targets *targets);
/* sh's search takes its candidates' targets from `given` (borrowed until gp__shown_end or
 * gp__shown_abort) where those are of the same image copy to the bit, at the same key, and have
 * every candidate of its grid; else it makes its own. The sweep's targets serve the measure of
 * pass 2 so (frames_moved.c): both copies of the image are pass 1's block means. */
void gp__shown_use_targets(gp__shown *sh, gp__shown_targets *given);

/* After the last row, the frames which[0 .. n): shown_exposure_per_frame and
 * shown_ssim_per_frame (a frame with no informative candidate: its own exposure and SSIM 0).
 * The search's memory is made at the first call, and its candidates' targets as it asks for
 * them, for `frames`' schedule and reach: every call and gp__shown_end get the same. So a caller
 * can make the copies of a few frames at a time, in any order, search them, and stop where it has
 * what it needs. */
gp_status gp__shown_search(gp__shown *sh, const gp__shown_frames *frames, const int *which, int n,
                           gp_seen *out);
/* After the last row: the same for every frame not searched yet (see searched_only), then
 * frames_shown, shown_span_stops and shown_distinct over the informative frames out already
 * has. Frees sh. */
gp_status gp__shown_end(gp__shown *sh, const gp__shown_frames *frames, gp_seen *out);
void gp__shown_abort(gp__shown *sh);

#endif /* GP_SHOWN_H */
