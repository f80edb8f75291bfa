/* SPDX-License-Identifier: MIT */
/*
 * What the fit's files share (fit.c, fit_ward.c, fit_markers.c, fit_sample.c, fit_synth.c): the
 * observation geometry, the Ward fits, the markers' homography, the patch sampler and the
 * synthetic photographs the tests and the round-trip bench make. Private to the library.
 */
#ifndef GP_CALIBRATION_FIT_INTERNAL_H
#define GP_CALIBRATION_FIT_INTERNAL_H

#include "internal.h"
#include "image/image.h"

#include <stdbool.h>

/* The most photographs one fit takes (the per-channel fits keep their scratch on the stack). */
#define GP__FIT_MAX_PHOTOS GP_FIT_MAX_PHOTOS

/* ---- geometry and the Ward fits (fit_ward.c) ---- */

/* One observation's geometry, reduced to what the Ward model needs: the measured radiance over
 * the light's irradiance is a rho_d + b rho_s exp(-tan2 / alpha^2) / alpha^2, with
 * a = cos(ti) / pi and b = cos(ti) / (4 pi sqrt(cos(ti) cos(to))). */
typedef struct gp__fit_geom {
    double a, b, tan2;
} gp__fit_geom;

/* The geometry of unit directions l (to the light) and v (to the camera) about the normal
 * (0, 0, 1); false when either is at or below the surface. */
bool gp__fit_geom_from(const double l[3], const double v[3], gp__fit_geom *out);
/* The unit direction at signed polar angle theta (degrees) in the x-z plane, as the viewing's
 * angles are (src/viewing.c). */
void gp__fit_polar(double theta_deg, double d[3]);
/* The model's value a rho_d + b rho_s lobe for one channel's parameters. */
double gp__fit_geom_eval(const gp__fit_geom *g, double rho_d, double rho_s, double alpha);

/* One channel's fitted parameters. */
typedef struct gp__ward_channel_fit {
    double rho_d, rho_s, alpha;
    double rms; /* root mean square of the weighted residuals (1: as large as the noise) */
    int used;   /* observations used */
} gp__ward_channel_fit;

/* Fits (rho_d, rho_s, alpha) of one channel to n <= GP__FIT_MAX_PHOTOS observations y[i] with
 * standard errors sigma[i] (an observation with sigma not finite and > 0 is left out): a grid
 * over alpha with the two albedos by non-negative least squares, then MINPACK's lmder on the
 * logarithms of the three parameters (so they stay positive) with the analytic Jacobian.
 * False when fewer than 3 observations are usable. No allocation, no state: thread-safe. */
bool gp__ward_fit_channel(const gp__fit_geom *g, const double *y, const double *sigma, int n,
                          gp__ward_channel_fit *out);

/* The references of a chart seen in `photos` photographs: per photo p and channel c, the mean
 * radiance y[p * 3 + c] and its standard error sigma[p * 3 + c] (not finite: not seen). */
typedef struct gp__fit_reference_obs {
    const double *y, *sigma;
} gp__fit_reference_obs;

/* One reference block seen in one photo, with its own geometry (a close camera sees each
 * block from its own direction). */
typedef struct gp__fit_block_obs {
    int kind;     /* 0: white ink, 1: bare metal */
    int photo;    /* its index */
    double at[2]; /* its centre, page pixels */
    gp__fit_geom geom;
    double y[3], sigma[3]; /* per channel; sigma not finite: not seen */
} gp__fit_block_obs;

/*
 * The photographs' exposure scales, anchored on the reference blocks: the white ink's and the
 * bare metal's Ward parameters (per channel) and one scale per photo other than the first
 * (whose scale is 1) fitted jointly by lmder, so that y = scale[p] * model. The white alone
 * would not do: a scale per photo can bend any one lobe into another, but not two lobes of
 * different roughness at once (docs/calibration.md, "Exposures"). The seed is fitted to
 * `white` and `metal` seen at geom[p]; the joint solve to them too, or, when nblocks > 0, to
 * the blocks one by one, each at its own geometry. scale[0 .. photos) out.
 * Errors: GP_ERR_BAD_INPUT (a photo sees neither reference; `names` names it),
 * GP_ERR_NOMEM.
 */
