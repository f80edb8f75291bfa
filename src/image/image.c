/* SPDX-License-Identifier: MIT */
/* The image: creation under limits, repair of non-finite pixels, statistics, resizing. */
#include "internal.h"
#include "checked.h"
#include "image/image.h"

#include <float.h>
#include <math.h>
#include <string.h>

gp_status
gp__image_new(gp_ctx *ctx, const char *path, int64_t width, int64_t height, gp_image **out)
{
    *out = NULL;
    gp_status st = gp__ctx_check_image(ctx, path, width, height);
    if (st != GP_OK)
        return st;
    gp_image *img = gp__calloc_array(ctx, 1, sizeof *img);
    if (!img)
        return ctx->last_status;
    img->ctx = ctx;
    img->width = (int32_t)width;
    img->height = (int32_t)height;
    img->rgb = gp__calloc_array(ctx, (size_t)width * (size_t)height, 3 * sizeof(float));
    if (!img->rgb) {
        gp__free(ctx, img);
        return ctx->last_status;
    }
    *out = img;
    return GP_OK;
}

gp_status
gp__image_rows(void *image, int32_t y0, int32_t rows, float *rgb)
{
    const gp_image *im = image;
    memcpy(rgb, im->rgb + (size_t)y0 * (size_t)im->width * 3,
           (size_t)rows * (size_t)im->width * 3 * sizeof(float));
    return GP_OK;
}

gp_status
gp_image_create(gp_ctx *ctx, int32_t width, int32_t height, gp_image **out)
{
    if (!out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_image_create: out is NULL")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (width <= 0 || height <= 0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_image_create: invalid size %dx%d",
                        (int)width, (int)height);
    return gp__image_new(ctx, NULL, width, height, out);
}

void
gp_image_destroy(gp_image *image)
{
    if (!image)
        return;
    gp_ctx *ctx = image->ctx;
    gp__free(ctx, image->rgb);
    gp__free(ctx, image);
}

int32_t
gp_image_width(const gp_image *image)
{
    return image->width;
}

int32_t
gp_image_height(const gp_image *image)
{
    return image->height;
}

float *
gp_image_pixels(gp_image *image)
{
    return image->rgb;
}

const float *
gp_image_pixels_const(const gp_image *image)
{
    return image->rgb;
}

const gp_image_info *
gp_image_get_info(const gp_image *image)
{
    return &image->info;
}

void
gp__channel_max(const float *p, size_t pixels, float max[3])
{
    for (size_t i = 0; i < pixels * 3; i++) {
        float v = p[i];
        if (isfinite(v) && v > max[i % 3])
            max[i % 3] = v;
    }
}

bool
gp__has_posinf(const float *p, size_t pixels)
{
    for (size_t i = 0; i < pixels * 3; i++)
        if (isinf(p[i]) && p[i] > 0)
            return true;
    return false;
}

void
gp__repair_samples(float *p, size_t pixels, const float max[3], uint64_t counts[3])
{
    for (size_t i = 0; i < pixels * 3; i++) {
        float v = p[i];
        if (isnan(v)) {
            p[i] = 0.0f;
            counts[0]++;
        } else if (isinf(v) && v > 0) {
            p[i] = max[i % 3];
            counts[1]++;
        } else if (v < 0) {
            p[i] = 0.0f;
            counts[2]++;
        }
    }
}

void
gp__image_repair(gp_image *image, const char *path)
{
    size_t n = (size_t)image->width * (size_t)image->height;
    float channel_max[3] = {0.0f, 0.0f, 0.0f};
    uint64_t counts[3] = {0, 0, 0};
    gp__channel_max(image->rgb, n, channel_max);
    gp__repair_samples(image->rgb, n, channel_max, counts);
    image->info.repaired_nan += counts[0];
    image->info.repaired_posinf += counts[1];
    image->info.repaired_negative += counts[2];
    if (counts[0] || counts[1] || counts[2])
        gp__warn(image->ctx, path, "repaired %llu NaN, %llu +Inf and %llu negative samples",
                 (unsigned long long)counts[0], (unsigned long long)counts[1],
                 (unsigned long long)counts[2]);
}

