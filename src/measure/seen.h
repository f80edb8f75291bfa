/* SPDX-License-Identifier: MIT */
/*
 * The print as seen (docs/seen.md), the parts that are not per pixel: each frame's adaptation
 * and whether it shows anything, judged over the colour table before the pixels go by, and the
 * summary once they have. Private to the library; never installed.
 */
#ifndef GP_SEEN_H
#define GP_SEEN_H
#include "measure/display_encode.h"
#include "image/colors.h"

/* A frame is informative when at least this share of its target's pixels has a display
 * luminance strictly between DARK and LIGHT. */
#define GP__INFORMATIVE_SHARE 0.05
#define GP__INFORMATIVE_DARK 0.04
#define GP__INFORMATIVE_LIGHT 0.96
/* Consecutive exposures this far apart (stops) count as distinct. */
#define GP__DISTINCT_STOPS 0.25

/* The viewer's gain from the least-squares gain of a frame against a target and the frame's
 * cap (the gain that takes its brightest 1% to white): at most the cap, so that adapting never
 * invents clipping, and at least the smaller of 1 and the cap. A viewer adapted to the print's
 * white, or to its glare where the glare is brighter, never sees the print darker than that:
 * without the floor a frame's gain fell by 3-4 stops to match a dark target, and SSIM, blind
 * to a scale where nothing clips, scored a bright frame as showing the grid's darkest
 * exposure (docs/seen.md). */
static inline double
gp__viewer_gain(double least_squares, double cap)
{
    const double floor = cap < 1 ? cap : 1;
    return least_squares > cap ? cap : (least_squares < floor ? floor : least_squares);
}

/* distinct_exposures and monotone of a schedule. */
void gp__seen_schedule(const double *s, int frames, gp_seen *out);
/* Each frame's viewer gain (gain_stops_per_frame) and informative flag, over the colours
 * (weighted by their pixels, each at its mean colour) and their printed appearances real;
 * gain_cap[t] gets the most gain frame t may have (at most 1% of the print past white). */
gp_status gp__seen_adapt(gp_ctx *ctx, const gp__colors *colors, const float *real, int frames,
                         const double *exposures, double key, const gp__encode_table *tab,
                         gp_seen *out, double *gain_cap);
/* gain_cap[t] of gp__seen_adapt alone: what the shown measure adapts a frame by (where the
 * frames are not measured, only searched for what they show). */
gp_status gp__seen_gain_caps(gp_ctx *ctx, const gp__colors *colors, const float *real, int frames,
                             double *gain_cap);
/* A pixel is shown well where its target's display luminance is in [0.1, 0.9] and the local
 * SSIM at least 0.8. */
static inline bool
gp__seen_well(float target_display, float local_ssim)
{
    return target_display >= 0.1f && target_display <= 0.9f && local_ssim >= 0.8f;
}
/* coverage (covered of pixels), informative_frames, the medians and the schedule's measures,
 * once ssim_per_frame and de2000_per_frame are in. */
void gp__seen_finish(const double *exposures, int frames, double covered, double pixels,
                     gp_seen *out);

#endif /* GP_SEEN_H */
