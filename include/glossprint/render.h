/* SPDX-License-Identifier: MIT */
/*
 * Seeing the print before it is printed: the simulated appearance of an ink map under any
 * viewing, its comparison with the target exposures, contact sheets, animated WebP previews and
 * (the self-contained HTML report is in report.h). Included by glossprint.h; do not include on
 * its own.
 *
 * Rendering is linear in the BRDF (docs/design.md), so the print's pixel with ink c in frame t is
 * the multilinear blend of c (gp_gamut_blend) applied to the appearance table's rows: A(c)[t][ch] =
 * sum_j w_j A[k_j][t][ch]. A render under any viewing is therefore the appearance table of that
 * viewing (gp_appearance_compute) blended per pixel: the ink really printed, never an intermediate
 * combination.
 */
#ifndef GLOSSPRINT_RENDER_H
#define GLOSSPRINT_RENDER_H

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------- */
/* The simulated print                                                                       */
/* ---------------------------------------------------------------------------------------- */

/**
 * Simulates frame `t` of `appearance` (0 <= t < gp_appearance_frames): every pixel of the ink
 * map becomes `gain` times the blend of its ink's rows of the table, clipped at 1 (the display's
 * white: glare) before the gain, linear RGB in the table's normalized units (1 is the
 * normalizer's value; see gp_render_gain). `appearance` must be
 * computed from `gamut`. Errors: GP_ERR_INVALID_ARG (NULL, t out of range, a non-finite or
 * negative gain, a table of another gamut), GP_ERR_LIMIT, GP_ERR_NOMEM. Owned:
 * gp_image_destroy. Runs on the context's threads.
 */
GP_API gp_status gp_render_frame(gp_ctx *ctx, const gp_gamut *gamut,
                                 const gp_appearance *appearance, const gp_inkmap *inkmap, int t,
                                 double gain, gp_image **out);

/**
 * gp_render_frame on a strip of inks, for maps too large to hold: `inks` is rows * width * 4
 * bytes (r, g, b, w, e.g. from gp_inkmap_reader_read) and `rgb` receives rows * width * 3
 * floats, the same values gp_render_frame gives those pixels (each pixel depends only on its
 * own ink). Both are borrowed for the call. Errors: as gp_render_frame, and
 * GP_ERR_INVALID_ARG for a size not > 0 or NULL buffers. Runs on the context's threads.
 */
GP_API gp_status gp_render_frame_rows(gp_ctx *ctx, const gp_gamut *gamut,
                                      const gp_appearance *appearance, int32_t width, int32_t rows,
                                      const uint8_t *inks, int t, double gain, float *rgb);

/**
 * Simulates every frame at once (each pixel's blend is found once): `frames` receives
 * gp_appearance_frames(appearance) images, frame t scaled by gains[t] (`gains` NULL: 1).
 * On failure every element of `frames` is NULL. Errors as gp_render_frame. Owned: each image
 * with gp_image_destroy.
 */
GP_API gp_status gp_render_frames(gp_ctx *ctx, const gp_gamut *gamut,
                                  const gp_appearance *appearance, const gp_inkmap *inkmap,
                                  const double *gains, gp_image **frames);

/**
 * The gain that puts frame `t` of `appearance` on the scale of `reference`, for rendering under
 * a viewing other than the print's (one frame at any half angle, a denser sweep): under
 * GP_NORMALIZE_GLOBAL the table was divided by its own largest value, so the gain is
 * normalizer(appearance, t) / normalizer(reference, 0), one exposure for every frame as in the
 * paper's photographs; under GP_NORMALIZE_FRAME and GP_NORMALIZE_WHITE each frame keeps its own
 * divisor and the gain is 1. Both tables must come from the same gamut.
 */
GP_API double gp_render_gain(const gp_appearance *appearance, int t, const gp_appearance *reference,
                             gp_normalize normalize);

/**
 * The target exposure of an HDR image (Dong 2012, Eq. 3): per channel
 * min(2^stops * hdr / key, 1), linear RGB of the same size. `key` > 0 is the image's key
 * (gp_exposures_initial, gp_solution_key). Errors: GP_ERR_INVALID_ARG, GP_ERR_NOMEM. Owned:
 * gp_image_destroy.
 */
GP_API gp_status gp_render_target(gp_ctx *ctx, const gp_image *hdr, double key, double stops,
                                  gp_image **out);

/**
 * The exposure in stops that shows a frame brightest without clipping its highlights: the
 * 99.5th percentile of the pixels' largest channel maps to 1. 0 for a black image; clamped
 * to [-20, 20]. `image` is linear.
 */
GP_API double gp_render_auto_exposure(const gp_image *image);

/* ---------------------------------------------------------------------------------------- */
/* Compositions                                                                              */
/* ---------------------------------------------------------------------------------------- */

/** Settings of gp_render_compose. Initialize with GP_COMPOSE_INIT. */
typedef struct gp_compose_options {
    size_t size;        /**< sizeof(gp_compose_options) */
    double diff_max;    /**< the difference at the top of the false-colour scale, > 0;
                             default 0.25 (normalized linear units) */
    double print_stops; /**< exposure of the print's panel (e.g. gp_render_auto_exposure);
                             the difference is always of the unexposed print; default 0 */
} gp_compose_options;