double
gp_luminance(const float rgb[3])
{
    return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
}

/* Area-average weight of source interval [a, b) against destination cell edges. */
static void
resize_axis(int32_t src_n, int32_t dst_n, int32_t i, double *lo, double *hi)
{
    double scale = (double)src_n / (double)dst_n;
    *lo = i * scale;
    *hi = (i + 1) * scale;
}

gp_status
gp_image_resize(gp_ctx *ctx, const gp_image *src, int32_t width, int32_t height, gp_image **out)
{
    if (!ctx || !src || !out || width <= 0 || height <= 0)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_image_resize: bad arguments")
                   : GP_ERR_INVALID_ARG;
    gp_image *dst;
    gp_status st = gp__image_new(ctx, NULL, width, height, &dst);
    if (st != GP_OK)
        return st;
    const int32_t sw = src->width, sh = src->height;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int32_t y = 0; y < height; y++) {
        for (int32_t x = 0; x < width; x++) {
            double acc[3] = {0, 0, 0}, wsum = 0;
            double x0, x1, y0, y1;
            resize_axis(sw, width, x, &x0, &x1);
            resize_axis(sh, height, y, &y0, &y1);
            if (x1 - x0 < 1.0 || y1 - y0 < 1.0) {
                /* Enlarging: bilinear on pixel centres. */
                double fx = (x + 0.5) * sw / (double)width - 0.5;
                double fy = (y + 0.5) * sh / (double)height - 0.5;
                fx = fx < 0 ? 0 : (fx > sw - 1 ? sw - 1 : fx);
                fy = fy < 0 ? 0 : (fy > sh - 1 ? sh - 1 : fy);
                int32_t ix = (int32_t)fx, iy = (int32_t)fy;
                int32_t ix1 = ix + 1 < sw ? ix + 1 : ix, iy1 = iy + 1 < sh ? iy + 1 : iy;
                double tx = fx - ix, ty = fy - iy;
                for (int c = 0; c < 3; c++) {
                    const float *r0 = src->rgb + ((size_t)iy * (size_t)sw) * 3;
                    const float *r1 = src->rgb + ((size_t)iy1 * (size_t)sw) * 3;
                    double top = r0[(size_t)ix * 3 + (size_t)c] * (1 - tx) +
                                 r0[(size_t)ix1 * 3 + (size_t)c] * tx;
                    double bot = r1[(size_t)ix * 3 + (size_t)c] * (1 - tx) +
                                 r1[(size_t)ix1 * 3 + (size_t)c] * tx;
                    acc[c] = top * (1 - ty) + bot * ty;
                }
                wsum = 1;
            } else {
                for (int32_t sy = (int32_t)y0; sy < sh && sy < y1; sy++) {
                    double wy = fmin(y1, sy + 1) - fmax(y0, sy);
                    for (int32_t sx = (int32_t)x0; sx < sw && sx < x1; sx++) {
                        double wgt = wy * (fmin(x1, sx + 1) - fmax(x0, sx));
                        const float *p = src->rgb + ((size_t)sy * (size_t)sw + (size_t)sx) * 3;
                        for (int c = 0; c < 3; c++)
                            acc[c] += wgt * p[c];
                        wsum += wgt;
                    }
                }
            }
            float *d = dst->rgb + ((size_t)y * (size_t)width + (size_t)x) * 3;
            for (int c = 0; c < 3; c++)
                d[c] = (float)(acc[c] / wsum);
        }
    }
    *out = dst;
    return GP_OK;
}

/* A strip of float RGB near this many bytes: a pass's buffers (about 60 bytes a pixel of a
 * strip, with the measures' ring) then stay near the same size whatever the image's width. */
#define STRIP_BYTES ((size_t)2 << 20)
#define STRIP_MIN 8

int32_t
gp__strip_rows(int32_t width, int32_t height, int frames)
{
    (void)frames;
    size_t w = (size_t)(width > 0 ? width : 1);
    size_t rows = STRIP_BYTES / (w * 3 * sizeof(float));
    if (rows < STRIP_MIN)
        rows = STRIP_MIN;
    return rows > (size_t)height ? (height > 0 ? height : 1) : (int32_t)rows;
}
