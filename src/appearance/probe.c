/* SPDX-License-Identifier: MIT */
/*
 * Light probes: a lat-long HDR image as the ambient light of a viewing (Dong 2012, Sec. 3.2).
 * Loading and scaling, nearest-pixel look-up, the cosine-weighted integral D(t) and the
 * specular integral S(alpha, t) of the Ward lobe (docs/design.md, "Rendering").
 *
 * The probe is piecewise constant over its pixels. S is estimated by stratified importance
 * sampling of the lobe's half vector; the brightest pixels (a sun, a lamp), which a few
 * thousand samples would hit by chance or not at all, are taken out of the sampled image and
 * summed exactly, pixel by pixel, for every lobe wider than a few pixels.
 */
#include "internal.h"
#include "appearance/probe.h"
#include "image/image.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* How the context frees the probe image it keeps (gp_ctx_destroy). */
static void
free_probe_image(void *image)
{
    gp_image_destroy(image);
}

gp_status
gp__probe_image_cached(gp_ctx *ctx, const char *path, const gp_image **out)
{
    *out = NULL;
    if (ctx->probe_image && strcmp(ctx->probe_path, path) == 0) {
        *out = ctx->probe_image;
        return GP_OK;
    }
    char *copy = gp__strdup(ctx, path);
    if (!copy)
        return ctx->last_status;
    gp_image *img;
    gp_status st = gp_image_read(ctx, path, &img);
    if (st != GP_OK) {
        gp__free(ctx, copy);
        return st;
    }
    if (ctx->probe_image)
        ctx->probe_image_free(ctx->probe_image);
    gp__free(ctx, ctx->probe_path);
    ctx->probe_image = img;
    ctx->probe_image_free = free_probe_image;
    ctx->probe_path = copy;
    *out = img;
    return GP_OK;
}

#define PI 3.14159265358979323846

/* At most this many bright pixels are summed exactly (a cost per lobe and frame). */
#define BRIGHT_MAX 4096
/* Stratified samples per lobe: SAMPLES_U x SAMPLES_PHI. */
#define SAMPLES_U 64
#define SAMPLES_PHI 64

static int
compare_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* The direction of pixel (i, j)'s centre in the world. Column u = (i + 0.5) / width has
 * azimuth 2 pi (u - 0.5) + rotate; row j has polar angle pi (j + 0.5) / height from z. */
static void
pixel_direction(const gp__probe *p, int32_t i, int32_t j, double d[3])
{
    double theta = PI * (j + 0.5) / p->height;
    double phi = 2 * PI * ((i + 0.5) / p->width - 0.5) + p->rotate;
    d[0] = sin(theta) * cos(phi);
    d[1] = sin(theta) * sin(phi);
    d[2] = cos(theta);
}

/* The solid angle of a pixel in row j. */
static double
row_solid_angle(const gp__probe *p, int32_t j)
{
    double t0 = PI * j / p->height, t1 = PI * (j + 1) / p->height;
    return 2 * PI / p->width * (cos(t0) - cos(t1));
}

static size_t
pixel_index(const gp__probe *p, const double d[3])
{
    /* The row by bisection on the rows' upper edges' cosines (exact, and cheaper than acos);
     * the column from a float atan2, whose error (1e-7 rad) is far below a pixel. */
    const double *edge = p->row_cos;
    int32_t lo = 0, hi = p->height - 1; /* the row j with edge[j + 1] < z <= edge[j] */
    while (lo < hi) {
        int32_t mid = (lo + hi + 1) / 2;
        if (d[2] <= edge[mid])
            lo = mid;
        else
            hi = mid - 1;
    }
    double u = (double)atan2f((float)d[1], (float)d[0]) * (0.5 / PI) - p->rotate_turns + 0.5;
    u -= floor(u);
    int32_t i = (int32_t)(u * p->width);
    if (i >= p->width)
        i = p->width - 1;
    return (size_t)lo * (size_t)p->width + (size_t)i;
}

void
gp__probe_destroy(gp__probe *probe)
{
    if (!probe)
        return;
    gp_ctx *ctx = probe->ctx;
    gp__free(ctx, probe->rgb);
    gp__free(ctx, probe->is_bright);
    gp__free(ctx, probe->bright);
    gp__free(ctx, probe->row_cos);
    gp__free(ctx, probe);
}