#define GP_COMPOSE_INIT                                                                            \
    {                                                                                              \
        .size = sizeof(gp_compose_options), .diff_max = 0.25                                       \
    }

/** The versioned form of GP_COMPOSE_INIT, for a language without C's initializers or a program
 * that wants the library's defaults: sets the first `size` bytes of *x to the defaults
 * and its size to `size`. Pass sizeof *x, the layout the program was built with.
 * GP_ERR_INVALID_ARG for NULL or a size that covers no field or exceeds this library's. */
GP_API gp_status gp_compose_options_init(gp_compose_options *x, size_t size);

/**
 * Composes one frame side by side: the target exposure, the simulated print, and their
 * difference in false colour (the RMS over the channels of print - target, 0 to diff_max on
 * the scale of gp_render_false_colour) with a labelled scale bar under it, on a dark grey
 * ground. `target` and `print` are linear and of the same size. The result is linear RGB
 * (write it as PNG for the intended colours). Errors: GP_ERR_INVALID_ARG (sizes differ, bad
 * options), GP_ERR_LIMIT, GP_ERR_NOMEM. Owned: gp_image_destroy.
 */
GP_API gp_status gp_render_compose(gp_ctx *ctx, const gp_image *target, const gp_image *print,
                                   const gp_compose_options *options, gp_image **out);

/**
 * The false colour of `x` in [0, 1] (clamped): a perceptually ordered dark-blue to yellow scale
 * (after matplotlib's viridis), as linear RGB.
 */
GP_API void gp_render_false_colour(double x, float rgb[3]);

/**
 * A contact sheet of `count` frames in a grid of `columns` (0: about square), each shrunk by
 * area averaging to at most `tile_width` pixels wide (0: 192; never enlarged), under each its
 * label, labels[i] printed with one decimal (e.g. the frame's half angle in degrees; `labels`
 * NULL: none). Every frame must have the same size; `stops` (NULL: 0) is each frame's exposure.
 * Errors: GP_ERR_INVALID_ARG, GP_ERR_LIMIT, GP_ERR_NOMEM. Owned: gp_image_destroy.
 */
GP_API gp_status gp_render_contact_sheet(gp_ctx *ctx, const gp_image *const *frames, int count,
                                         const double *labels, const double *stops, int columns,
                                         int32_t tile_width, gp_image **out);

/* ---------------------------------------------------------------------------------------- */
/* Animated previews                                                                         */
/* ---------------------------------------------------------------------------------------- */

/** Settings of gp_animation_write. Initialize with GP_ANIMATION_INIT. */
typedef struct gp_animation_options {
    size_t size;                  /**< sizeof(gp_animation_options) */
    int frame_ms;                 /**< display time of each frame, 1..65535 ms; default 100 */
    int sweep;                    /**< 1 (default): forth and back, frames 0..T-1 then T-2..1,
                                       looping, so the motion never jumps; 0: 0..T-1 looping */
    int lossless;                 /**< 1: lossless WebP; 0 (default): lossy at `quality` */
    float quality;                /**< lossy quality 0..100; default 90 */
    const double *exposure_stops; /**< each input frame's exposure, count values; NULL: 0 */
} gp_animation_options;

#define GP_ANIMATION_INIT                                                                          \
    {                                                                                              \
        .size = sizeof(gp_animation_options), .frame_ms = 100, .sweep = 1, .quality = 90.0f        \
    }

/** The versioned form of GP_ANIMATION_INIT, for a language without C's initializers or a program
 * that wants the library's defaults: sets the first `size` bytes of *x to the defaults
 * and its size to `size`. Pass sizeof *x, the layout the program was built with.
 * GP_ERR_INVALID_ARG for NULL or a size that covers no field or exceeds this library's. */
GP_API gp_status gp_animation_options_init(gp_animation_options *x, size_t size);

/**
 * Writes linear frames (all of one size) as an animated WebP through libwebp's animation
 * encoder, sRGB-encoded and clipped to [0, 1] after each frame's exposure. With the sweep the
 * animation has 2*count-2 steps (count for count <= 2), each frame_ms long. Lossless, the file
 * holds one frame per step unless two consecutive steps are identical; lossy, libwebp merges a
 * step that differs from the one before by less than its quality's threshold (frames far from
 * the mirror direction often do) into that frame, whose duration grows by as much, so the
 * animation plays the same with fewer frames. Written atomically: a failed call
 * leaves no file and the target untouched. Errors: GP_ERR_INVALID_ARG (no frames, sizes
 * differ, bad options), GP_ERR_LIMIT (over WebP's 16383 x 16383), GP_ERR_IO, GP_ERR_NOMEM.
 */
GP_API gp_status gp_animation_write(gp_ctx *ctx, const gp_image *const *frames, int count,
                                    const char *path, const gp_animation_options *options);

#ifdef __cplusplus
}
#endif

#endif /* GLOSSPRINT_RENDER_H */
