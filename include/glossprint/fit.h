/* SPDX-License-Identifier: MIT */
/*
 * The calibration fit (docs/calibration.md): photographs of a printed chart (gp_chart) under
 * known light and camera directions, fitted back into a gamut, one isotropic Ward lobe per
 * combination and channel as Dong et al. (2012, Sec. 3.1) fitted their measured swatches.
 * Included by glossprint.h; do not include on its own.
 *
 * The print's frame: x along the page's rows (to the right as the chart is drawn), y up the
 * page, z out of the print. Directions are unit vectors (any length is normalized) from the
 * print toward the light and toward the camera. The light is far enough that one direction
 * holds for the whole chart. The camera is too (a distant rig) unless the photo gives its
 * focal length: then the markers' homography gives the camera's pose, and each patch is seen
 * from its own direction (docs/calibration.md, "A close camera").
 *
 * Thread safety: a gp_fit_result is immutable; gp_fit_run uses the context's threads.
 */
#ifndef GLOSSPRINT_FIT_H
#define GLOSSPRINT_FIT_H

#ifdef __cplusplus
extern "C" {
#endif

/** The most photographs one fit takes. */
#define GP_FIT_MAX_PHOTOS 64

/** One photograph and its geometry. */
typedef struct gp_fit_photo {
    const char *path; /**< a linear HDR image (OpenEXR, Radiance, PFM). Borrowed. */
    double light[3];  /**< toward the light, print frame */
    double view[3];   /**< toward the camera, print frame (from the chart's centre) */
    /** The camera's focal length in the photo's pixels; 0: none given (then focal_mm). */
    double focal_px;
    /** The lens's focal length in mm, with sensor_mm the sensor's width in mm, which the
     * photo's full width spans (an uncropped photo); 0: none given. With neither focal length,
     * the camera is distant: view holds for every patch. */
    double focal_mm, sensor_mm;
} gp_fit_photo;

/** How to fit. Initialize with GP_FIT_INIT, then change fields. */
typedef struct gp_fit_config {
    size_t size;               /**< sizeof(gp_fit_config), set by GP_FIT_INIT */
    int min_markers;           /**< markers a photo must show (default 3) */
    int min_photos;            /**< photographs of every page (default 6) */
    double mirror_deg;         /**< at least two photos of a page within this half angle
                                    (default 5: the metal's lobe is a few degrees wide) */
    double max_clipped;        /**< a patch with a larger fraction of its pixels clipped,
                                    the rest above half the clip level, saturates: the photo
                                    is refused (a reference block is left out). Default 0.5:
                                    a patch saturates as a whole in a merged HDR file, while
                                    hot pixels fall anywhere, and a patch seen at 45 degrees
                                    may have only about 10 pixels inside (2 of them clipped
                                    at random would be 20%) */
    double white_rho_d;        /**< the unit of the gamut: the white reference's mean rho_d
                                    (default 0.7, the virtual press's). Any unit gives the
                                    same appearance under every gp_normalize. */
    double relative_floor;     /**< a floor on each observation's relative error, for what
                                    the noise does not show (default 0.003) */
    const char *layout_name;   /**< names the chart's layout in messages (borrowed; NULL: none) */
    double pose_tolerance_deg; /**< with a focal length, the most degrees between the camera's
                                    direction the markers give (from the chart's centre) and
                                    the photo's `view` (default 10: a direction set by eye on
                                    a tripod is a few degrees off; a wrong focal length or a
                                    photo of another shot is tens) */
} gp_fit_config;

#define GP_FIT_INIT                                                                                \
    {                                                                                              \
        sizeof(gp_fit_config), 3, 6, 5.0, 0.5, 0.7, 0.003, NULL, 10.0                              \
    }

/** Sets *config to the defaults of GP_FIT_INIT. */
GP_API void gp_fit_config_init(gp_fit_config *config);

/** A fit's gamut and what its report says. */
typedef struct gp_fit_result gp_fit_result;

/**
 * Reads a geometry file (docs/calibration.md, "The geometry file") and gives each of the
 * `count` photo paths its directions: an entry matches a photo by its "file" (the path as
 * given, or its last component). Each entry has "light" and "camera" (3 numbers each), or a
 * "scenario" ("light": the camera at "view_angle_deg", default 45, the light moved; "tilt":
 * light and camera "separation_deg" apart, default 45, the print turned) and "half_angle_deg";
 * and optionally the camera's focal length: "focal_length_px" (in the photo's pixels), or
 * "focal_length_mm" with "sensor_width_mm" (the sensor's width, which the uncropped photo's
 * width spans). out[i].path = paths[i]. Errors: GP_ERR_IO, GP_ERR_BAD_INPUT (not JSON, a bad entry,
 * a photo without an entry, each naming the file and the entry), GP_ERR_NOMEM.
 */
GP_API gp_status gp_fit_geometry_read(gp_ctx *ctx, const char *path, const char *const *paths,
                                      int count, gp_fit_photo *out);

/**
 * Fits the chart's gamut to the photographs: each photo's markers give its page and
 * homography, each patch's inner 60% is sampled (trimmed mean; clipped pixels left out and
 * counted), the photos' exposures are tied together on the white and metal reference blocks,
 * and each combination's channels get (rho_d, rho_s, alpha) by MINPACK's lmder. A photo with
 * a focal length gets its camera's pose from the homography (H ~ K [r1 r2 t]), and each of its
 * patches and reference blocks its own view direction, hence half angle. Errors:
 * GP_ERR_INVALID_ARG, GP_ERR_IO, GP_ERR_BAD_INPUT (a photo with too few markers, saturated
 * patches, a pose more than pose_tolerance_deg from the photo's camera direction, too few photos or
 * half angles for a page, each naming the photo or page; a layout whose white and metal patches do
 * not look like its reference blocks), GP_ERR_NOMEM, GP_ERR_CANCELLED (progress "fit"). Owned:
 * gp_fit_result_destroy.
 */
GP_API gp_status gp_fit_run(gp_ctx *ctx, const gp_chart *chart, const gp_fit_photo *photos,
                            int count, const gp_fit_config *config, gp_fit_result **out);
/** Destroys a result. NULL is a no-op. */
GP_API void gp_fit_result_destroy(gp_fit_result *result);

/** The fitted gamut, on the chart's levels. Borrowed. */
GP_API const gp_gamut *gp_fit_result_gamut(const gp_fit_result *result);
/** Combination k's residual: the root mean square over its channels and photos of the
 * residuals in units of their standard errors (about 1 when the model fits to the noise). */
GP_API double gp_fit_result_residual(const gp_fit_result *result, size_t k);
/** Photo i's exposure scale (relative to the first photo's, in the gamut's unit). */
GP_API double gp_fit_result_scale(const gp_fit_result *result, int i);
/** The pixels left out of the samples as clipped, over all photos. */
GP_API uint64_t gp_fit_result_clipped(const gp_fit_result *result);

/**
 * Writes the fit report JSON (docs/calibration.md, "The fit report"): per photo its page,
 * markers, view model (distant, or the pose with its camera position), half angle, exposure
 * scale and clipped samples; the half angles covered; the
 * residual per combination; the references' fits; and `layout_path`'s recorded separation
 * (NULL: none recorded). Atomic. Errors: GP_ERR_IO, GP_ERR_BAD_INPUT (the layout), GP_ERR_NOMEM.
 */
GP_API gp_status gp_fit_report_write(gp_ctx *ctx, const gp_fit_result *result,
                                     const char *layout_path, const char *path);

/**
 * Warns when a job is separated with other settings than the chart its gamut was measured on:
 * reads the fit report beside `gamut_path` (GAMUT.csv -> GAMUT.json, as `glossprint fit` writes
 * it) and, where it records the chart's separation (`glossprint chart --separate`), compares
 * the press profile, ink profile, white's name, intent, black-point compensation and ink limit
 * with `job`'s, and sends one warning naming every difference. Returns how many differ; 0
 * without a fit report or a recorded separation (a gamut measured elsewhere), which is said
 * nowhere. Never fails.
 */
GP_API int gp_fit_separation_check(gp_ctx *ctx, const char *gamut_path,
                                   const gp_separate_config *job);

#ifdef __cplusplus
}
#endif

#endif /* GLOSSPRINT_FIT_H */
