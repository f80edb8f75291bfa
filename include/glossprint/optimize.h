/* SPDX-License-Identifier: MIT */
/*
 * The optimization (Dong 2012, Sec. 3.3): the exposure of every frame and the ink of every pixel
 * that make the print's realized appearance match the HDR image at those exposures; the measures
 * of any ink map against an HDR image (the report JSON is in report.h). Included by
 * glossprint.h; do not include on its own.
 *
 * Every error here is that of the ink that is really printed: the 8-bit ink of the ink map,
 * whose appearance is the multilinear blend of the 16 surrounding gamut samples' appearances
 * (gp_gamut_blend), never of an intermediate, unquantized combination.
 */
#ifndef GLOSSPRINT_OPTIMIZE_H
#define GLOSSPRINT_OPTIMIZE_H

#ifdef __cplusplus
extern "C" {
#endif

/** Which optimization runs. */
typedef enum gp_method {
    /** Ours (docs/method.md): a monotone schedule that keeps the initial span (its ends move
     * only together, at most 2 stops), the exact least-squares exposure fit with the clamp,
     * affine (sum-to-one) seeds refined by box-constrained Levenberg-Marquardt on the realized
     * multilinear model and rounded to the best 8-bit neighbour. */
    GP_METHOD_DEFAULT = 0,
    /** The paper as written: M nearest samples, least-squares weights, the weighted ink clamped
     * into the gamut, the exposure step of Eq. 7, until Eq. 1 no longer falls. */
    GP_METHOD_PAPER = 1
} gp_method;

/** How the initial exposures are chosen (Dong 2012, Sec. 3.3, "Initialization"). */
typedef enum gp_init_rule {
    /** The darkest non-zero pixel maps to 0.1 in the first frame, the brightest to 0.9 in the
     * last, evenly spread in stops between (the paper). */
    GP_INIT_MINMAX = 0,
    /** As MINMAX with the P-th and (100-P)-th luminance percentiles of the non-zero pixels in
     * place of the extremes: a few hot or noisy pixels no longer set the span. */
    GP_INIT_PERCENTILE = 1,
    /** The sweep a viewer sees (docs/seen.md), the default: as PERCENTILE, the dark percentile
     * at 0.05 in the first frame and the bright one at 0.9 in the last, the span between kept
     * within [0.3 (T - 1), 6] stops about its middle. Our method then holds the two ends and
     * fits the frames between, at least 0.3 stop apart: every frame its own exposure. */
    GP_INIT_SWEEP = 2
} gp_init_rule;

/** Settings of gp_optimize. Initialize with GP_OPTIMIZE_INIT. */
typedef struct gp_optimize_config {
    size_t size;       /**< sizeof(gp_optimize_config) */
    gp_method method;  /**< default GP_METHOD_DEFAULT */
    int iterations;    /**< cap on ink+exposure iterations, 1..1000; default 10 */
    int exact;         /**< 1: solve every distinct pixel colour; 0 (default): a table over
                            log-RGB with cells of bin_stops (docs/design.md, "Speed") */
    gp_init_rule init; /**< default GP_INIT_SWEEP */
    double percentile; /**< GP_INIT_PERCENTILE's P, in (0, 50); default 1 */
    int neighbours;    /**< M nearest samples, 1..16; default 5 (the paper) */
    double bin_stops;  /**< the table's cell width in stops per channel, (0, 2]; default 1/4 */
    /** NULL (default), or the viewing `appearance` was computed for: then, the inks chosen,
     * the frames move to where the print's sweep shows each frame's exposure (docs/seen.md,
     * "Sampled where it shows them"), the sweep measured on a grid of pixels kept in pass 1,
     * and the inks are measured at the moved frames (gp_solution_moved_viewing). Borrowed for
     * the call. */
    const gp_viewing *move_frames;
} gp_optimize_config;

#define GP_OPTIMIZE_INIT                                                                           \
    {                                                                                              \
        .size = sizeof(gp_optimize_config), .method = GP_METHOD_DEFAULT, .iterations = 10,         \
        .init = GP_INIT_SWEEP, .percentile = 1.0, .neighbours = 5, .bin_stops = 0.25               \
    }

/** The versioned form of GP_OPTIMIZE_INIT, for a language without C's initializers or a program
 * that wants the library's defaults: sets the first `size` bytes of *x to the defaults
 * and its size to `size`. Pass sizeof *x, the layout the program was built with.
 * GP_ERR_INVALID_ARG for NULL or a size that covers no field or exceeds this library's. */
GP_API gp_status gp_optimize_config_init(gp_optimize_config *x, size_t size);

/**
 * The print as a viewer sees it, frame by frame (docs/seen.md). Each frame's simulated print is
 * adapted by one gain (the least-squares gain to the frame's target, capped so that at most 1%
 * of the print's pixels pass display white) and compared with the target (Eq. 3) as displayed:
 * the sRGB encoding of the clamped linear values. A print equal to its targets up to one scale
 * per frame scores SSIM 1, CIEDE2000 0.
 */
typedef struct gp_seen {
    double ssim_per_frame[256];       /**< SSIM of the display luminance (Wang et al. 2004:
                                           Gaussian window sigma 1.5, K1 0.01, K2 0.03) */
    double de2000_per_frame[256];     /**< mean CIEDE2000 (Sharma et al. 2005) of CIELAB (D65) */
    double gain_stops_per_frame[256]; /**< the viewer's gain, log2 */
    int informative_per_frame[256];   /**< 1: at least 5% of the target's pixels have a display
                                           luminance strictly between 0.04 and 0.96 */
    int informative_frames;           /**< how many frames are informative */
    int distinct_exposures;           /**< 1 + consecutive frames >= 0.25 stop apart */
    int monotone;                     /**< 1: the exposures strictly fall (or rise) throughout */
    double coverage;      /**< share of pixels some informative frame shows well: the target's
                               display luminance in [0.1, 0.9] and the local SSIM >= 0.8 */
    double median_ssim;   /**< median of ssim_per_frame over the informative frames (0: none) */
    double median_de2000; /**< the same for de2000_per_frame */
    /* What the print shows (docs/seen.md): per frame, the exposure whose target the adapted
     * frame matches best by SSIM, over candidates 1/8 stop apart from 2 stops below the
     * schedule's range to 2 above (informative targets only), on box-filtered copies of the
     * image and of the frames at most 128 pixels on their longer side. A print that is one
     * picture shows one exposure in every frame, whatever its schedule says. */
    double shown_exposure_per_frame[256]; /**< the exposure frame t shows, stops (its own
                                               exposure when no candidate is informative) */
    double shown_ssim_per_frame[256];     /**< that candidate's SSIM (0: none informative) */
    int frames_shown;        /**< informative frames whose shown exposure is within 0.5 stop
                                  of their own: the sweep the viewer really sees */
    double shown_span_stops; /**< largest minus smallest shown exposure of those frames */
    int shown_distinct;      /**< 1 + consecutive informative frames whose shown exposures
                                  differ by at least 0.25 stop */
} gp_seen;

/** The measures of a print: Eq. 1 and its kin, and the print as seen. */
typedef struct gp_metrics {
    size_t size;                /**< sizeof(gp_metrics), set by GP_METRICS_INIT */
    int frames;                 /**< T */
    double rmse;                /**< over all pixels, frames and channels (Eq. 1 as RMS) */
    double rmse_per_frame[256]; /**< the same per frame, [0, frames) */
    double exposure_span_stops; /**< s(0) - s(T-1) */
    double image_range_stops;   /**< log2(Ymax / smallest Y > 0); 0 for a black image */
    double inversion_rate;      /**< 4-neighbour pairs whose HDR luminances differ by more
                                     than 5% and whose print luminance order is the opposite,
                                     over all frames, as a fraction of those pairs */
    gp_seen seen;               /**< the print as a viewer sees it: the headline measures */
} gp_metrics;

#define GP_METRICS_INIT                                                                            \
    {                                                                                              \
        .size = sizeof(gp_metrics)                                                                 \
    }

/** The versioned form of GP_METRICS_INIT: sets the first `size` bytes of *x to the
 * defaults and its size to `size`; pass sizeof *x. GP_ERR_INVALID_ARG for NULL or a size
 * that covers no field or exceeds this library's. */
GP_API gp_status gp_metrics_init(gp_metrics *x, size_t size);

/** Wall-clock seconds of the stages of gp_optimize or gp_evaluate. */
typedef struct gp_timing {
    double setup;    /**< key, initial exposures, the colour table, the nearest-neighbour index */
    double ink;      /**< all ink steps */
    double exposure; /**< all exposure steps (and objectives) */
    double inkmap;   /**< filling the ink map from the solved colours */
    double metrics;  /**< the final measures on every pixel */
    double total;    /**< the whole call */
    double frames;   /**< moving the frames to where the print shows them (move_frames) */
} gp_timing;

/** One iteration of the optimization, after its ink and exposure steps. */
typedef struct gp_iteration {
    size_t size;             /**< sizeof(gp_iteration), set by GP_ITERATION_INIT */
    double objective;        /**< Eq. 1: the sum of squared errors over pixels, frames and
                                  channels (on the colour table's cells in the fast path) */
    double rmse;             /**< sqrt(objective / (pixels * frames * 3)) */
    const double *exposures; /**< frames values, in stops. Borrowed from the solution. */
} gp_iteration;

#define GP_ITERATION_INIT                                                                          \
    {                                                                                              \
        .size = sizeof(gp_iteration)                                                               \
    }

/** The versioned form of GP_ITERATION_INIT: sets the first `size` bytes of *x to the
 * defaults and its size to `size`; pass sizeof *x. GP_ERR_INVALID_ARG for NULL or a size
 * that covers no field or exceeds this library's. */
GP_API gp_status gp_iteration_init(gp_iteration *x, size_t size);

/** The result of gp_optimize or gp_evaluate: an ink map, exposures, measures. */
typedef struct gp_solution gp_solution;

/**
 * Optimizes the ink map and the exposures of `image` for a gamut and its appearance table under
 * a viewing (gp_appearance_compute of the same gamut). `config` NULL: the defaults. Progress is
 * reported once per iteration (stage "optimize"); a cancel gives GP_ERR_CANCELLED. The final
 * measures are computed on every pixel's printed ink against its own target.
 * Errors: GP_ERR_INVALID_ARG (bad config, a table of another gamut), GP_ERR_LIMIT, GP_ERR_NOMEM,
 * GP_ERR_CANCELLED. Owned: gp_solution_destroy. Not thread-safe on one context.
 */
GP_API gp_status gp_optimize(gp_ctx *ctx, const gp_image *image, const gp_gamut *gamut,
                             const gp_appearance *appearance, const gp_optimize_config *config,
                             gp_solution **out);

/**
 * Where the rows of a streamed print come from and go (gp_optimize_rows, gp_evaluate_rows): rows
 * [y0, y0 + rows) top to bottom, of linear Rec.709 float RGB (3 floats a pixel) or of inks (4
 * bytes a pixel: r, g, b, w). Each pass asks for the rows in order, from row 0; a print reads
 * the image twice. A callback returns GP_OK, or an error it has reported on the context (it is
 * passed up unchanged). gp_image_reader_read and the ink map reader and writer fit these.
 */
typedef gp_status (*gp_read_rows_fn)(void *user, int32_t y0, int32_t rows, float *rgb);
typedef gp_status (*gp_read_inks_fn)(void *user, int32_t y0, int32_t rows, uint8_t *inks);
typedef gp_status (*gp_write_inks_fn)(void *user, int32_t y0, int32_t rows, const uint8_t *inks);

/**
 * gp_optimize for an image of width x height read in rows (docs/design.md, "Two passes"): pass 1
 * gathers the image's statistics and colour table, the optimization runs on the table, and pass 2
 * reads the rows again, writes the inks through `write` strip by strip and measures the print.
 * Memory is the table and a few strips, never the image; the result is bit for bit that of
 * gp_optimize on the same image in memory. The solution holds no ink map (gp_solution_inkmap is
 * NULL). Errors: those of gp_optimize and of the callbacks; GP_ERR_BAD_INPUT if the second reading
 * differs from the first.
 */
GP_API gp_status gp_optimize_rows(gp_ctx *ctx, int32_t width, int32_t height, gp_read_rows_fn read,
                                  void *read_user, const gp_gamut *gamut,
                                  const gp_appearance *appearance, const gp_optimize_config *config,
                                  gp_write_inks_fn write, void *write_user, gp_solution **out);

/**
 * gp_evaluate for an image and an ink map of width x height read in rows (two passes each).
 * The solution holds no ink map.
 */
GP_API gp_status gp_evaluate_rows(gp_ctx *ctx, int32_t width, int32_t height, gp_read_rows_fn read,
                                  void *read_user, gp_read_inks_fn read_inks, void *inks_user,
                                  const gp_gamut *gamut, const gp_appearance *appearance,
                                  const double *exposures, gp_solution **out);

/**
 * Scores an ink map against `image` (same size) under a gamut and appearance table: the
 * exposures are `exposures` (frames values, copied) or, if NULL, fitted to the ink map alone by
 * the exact least-squares fit with the clamp, frame by frame, over the pixels grouped by colour
 * cell (1/4 stop) and ink, each group at its mean (docs/seen.md). The solution has no iterations
 * and a copy of the ink map. Errors: GP_ERR_INVALID_ARG (sizes differ, non-finite exposures),
 * GP_ERR_NOMEM. Owned: gp_solution_destroy.
 */
GP_API gp_status gp_evaluate(gp_ctx *ctx, const gp_image *image, const gp_gamut *gamut,
                             const gp_appearance *appearance, const gp_inkmap *inkmap,
                             const double *exposures, gp_solution **out);

GP_API void gp_solution_destroy(gp_solution *solution);
/** The ink map (NULL for gp_optimize_rows and gp_evaluate_rows). Borrowed. */
GP_API const gp_inkmap *gp_solution_inkmap(const gp_solution *solution);
/** The size of the image printed or scored. */
GP_API int32_t gp_solution_width(const gp_solution *solution);
GP_API int32_t gp_solution_height(const gp_solution *solution);
/** The number of frames T. */
GP_API int gp_solution_frames(const gp_solution *solution);
/** The final exposures s(t) in stops, T values. Borrowed. */
GP_API const double *gp_solution_exposures(const gp_solution *solution);
/** The key of the image, exp(mean log(1e-5 + Y)) (Dong 2012, Eq. 3). */
GP_API double gp_solution_key(const gp_solution *solution);
/** The measures of the final ink map. Borrowed. */
GP_API const gp_metrics *gp_solution_metrics(const gp_solution *solution);
/** The viewing whose frames the print was measured at when gp_optimize_config.move_frames was
 * set (its frames listed where the print shows them, frames_where_shown 1), else NULL.
 * Borrowed. */
GP_API const gp_viewing_config *gp_solution_moved_viewing(const gp_solution *solution);
/** The stage timings. Borrowed. */
GP_API const gp_timing *gp_solution_timing(const gp_solution *solution);
/** The method's name: "default", "paper" or "eval". Borrowed (static). */
GP_API const char *gp_solution_method(const gp_solution *solution);
/** The configuration gp_optimize ran with (GP_OPTIMIZE_INIT for gp_evaluate). Borrowed. */
GP_API const gp_optimize_config *gp_solution_config(const gp_solution *solution);
/** 1 if gp_evaluate was given exposures, 0 if it fitted them or for gp_optimize. */
GP_API int gp_solution_exposures_given(const gp_solution *solution);
/** The number of iterations run (0 for gp_evaluate). */
GP_API int gp_solution_iteration_count(const gp_solution *solution);
/** Iteration i, 0-based, into the fields `out`'s size covers (GP_ITERATION_INIT);
 * GP_ERR_INVALID_ARG if out of range. */
GP_API gp_status gp_solution_iteration(const gp_solution *solution, int i, gp_iteration *out);
/** The index of the iteration whose state was kept (the lowest objective); -1 if none. */
GP_API int gp_solution_best_iteration(const gp_solution *solution);

/**
 * The initial exposures (see gp_init_rule) and the key of `image`, frames values into
 * `exposures`. An image with no pixel above 0 gets 0 stops everywhere (with a warning).
 * Errors: GP_ERR_INVALID_ARG.
 */
GP_API gp_status gp_exposures_initial(gp_ctx *ctx, const gp_image *image, int frames,
                                      gp_init_rule rule, double percentile, double *exposures,
                                      double *key);

/**
 * The measures of an ink map against `image` at the given exposures (gp_solution_metrics of
 * gp_evaluate holds the same), into the fields `out`'s size covers (GP_METRICS_INIT).
 * Errors: GP_ERR_INVALID_ARG, GP_ERR_NOMEM.
 */
GP_API gp_status gp_metrics_compute(gp_ctx *ctx, const gp_image *image, const gp_gamut *gamut,
                                    const gp_appearance *appearance, const gp_inkmap *inkmap,
                                    const double *exposures, gp_metrics *out);

#ifdef __cplusplus
}
#endif

#endif /* GLOSSPRINT_OPTIMIZE_H */
