/* SPDX-License-Identifier: MIT */
/*
 * What the fit's files share (fit.c, fit_ward.c, fit_markers.c, fit_sample.c, fit_synth.c): the
 * observation geometry, the Ward fits, the markers' homography, the patch sampler and the
 * synthetic photographs the tests and the round-trip bench make. Private to the library.
 */
#ifndef GP_FIT_INTERNAL_H
#define GP_FIT_INTERNAL_H

#include "internal.h"

#include <stdbool.h>

/* The most photographs one fit takes (the per-channel fits keep their scratch on the stack). */
#define GP__FIT_MAX_PHOTOS 64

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

/*
 * The photographs' exposure scales, anchored on the reference blocks: the white ink's and the
 * bare metal's Ward parameters (per channel) and one scale per photo other than the first
 * (whose scale is 1) fitted jointly by lmder, so that y = scale[p] * model. The white alone
 * would not do: a scale per photo can bend any one lobe into another, but not two lobes of
 * different roughness at once (docs/calibration.md, "Exposures"). scale[0 .. photos) out.
 * Errors: GP_ERR_BAD_INPUT (a photo sees neither reference; `names` names it),
 * GP_ERR_NOMEM.
 */
gp_status gp__fit_scales(gp_ctx *ctx, const gp__fit_geom *geom, int photos,
                         const gp__fit_reference_obs *white, const gp__fit_reference_obs *metal,
                         const char *const *names, double *scale, gp_ward *white_out,
                         gp_ward *metal_out);

#endif /* GP_FIT_INTERNAL_H */
