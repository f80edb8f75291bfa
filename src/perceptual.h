/* SPDX-License-Identifier: MIT */
/*
 * Image measures as a person sees them: SSIM (Wang, Bovik, Sheikh and Simoncelli 2004) and
 * CIEDE2000 (Sharma, Wu and Dalal 2005) on CIELAB. Private to the library; never installed.
 */
#ifndef GP_PERCEPTUAL_H
#define GP_PERCEPTUAL_H

#include "internal.h"

/* SSIM's Gaussian window (Wang et al. 2004): sigma 1.5, cut at 3.5 sigma, 11 taps. */
#define GP__SSIM_RADIUS 5

/*
 * The SSIM map of two width x height images x and y (values in [0, 1], data range 1, K1 0.01,
 * K2 0.03, population covariances), the Gaussian moments taken with the image mirrored at its
 * edges (d c b a | a b c d), into map; *mean gets the mean of the map over the pixels at least
 * GP__SSIM_RADIUS from every edge (the whole map when the image is too small for that), as
 * scikit-image's structural_similarity(gaussian_weights=True, sigma=1.5,
 * use_sample_covariance=False, data_range=1) computes it. Errors: GP_ERR_NOMEM.
 */
gp_status gp__ssim(gp_ctx *ctx, const float *x, const float *y, int32_t width, int32_t height,
                   float *map, double *mean);

/* The working memory of gp__ssim, made once for many images of one size. */
typedef struct gp__ssim_scratch {
    int threads;
    size_t per_thread;
    float *rows; /* 5 n: the five products filtered along the rows */
    float *bufs; /* threads * per_thread */
} gp__ssim_scratch;

gp_status gp__ssim_scratch_create(gp_ctx *ctx, int32_t width, int32_t height,
                                  gp__ssim_scratch *out);
void gp__ssim_scratch_free(gp_ctx *ctx, gp__ssim_scratch *scratch);
/* gp__ssim with scratch of this size: returns the mean. */
double gp__ssim_with(const gp__ssim_scratch *scratch, const float *x, const float *y, int32_t width,
                     int32_t height, float *map);

/* CIELAB (D65 white, CIE 15) of linear Rec.709 RGB, clamped into [0, 1] first. */
void gp__lab_from_linear(const float rgb[3], double lab[3]);

/* The CIEDE2000 colour difference of two CIELAB colours (kL = kC = kH = 1). */
double gp__ciede2000(const double lab1[3], const double lab2[3]);

#endif /* GP_PERCEPTUAL_H */