static gp_status
probe_alloc(gp_ctx *ctx, int32_t width, int32_t height, size_t bright_count, gp__probe **out)
{
    *out = NULL;
    gp__probe *p = gp__calloc_array(ctx, 1, sizeof *p);
    if (!p)
        return ctx->last_status;
    p->ctx = ctx;
    p->width = width;
    p->height = height;
    size_t n = (size_t)width * (size_t)height;
    p->rgb = gp__alloc_array(ctx, n, 3 * sizeof(float));
    p->is_bright = p->rgb ? gp__calloc_array(ctx, n, 1) : NULL;
    p->bright = p->is_bright
                    ? gp__alloc_array(ctx, bright_count ? bright_count : 1, 6 * sizeof(float))
                    : NULL;
    p->row_cos = p->bright ? gp__alloc_array(ctx, (size_t)height + 1, sizeof(double)) : NULL;
    if (!p->row_cos) {
        gp__probe_destroy(p);
        return ctx->last_status;
    }
    for (int32_t j = 0; j <= height; j++)
        p->row_cos[j] = cos(PI * j / height);
    *out = p;
    return GP_OK;
}

gp_status
gp__probe_copy(gp_ctx *ctx, const gp__probe *src, gp__probe **out)
{
    gp_status st = probe_alloc(ctx, src->width, src->height, src->bright_count, out);
    if (st != GP_OK)
        return st;
    gp__probe *p = *out;
    size_t n = (size_t)src->width * (size_t)src->height;
    memcpy(p->rgb, src->rgb, n * 3 * sizeof(float));
    memcpy(p->is_bright, src->is_bright, n);
    if (src->bright_count)
        memcpy(p->bright, src->bright, src->bright_count * 6 * sizeof(float));
    p->bright_count = src->bright_count;
    p->rotate = src->rotate;
    p->rotate_turns = src->rotate_turns;
    return GP_OK;
}

gp_status
gp__probe_load(gp_ctx *ctx, const char *path, double rotate_deg, const double scale[3],
               gp__probe **out)
{
    *out = NULL;
    const gp_image *img;
    gp_status st = gp__probe_image_cached(ctx, path, &img);
    if (st != GP_OK)
        return st;
    int32_t w = gp_image_width(img), h = gp_image_height(img);
    if (w != 2 * h || h < 2) {
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "probe is %dx%d; a lat-long probe is twice as wide as it is high (and "
                        "at least 4x2)",
                        (int)w, (int)h);
    }
    size_t n = (size_t)w * (size_t)h;
    const float *src = gp_image_pixels_const(img);
    /* The threshold of the bright pixels: the luminance of the BRIGHT_MAX-th brightest. */
    float *lum = gp__alloc_array(ctx, n, sizeof(float));
    if (!lum) {
        return ctx->last_status;
    }
    for (size_t i = 0; i < n; i++)
        lum[i] = (float)gp_luminance(src + 3 * i);
    size_t keep = n / 64 < BRIGHT_MAX ? n / 64 : BRIGHT_MAX;
    float threshold = HUGE_VALF;
    if (keep > 0) {
        qsort(lum, n, sizeof(float), compare_float);
        threshold = lum[n - keep];
    }
    size_t bright = 0;
    for (size_t i = 0; i < n; i++)
        if ((float)gp_luminance(src + 3 * i) > threshold)
            bright++;
    gp__free(ctx, lum);
    gp__probe *p;
    st = probe_alloc(ctx, w, h, bright, &p);
    if (st != GP_OK) {
        return st;
    }
    p->rotate = rotate_deg * PI / 180;
    p->rotate_turns = rotate_deg / 360;
    /* Mean luminance over the sphere, each pixel weighted by its solid angle. */
    double mean = 0;
    for (int32_t j = 0; j < h; j++) {
        double row = 0;
        for (int32_t i = 0; i < w; i++)
            row += gp_luminance(src + 3 * ((size_t)j * (size_t)w + (size_t)i));
        mean += row * row_solid_angle(p, j);
    }
    mean /= 4 * PI;
    if (!(mean > 0) || !isfinite(mean)) {
        gp__probe_destroy(p);
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "probe is black (mean luminance %g)", mean);
    }
    size_t b = 0;
    for (int32_t j = 0; j < h; j++) {
        double omega = row_solid_angle(p, j);
        for (int32_t i = 0; i < w; i++) {
            size_t k = (size_t)j * (size_t)w + (size_t)i;
            for (int c = 0; c < 3; c++)
                p->rgb[3 * k + (size_t)c] = (float)(src[3 * k + (size_t)c] / mean * scale[c]);
            if ((float)gp_luminance(src + 3 * k) > threshold && b < bright) {
                double d[3];
                pixel_direction(p, i, j, d);
                float *e = p->bright + 6 * b;
                for (int c = 0; c < 3; c++) {
                    e[c] = (float)d[c];
                    e[3 + c] = (float)(p->rgb[3 * k + (size_t)c] * omega);
                }
                p->is_bright[k] = 1;
                b++;
            }
        }
    }
    p->bright_count = b;
    *out = p;
    return GP_OK;
}

void
gp__probe_lookup(const gp__probe *probe, const double dir[3], float rgb[3])
{
    const float *px = probe->rgb + 3 * pixel_index(probe, dir);
    rgb[0] = px[0];
    rgb[1] = px[1];
    rgb[2] = px[2];
}

