/* SPDX-License-Identifier: MIT */
/*
 * SSIM (ssim.c, Wang et al. 2004) with its Gaussian window, whole and in rows.
 */
#ifndef GP_MEASURE_SSIM_H
#define GP_MEASURE_SSIM_H

#include "internal.h"

#include <string.h>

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

/* SSIM of many pairs from few images: each image's filtered mean and mean square once
 * (gp__ssim_reference, into ref of gp__ssim_reference_floats), then each pair x, y
 * (gp__ssim_between, which filters only their product: the mean of the map as gp__ssim_with
 * gives it, the same bits). work holds gp__ssim_between_floats for either. Single-threaded:
 * for many small images on many threads. */
size_t gp__ssim_reference_floats(int32_t width, int32_t height);
size_t gp__ssim_between_floats(int32_t width, int32_t height);
void gp__ssim_reference(const float *x, int32_t width, int32_t height, float *work, float *ref);
double gp__ssim_between(const float *xref, const float *x, const float *yref, const float *y,
                        int32_t width, int32_t height, float *work);

/* SSIM in rows, for images that come in strips: the window's weights, one row's five products
 * filtered along the row (out[m * plane + c]; buf holds 5 (width + 2 radius) floats), and the
 * SSIM map of one row from the filtered rows r - radius .. r + radius (mirrored at the image's
 * edges; each with its five planes `plane` apart; acc holds 5 width floats). */
#define GP__SSIM_TAPS (2 * GP__SSIM_RADIUS + 1)

/* An index mirrored into [0, n): d c b a | a b c d (scipy.ndimage's 'reflect'), as the window
 * sees the image's edges. */
int32_t gp__ssim_mirror(int32_t i, int32_t n);
void gp__ssim_window(float w[GP__SSIM_TAPS]);
void gp__ssim_filter_row(const float *x, const float *y, int32_t width, const float *w, float *buf,
                         float *out, size_t plane);
void gp__ssim_map_row(const float *const rows[GP__SSIM_TAPS], size_t plane, int32_t width,
                      const float *w, float *acc, float *out);

#endif /* GP_MEASURE_SSIM_H */