gp_status gp__fit_scales(gp_ctx *ctx, const gp__fit_geom *geom, int photos,
                         const gp__fit_reference_obs *white, const gp__fit_reference_obs *metal,
                         const gp__fit_block_obs *blocks, size_t nblocks, const char *const *names,
                         double *scale, gp_ward *white_out, gp_ward *metal_out);

/* ---- homographies and markers (fit_markers.c) ---- */

/* Photo coordinates are pixel edges, as the chart's page coordinates are: pixel (i, j) spans
 * [i, i + 1) x [j, j + 1), its centre at (i + 0.5, j + 0.5). h is row-major, (u, v, 1) ~ h (x,
 * y, 1). */

/* Maps (x, y) through h; false at the line at infinity. */
bool gp__homography_apply(const double h[9], double x, double y, double *u, double *v);
/* The inverse of h; false if h is singular. */
bool gp__homography_invert(const double h[9], double inv[9]);
/* The homography taking src[i] to dst[i] (n >= 4) in least squares, by the normalized DLT;
 * false if the points are degenerate. */
bool gp__homography_fit(size_t n, const double (*src)[2], const double (*dst)[2], double h[9]);

/* One page's markers (borrowed from its chart). */
typedef struct gp__fit_page_markers {
    const gp_chart_marker *markers;
    size_t count;
} gp__fit_page_markers;

/* Where a photo shows the chart. */
typedef struct gp__fit_pose {
    int page;            /* the page whose markers the photo shows (most of its found ids) */
    int markers;         /* of them found */
    int markers_on_page; /* on the page */
    double h[9];         /* page pixels to photo pixels */
    double rms_px;       /* the markers' corners' reprojection error, photo pixels */
} gp__fit_pose;

/* A planar pose from a homography (Zhang 2000, Sec. 3.1): with K = [f 0 cx; 0 f cy; 0 0 1]
 * (f, cx, cy in photo pixels; cx, cy the photo's centre in pixel-edge coordinates), K^-1 h =
 * s [r1 r2 t], s taken so that r1 and r2 are unit on average and the page lies in front of the
 * camera; r1 and r2 orthonormalized symmetrically. The camera's centre -R^T t out, in page
 * pixels in the page's frame (x along its rows, y down its columns, z into the print: a camera
 * in front of the print has centre[2] < 0). False if h is degenerate. */
bool gp__fit_pose_from_homography(const double h[9], double f, double cx, double cy,
                                  double centre[3]);

/* Finds the markers of any of `page_count` pages in a photo and the homography from that
 * page to the photo. Errors: GP_ERR_BAD_INPUT (fewer than min_markers found, naming `name`),
 * GP_ERR_NOMEM. */
gp_status gp__fit_find_markers(gp_ctx *ctx, const gp_image *photo, const char *name,
                               const gp__fit_page_markers *pages, int page_count, int min_markers,
                               gp__fit_pose *pose);

/* ---- the patch sampler (fit_sample.c) ---- */

/* What gp__fit_sample measured over one rectangle of the page. */
typedef struct gp__fit_sample {
    double mean[3];    /* the robust mean per channel (the trimmed mean) */
    double stderr_[3]; /* its standard error */
    int used;          /* pixels averaged */
    int clipped;       /* pixels left out as clipped or saturated */
} gp__fit_sample;

/* Scratch for gp__fit_sample, one per thread: capacity pixels of three channels. */
typedef struct gp__fit_scratch {
    double *v[3];
    size_t capacity;
} gp__fit_scratch;

/* The fraction of each side of a patch that is sampled, centred (away from its edges, where
 * the print's registration and the camera's blur mix neighbours). */
#define GP__FIT_INNER 0.6
/* The fraction of the sorted samples dropped at each end before the mean. */
#define GP__FIT_TRIM 0.1

/* Samples the photo over the page rectangle [x0, x1) x [y0, y1) (page pixels) through the
 * homography h (page to photo): every photo pixel whose centre maps inside it, at most
 * scratch->capacity (a regular subset beyond), less those with a channel at or above
 * clip_level, and their per-channel trimmed means. No allocation: thread-safe. */
void gp__fit_sample_rect(const gp_image *photo, const double h[9], const double h_inv[9], double x0,
                         double y0, double x1, double y1, double clip_level,
                         gp__fit_scratch *scratch, gp__fit_sample *out);