gp_status
gp__probe_diffuse(const gp__probe *p, const double *tilt, int count, double (*out)[3])
{
    gp_ctx *ctx = p->ctx;
    double *cphi = gp__alloc_array(ctx, (size_t)p->width, sizeof(double));
    if (!cphi)
        return ctx->last_status;
    for (int32_t i = 0; i < p->width; i++)
        cphi[i] = cos(2 * PI * ((i + 0.5) / p->width - 0.5) + p->rotate);
    for (int t = 0; t < count; t++)
        out[t][0] = out[t][1] = out[t][2] = 0;
    /* Pixel directions are (sin th cos ph, ., cos th); only x and z meet the tilted normal. */
    double st[256], ct[256];
    for (int t = 0; t < count && t < 256; t++) {
        st[t] = sin(tilt[t]);
        ct[t] = cos(tilt[t]);
    }
    for (int32_t j = 0; j < p->height; j++) {
        double theta = PI * (j + 0.5) / p->height, omega = row_solid_angle(p, j);
        double sth = sin(theta), cth = cos(theta);
        for (int32_t i = 0; i < p->width; i++) {
            const float *px = p->rgb + 3 * ((size_t)j * (size_t)p->width + (size_t)i);
            double x = sth * cphi[i];
            for (int t = 0; t < count && t < 256; t++) {
                double c = st[t] * x + ct[t] * cth;
                if (c > 0)
                    for (int ch = 0; ch < 3; ch++)
                        out[t][ch] += px[ch] * c * omega;
            }
        }
    }
    gp__free(ctx, cphi);
    return GP_OK;
}

void
gp__probe_specular(const gp__probe *p, double alpha, const double v[3], double tilt, double out[3])
{
    /* Lobes narrower than about two pixels are sampled whole: the exact sum at pixel centres
     * would then miss their shape. */
    double pixel = 2 * PI / p->width;
    bool split = alpha >= 2 * pixel;
    double sum[3] = {0, 0, 0};
    double ct = cos(tilt), st = sin(tilt), a2 = alpha * alpha;
    /* The strata of gp__ward_sample, with the logarithms and the azimuths' sines hoisted. */
    double cphi[SAMPLES_PHI], sphi[SAMPLES_PHI];
    for (int j = 0; j < SAMPLES_PHI; j++) {
        double phi = 2 * PI * (j + 0.5) / SAMPLES_PHI;
        cphi[j] = cos(phi);
        sphi[j] = sin(phi);
    }
    for (int i = 0; i < SAMPLES_U; i++) {
        double tan2 = -a2 * log((i + 0.5) / SAMPLES_U);
        double cos_h = 1.0 / sqrt(1.0 + tan2), sin_h = sqrt(tan2) * cos_h;
        double c3 = cos_h * cos_h * cos_h;
        for (int j = 0; j < SAMPLES_PHI; j++) {
            double h[3] = {sin_h * cphi[j], sin_h * sphi[j], cos_h};
            double vh = v[0] * h[0] + v[1] * h[1] + v[2] * h[2];
            if (vh <= 0)
                continue;
            double l[3] = {2 * vh * h[0] - v[0], 2 * vh * h[1] - v[1], 2 * vh * h[2] - v[2]};
            if (l[2] <= 0)
                continue;
            double w = vh * c3 * sqrt(l[2] / v[2]);
            double d[3] = {ct * l[0] + st * l[2], l[1], -st * l[0] + ct * l[2]};
            size_t k = pixel_index(p, d);
            if (split && p->is_bright[k])
                continue;
            const float *px = p->rgb + 3 * k;
            sum[0] += w * px[0];
            sum[1] += w * px[1];
            sum[2] += w * px[2];
        }
    }
    double n = (double)SAMPLES_U * SAMPLES_PHI;
    for (int c = 0; c < 3; c++)
        out[c] = sum[c] / n;
    if (!split)
        return;
    /* The bright pixels: the lobe at each centre, turned into the print's frame. Terms below
     * e^-60 of the peak are skipped (they cannot reach a float). */
    double g = 1 / (4 * PI * a2);
    for (size_t b = 0; b < p->bright_count; b++) {
        const float *e = p->bright + 6 * b;
        double l[3] = {ct * e[0] - st * e[2], e[1], st * e[0] + ct * e[2]};
        if (l[2] <= 0)
            continue;
        double hv[3] = {l[0] + v[0], l[1] + v[1], l[2] + v[2]};
        double hz2 = hv[2] * hv[2];
        double x = (hv[0] * hv[0] + hv[1] * hv[1]) / (hz2 * a2);
        if (x > 60)
            continue;
        double f = g * exp(-x) / sqrt(l[2] * v[2]) * l[2];
        out[0] += f * e[3];
        out[1] += f * e[4];
        out[2] += f * e[5];
    }
}