/* qsort's order of doubles (NaN last is not needed: none are sorted). */
int gp__fit_cmp_double(const void *a, const void *b);
/* The level at which a photo counts as clipped: just under its largest value in any channel
 * (a merged HDR file holds its saturated pixels at its largest value). */
double gp__fit_clip_level(const gp_image *photo);

/* ---- synthetic photographs (fit_synth.c), for the tests and the round-trip bench ---- */

/* One synthetic photograph. */
typedef struct gp__synth_config {
    double light[3], view[3]; /* unit directions to the light and the camera, print frame */
    bool close;               /* view ignored: each point seen from camera (a close camera) */
    double camera[3];         /* the camera's centre, print frame in page pixels: (x, -y, z) */
    double h[9];              /* page pixels to photo pixels */
    int32_t width, height;    /* the photo */
    double exposure;          /* the photo's scale on radiance per unit irradiance */
    double photons;           /* photon noise: variance value / photons (0: none) */
    double read_noise;        /* its standard deviation, in the photo's units */
    double clip_fraction;     /* pixels held at the photo's clip value */
    double blur_px;           /* a Gaussian blur's sigma in photo pixels (0: none) */
    double background;        /* radiance outside the page */
    uint64_t seed;            /* the noise's */
    int supersample;          /* samples per pixel side, 1 to 8 */
} gp__synth_config;

/* The homography of a pinhole camera looking at the page's centre from 3 diagonals away,
 * the page turned by rotate_deg in its plane and tilted by tilt_deg about its x axis, filling
 * `fill` of the photo's shorter side at no tilt. */
void gp__synth_camera(int32_t page_w, int32_t page_h, int32_t photo_w, int32_t photo_h,
                      double tilt_deg, double rotate_deg, double fill, double h[9]);
/* A pinhole camera at `distance` page diagonals from the page's centre in the unit direction
 * `view` (print frame), looking at the centre, turned by roll_deg about its axis, its focal
 * length such that the page's corner farthest from the photo's centre is `fill` of the way to
 * the photo's edge: the homography h (page pixels to photo pixels), the camera's
 * centre (print frame, page pixels; see gp__synth_config) and the focal length in photo pixels
 * out. */
void gp__synth_camera_at(int32_t page_w, int32_t page_h, int32_t photo_w, int32_t photo_h,
                         const double view[3], double distance, double roll_deg, double fill,
                         double h[9], double camera[3], double *focal_px);
/* Renders a photograph of `page` printed with `truth`. Errors: GP_ERR_INVALID_ARG, GP_ERR_LIMIT,
 * GP_ERR_NOMEM. Owned: gp_image_destroy. */
gp_status gp__synth_photo(gp_ctx *ctx, const gp_gamut *truth, const gp_inkmap *page,
                          const gp__synth_config *cfg, gp_image **out);

/* A set of synthetic photographs of every page of a chart: the light scenario at the given
 * half angles, the camera at view_deg. */
typedef struct gp__synth_set {
    int photos;             /* per page */
    const double *half_deg; /* photos half angles */
    double view_deg;        /* the camera's angle (the light scenario's view) */
    double tilt_fraction;   /* the homography's tilt is this fraction of view_deg (1: true) */
    double scale;           /* photo pixels per page pixel, about */
    double photons;         /* photon noise at exposure 1 (see gp__synth_config) */
    double read_noise;      /* at exposure 1 */
    double clip_fraction;
    double blur_px;
    int supersample;
    int half_float; /* 1: the EXR files in half floats */
    uint64_t seed;
    double distance;    /* a close camera at this many page diagonals (0: a distant camera); the
                           geometry file gives its focal length, in mm with a 36 mm sensor in the
                           even photos, in pixels in the odd ones, and geometry-distant.json the
                           same photos without it */
    double spot_spread; /* a close camera's photo i puts its half angle at the point this
                           fraction of the grid's width and height from the grid's centre,
                           toward a corner (i % 5 = 0, 1, 2, 3: top left, top right, bottom
                           left, bottom right), or at the centre (i % 5 = 4, or 0 here) */
} gp__synth_set;

/* The set the round trips use (docs/calibration.md, "Accuracy"): `photos` of the half angles
 * `half_deg`, the camera at 45 degrees through a true perspective at 1.1 photo pixels per page
 * pixel, photon noise of 2e5 photo-electrons at exposure 1 and read noise 1e-4, 1% of the pixels
 * clipped, 2 x 2 samples per pixel, float files. */
void gp__synth_set_default(gp__synth_set *set, const double *half_deg, int photos);
/* Writes DIR/photo-PAGE-NN.exr for each page and photo (exposures 2^-2 to 2^2, each camera
 * turned a little) and DIR/geometry.json (with a close camera, DIR/geometry-distant.json too).
 * Errors: GP_ERR_INVALID_ARG, GP_ERR_IO, GP_ERR_NOMEM. */
gp_status gp__synth_chart_photos(gp_ctx *ctx, const gp_chart *chart, const gp_gamut *truth,
                                 const gp__synth_set *set, const char *dir);
/* The appearance error of `fit` against `truth` (the same grid) under the default viewing
 * (GP_VIEWING_INIT): per sample, the norm of the difference of its normalized appearances over
 * frames and channels relative to the truth's norm; its median, 95th percentile and largest. */
gp_status gp__fit_compare(gp_ctx *ctx, const gp_gamut *truth, const gp_gamut *fit, double *median,
                          double *p95, double *worst);

/* ---- the geometry file (fit_report.c) ---- */

/* gp_fit_geometry_read on a file in memory (`name` in messages), for the fuzz target. */
gp_status gp__fit_geometry_parse(gp_ctx *ctx, const char *name, const uint8_t *data, size_t size,
                                 const char *const *paths, int count, gp_fit_photo *out);

/* ---- the result (fit.c; its report in fit_report.c) ---- */

/* What the fit knows of one photo. */
typedef struct gp__fit_photo_info {
    char *path;
    double light[3], view[3]; /* unit; view from the chart's centre (the pose's, if close) */
    bool close;               /* the view model: the pose's camera, else a distant one */
    double given[3];          /* the geometry file's camera direction (unit) */
    double camera[3];         /* close: the camera's centre, print frame (x, -y, -z) in page px */
    double focal_px;          /* close: the focal length used */
    double pose_deg;          /* close: degrees between the pose's direction and `given` */
    double half_range[2];     /* close: the least and largest half angle over the patches */
    int32_t page_w, page_h;   /* close: its page's size in pixels */
    double half_deg;          /* the half vector's angle from the normal (at the centre) */
    int page, markers, markers_on_page;
    double rms_px;    /* the markers' reprojection error */
    double scale;     /* the exposure scale, in the gamut's unit */
    uint64_t clipped; /* pixels left out */
    size_t patches;   /* patches sampled */
} gp__fit_photo_info;

struct gp_fit_result {
    gp_ctx *ctx;
    gp_gamut *gamut;
    gp_fit_config config;
    int photos;
    size_t combinations;
    gp__fit_photo_info *info; /* photos */
    float *mean, *se;         /* photos x combinations x 3 samples; freed after the fit */
    float *residual;          /* per combination */
    uint16_t *used;           /* per combination: the fewest photos any channel used */
    gp_ward white, metal;     /* the references' fits, in the gamut's unit */
    uint64_t clipped;
    double mm_per_px; /* the chart's page pixel in mm */
    char *separation; /* the chart's recorded separation, JSON (NULL: none) */
};

/* gp_fit_run, with the check that the layout's white and metal patches look like its
 * reference blocks left out when !layout_checked (for the test that measures how much worse a
 * close camera's photos fit as a distant rig's, which that check refuses). */
gp_status gp__fit_run(gp_ctx *ctx, const gp_chart *chart, const gp_fit_photo *photos, int count,
                      const gp_fit_config *config, bool layout_checked, gp_fit_result **out);

/* One observation's geometry for photo `info` at page point (x, y) (page pixels): the photo's
 * light, and its camera's direction (a distant camera) or the direction from the point to the
 * camera's centre (a close one). False if either is at or below the print. */
bool gp__fit_geom_at(const gp__fit_photo_info *info, double x, double y, gp__fit_geom *out);

#endif /* GP_FIT_INTERNAL_H */
