/* SPDX-License-Identifier: MIT */
/*
 * Synthetic photographs of a chart page for the fit's tests and its round-trip bench: the page's
 * ink map on a "true" gamut, lit by a distant light and seen by a distant camera or a close
 * one, which sees each point from its own direction (per pixel the multilinear blend of its
 * ink's Ward BRDFs times cos(theta_i)), through a camera homography (perspective), blurred, with an
 * exposure, photon and read noise and a fraction of clipped pixels. Private: not a simulation of a
 * real camera, only of what the fit must survive.
 */
#include "calibration/fit_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
/* The per-thread cache of inks' radiances (direct-mapped; a chart has a few hundred inks per
 * row of patches). */
#define CACHE_SIZE 1024

/* One cached ink's radiance (a distant camera), or its blend (a close one, which sees each
 * point from its own direction). */
typedef struct cache_entry {
    uint32_t key; /* the ink's four bytes, with bit 32 unused: valid is separate */
    bool valid;
    float rgb[3];
    gp_blend blend;
} cache_entry;

/* splitmix64: a counter-based generator, so each pixel's noise depends on its position alone,
 * not on the threads. */
static uint64_t
mix64(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
}

static double
uniform01(uint64_t key)
{
    return ((double)(mix64(key) >> 11) + 0.5) / 9007199254740992.0;
}

/* A standard normal deviate from two counters (Box-Muller). */
static double
normal(uint64_t key)
{
    double u1 = uniform01(key * 2 + 1), u2 = uniform01(key * 2 + 2);
    return sqrt(-2.0 * log(u1)) * cos(2.0 * PI * u2);
}

/* The radiance per unit irradiance of an ink under the photo's light and camera. */
static void
ink_radiance(const gp_gamut *truth, const uint8_t ink[4], const double l[3], const double v[3],
             float rgb[3])
{
    float f[4] = {ink[0], ink[1], ink[2], ink[3]};
    gp_blend b;
    gp_gamut_blend(truth, f, &b);
    const gp_ward *s = gp_gamut_samples_const(truth);
    double sum[3] = {0, 0, 0};
    for (int k = 0; k < b.count; k++)
        for (int c = 0; c < 3; c++)
            sum[c] += b.weight[k] * gp_ward_eval(&s[b.index[k]], c, l, v);
    for (int c = 0; c < 3; c++)
        rgb[c] = (float)(sum[c] * (l[2] > 0 ? l[2] : 0));
}

/* The radiance per unit irradiance of a blend under light l, seen from v. */
static void
blend_radiance(const gp_gamut *truth, const gp_blend *b, const double l[3], const double v[3],
               double rgb[3])
{
    const gp_ward *s = gp_gamut_samples_const(truth);
    rgb[0] = rgb[1] = rgb[2] = 0;
    for (int k = 0; k < b->count; k++)
        if (b->weight[k] != 0)
            for (int c = 0; c < 3; c++)
                rgb[c] += b->weight[k] * gp_ward_eval(&s[b->index[k]], c, l, v);
    for (int c = 0; c < 3; c++)
        rgb[c] *= l[2] > 0 ? l[2] : 0;
}

/* One pass of a Gaussian blur along x (step 1) or y: from `in` into `out`, edges clamped. */
static void
blur_pass(gp_ctx *ctx, const float *in, float *out, int32_t w, int32_t h, bool along_x,
          const double *k, int radius)
{
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++)
            for (int c = 0; c < 3; c++) {
                double acc = 0;
                for (int i = -radius; i <= radius; i++) {
                    int32_t q = (along_x ? x : y) + i, end = along_x ? w : h;
                    q = q < 0 ? 0 : q >= end ? end - 1 : q;
                    size_t at = along_x ? (size_t)y * (size_t)w + (size_t)q
                                        : (size_t)q * (size_t)w + (size_t)x;
                    acc += k[i + radius] * in[at * 3 + (size_t)c];
                }
                out[((size_t)y * (size_t)w + (size_t)x) * 3 + (size_t)c] = (float)acc;
            }
}

/* A separable Gaussian blur of sigma pixels (cut at 3 sigma), in place. */
static gp_status
blur(gp_ctx *ctx, gp_image *im, double sigma)
{
    int radius = (int)ceil(3.0 * sigma);
    if (radius < 1)
        return GP_OK;
    if (radius > 64)
        radius = 64;
    double k[129], ksum = 0;
    for (int i = -radius; i <= radius; i++)
        ksum += k[i + radius] = exp(-0.5 * i * i / (sigma * sigma));
    for (int i = 0; i <= 2 * radius; i++)
        k[i] /= ksum;
    size_t n = (size_t)im->width * (size_t)im->height * 3;
    float *tmp = gp__alloc_array(ctx, n, sizeof *tmp);
    if (!tmp)
        return gp__fail(ctx, GP_ERR_NOMEM, NULL, "no memory for the synthetic photo's blur");
    blur_pass(ctx, im->rgb, tmp, im->width, im->height, true, k, radius);
    blur_pass(ctx, tmp, im->rgb, im->width, im->height, false, k, radius);
    gp__free(ctx, tmp);
    return GP_OK;
}

void
gp__synth_camera(int32_t page_w, int32_t page_h, int32_t photo_w, int32_t photo_h, double tilt_deg,
                 double rotate_deg, double fill, double h[9])
{
    /* A pinhole at distance D = 3 page diagonals, the page centred, turned by rotate_deg in its
     * plane and tilted by tilt_deg about its horizontal axis: H = K [r1 r2 t] T. */
    double diag = hypot(page_w, page_h), dist = 3.0 * diag;
    double f = fill * dist * (photo_w < photo_h ? photo_w : photo_h) / diag;
    double cr = cos(rotate_deg * PI / 180), sr = sin(rotate_deg * PI / 180);
    double ct = cos(tilt_deg * PI / 180), st = sin(tilt_deg * PI / 180);
    /* R = Rx(tilt) Rz(rotate): columns 1 and 2 (the page's x and y). */
    double r1[3] = {cr, ct * sr, st * sr}, r2[3] = {-sr, ct * cr, st * cr};
    double t[3] = {0, 0, dist};
    double m[9] = {f * r1[0] + 0.5 * photo_w * r1[2],
                   f * r2[0] + 0.5 * photo_w * r2[2],
                   f * t[0] + 0.5 * photo_w * t[2],
                   f * r1[1] + 0.5 * photo_h * r1[2],
                   f * r2[1] + 0.5 * photo_h * r2[2],
                   f * t[1] + 0.5 * photo_h * t[2],
                   r1[2],
                   r2[2],
                   t[2]};
    /* T: page pixels to centred page units. */
    double cx = 0.5 * page_w, cy = 0.5 * page_h;
    for (int r = 0; r < 3; r++) {
        double a = m[r * 3], b = m[r * 3 + 1], c = m[r * 3 + 2];
        h[r * 3] = a;
        h[r * 3 + 1] = b;
        h[r * 3 + 2] = c - a * cx - b * cy;
    }
    double s = 1.0 / h[8];
    for (int i = 0; i < 9; i++)
        h[i] *= s;
}

void
gp__synth_camera_at(int32_t page_w, int32_t page_h, int32_t photo_w, int32_t photo_h,
                    const double view[3], double distance, double roll_deg, double fill,
                    double h[9], double camera[3], double *focal_px)
{
    /* In the page's frame (x along its rows, y down its columns, z into the print): the camera
     * at C = centre + D v' (v' the view turned over: (vx, -vy, -vz)), its axis z_c toward the
     * centre, its y_c the page's y made orthogonal to z_c, x_c = y_c x z_c, then turned by the
     * roll about z_c. R's rows are x_c, y_c, z_c; t = -R C; H = K [r1 r2 t]. */
    double diag = hypot(page_w, page_h), dist = distance * diag;
    double n = sqrt(view[0] * view[0] + view[1] * view[1] + view[2] * view[2]);
    double vp[3] = {view[0] / n, -view[1] / n, -view[2] / n};
    double C[3] = {0.5 * page_w + dist * vp[0], 0.5 * page_h + dist * vp[1], dist * vp[2]};
    double z[3] = {-vp[0], -vp[1], -vp[2]};
    double y[3] = {-z[1] * z[0], 1.0 - z[1] * z[1], -z[1] * z[2]}, ny = 0;
    for (int i = 0; i < 3; i++)
        ny += y[i] * y[i];
    ny = sqrt(ny);
    for (int i = 0; i < 3; i++)
        y[i] /= ny;
    double x[3] = {y[1] * z[2] - y[2] * z[1], y[2] * z[0] - y[0] * z[2], y[0] * z[1] - y[1] * z[0]};
    double cr = cos(roll_deg * PI / 180), sr = sin(roll_deg * PI / 180), xr[3], yr[3];
    for (int i = 0; i < 3; i++) {
        xr[i] = cr * x[i] + sr * y[i];
        yr[i] = -sr * x[i] + cr * y[i];
    }
    const double *R[3] = {xr, yr, z};
    double t[3];
    for (int r = 0; r < 3; r++)
        t[r] = -(R[r][0] * C[0] + R[r][1] * C[1] + R[r][2] * C[2]);
    /* The focal length that puts the page's farthest corner from the photo's centre `fill` of
     * the way to the photo's edge (the near side of a close page is larger than its far one). */
    double reach = 0;
    for (int k = 0; k < 4; k++) {
        double P[3] = {k % 2 ? page_w : 0, k / 2 ? page_h : 0, 0}, q[3];
        for (int r = 0; r < 3; r++)
            q[r] = R[r][0] * P[0] + R[r][1] * P[1] + t[r];
        reach = fmax(
            reach, fmax(fabs(q[0] / q[2]) / (0.5 * photo_w), fabs(q[1] / q[2]) / (0.5 * photo_h)));
    }
    double f = fill / reach;
    double cx = 0.5 * photo_w, cy = 0.5 * photo_h;
    /* Columns of [r1 r2 t]: r1 = R e_x, r2 = R e_y. */
    double col[3][3] = {
        {R[0][0], R[1][0], R[2][0]}, {R[0][1], R[1][1], R[2][1]}, {t[0], t[1], t[2]}};
    for (int c = 0; c < 3; c++) {
        h[c] = f * col[c][0] + cx * col[c][2];
        h[3 + c] = f * col[c][1] + cy * col[c][2];
        h[6 + c] = col[c][2];
    }
    double s = 1.0 / h[8];
    for (int i = 0; i < 9; i++)
        h[i] *= s;
    camera[0] = C[0];
    camera[1] = -C[1];
    camera[2] = -C[2];
    *focal_px = f;
}

gp_status
gp__synth_photo(gp_ctx *ctx, const gp_gamut *truth, const gp_inkmap *page,
                const gp__synth_config *cfg, gp_image **out)
{
    *out = NULL;
    double inv[9];
    if (!truth || !page || !cfg || cfg->supersample < 1 || cfg->supersample > 8 ||
        !gp__homography_invert(cfg->h, inv))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp__synth_photo: bad arguments");
    gp_image *im;
    gp_status st = gp_image_create(ctx, cfg->width, cfg->height, &im);
    if (st != GP_OK)
        return st;
    int32_t pw = gp_inkmap_width(page), ph = gp_inkmap_height(page);
    const uint8_t *ink = gp_inkmap_data_const(page);
    int ss = cfg->supersample;
    int32_t w = cfg->width, h = cfg->height;
#pragma omp parallel num_threads(gp__threads(ctx))
    {
        cache_entry cache[CACHE_SIZE];
        memset(cache, 0, sizeof cache);
#pragma omp for schedule(dynamic, 8)
        for (int32_t y = 0; y < h; y++) {
            for (int32_t x = 0; x < w; x++) {
                double acc[3] = {0, 0, 0};
                for (int b = 0; b < ss; b++)
                    for (int a = 0; a < ss; a++) {
                        double u = x + (a + 0.5) / ss, v = y + (b + 0.5) / ss, px, py;
                        if (!gp__homography_apply(inv, u, v, &px, &py) || !(px >= 0) ||
                            !(py >= 0) || !(px < pw) || !(py < ph)) {
                            for (int c = 0; c < 3; c++)
                                acc[c] += cfg->background;
                            continue;
                        }
                        size_t at = ((size_t)(int32_t)py * (size_t)pw + (size_t)(int32_t)px) * 4;
                        const uint8_t *q = ink + at;
                        uint32_t key = (uint32_t)q[0] | (uint32_t)q[1] << 8 | (uint32_t)q[2] << 16 |
                                       (uint32_t)q[3] << 24;
                        cache_entry *e = &cache[mix64(key) % CACHE_SIZE];
                        if (!e->valid || e->key != key) {
                            e->key = key;
                            e->valid = true;
                            if (cfg->close) {
                                float f[4] = {q[0], q[1], q[2], q[3]};
                                gp_gamut_blend(truth, f, &e->blend);
                            } else {
                                ink_radiance(truth, q, cfg->light, cfg->view, e->rgb);
                            }
                        }
                        if (cfg->close) {
                            /* This point's own view: toward the camera's centre. */
                            double d[3] = {cfg->camera[0] - px, cfg->camera[1] + py,
                                           cfg->camera[2]},
                                   rgb[3];
                            double dn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                            for (int c = 0; c < 3; c++)
                                d[c] /= dn;
                            blend_radiance(truth, &e->blend, cfg->light, d, rgb);
                            for (int c = 0; c < 3; c++)
                                acc[c] += rgb[c];
                        } else {
                            for (int c = 0; c < 3; c++)
                                acc[c] += e->rgb[c];
                        }
                    }
                float *o = im->rgb + ((size_t)y * (size_t)w + (size_t)x) * 3;
                for (int c = 0; c < 3; c++)
                    o[c] = (float)(acc[c] / (ss * ss));
            }
        }
    }
    if (cfg->blur_px > 0 && (st = blur(ctx, im, cfg->blur_px)) != GP_OK) {
        gp_image_destroy(im);
        return st;
    }
    /* Exposure and noise: photon noise of variance value / photons, read noise. */
    size_t n = (size_t)w * (size_t)h;
    float mx = 0;
    for (size_t i = 0; i < n * 3; i++) {
        double val = cfg->exposure * im->rgb[i];
        double var = cfg->read_noise * cfg->read_noise +
                     (cfg->photons > 0 && val > 0 ? val / cfg->photons : 0.0);
        val += sqrt(var) * normal(cfg->seed * 0x100000001B3ULL + i);
        im->rgb[i] = (float)(val > 0 ? val : 0);
        if (im->rgb[i] > mx)
            mx = im->rgb[i];
    }
    /* Clipped pixels: a camera's saturated sites, held at the file's largest value. */
    float clip = 1.25f * (mx > 0 ? mx : 1.0f);
    for (size_t i = 0; i < n && cfg->clip_fraction > 0; i++)
        if (uniform01(~cfg->seed * 0x9E3779B97F4A7C15ULL + i) < cfg->clip_fraction)
            for (int c = 0; c < 3; c++)
                im->rgb[i * 3 + (size_t)c] = clip;
    *out = im;
    return GP_OK;
}

/* The sensor width the close camera's even entries give (a full-frame camera's). */
#define SYNTH_SENSOR_MM 36.0

/* Writes one entry of the geometry file: even photos by scenario and half angle, odd ones by
 * their directions, so that both forms are read (a close camera's all by their directions: its
 * light is not the scenario's); with focal_px > 0, the focal length too (in mm on a full-frame
 * sensor in the even ones, in pixels in the odd ones). */
static void
geometry_entry(FILE *fp, const char *file, int i, double half_deg, double view_deg,
               const double l[3], const double v[3], bool close, double focal_px, int32_t width,
               bool last)
{
    if (i % 2 == 0 && !close)
        fprintf(fp,
                "    {\"file\": \"%s\", \"scenario\": \"light\", \"half_angle_deg\": %.17g, "
                "\"view_angle_deg\": %.17g",
                file, half_deg, view_deg);
    else
        fprintf(fp,
                "    {\"file\": \"%s\", \"light\": [%.17g, %.17g, %.17g], \"camera\": [%.17g, "
                "%.17g, %.17g]",
                file, l[0], l[1], l[2], v[0], v[1], v[2]);
    if (focal_px > 0 && i % 2 == 0)
        fprintf(fp, ", \"focal_length_mm\": %.17g, \"sensor_width_mm\": %g",
                focal_px * SYNTH_SENSOR_MM / width, SYNTH_SENSOR_MM);
    else if (focal_px > 0)
        fprintf(fp, ", \"focal_length_px\": %.17g", focal_px);
    fprintf(fp, "}%s\n", last ? "" : ",");
}

void
gp__synth_set_default(gp__synth_set *set, const double *half_deg, int photos)
{
    memset(set, 0, sizeof *set);
    set->photos = photos;
    set->half_deg = half_deg;
    set->view_deg = 45;
    set->tilt_fraction = 1;
    set->scale = 1.1;
    set->photons = 2e5;
    set->read_noise = 1e-4;
    set->clip_fraction = 0.01;
    set->supersample = 2;
    set->seed = 2012;
}

gp_status
gp__synth_chart_photos(gp_ctx *ctx, const gp_chart *chart, const gp_gamut *truth,
                       const gp__synth_set *set, const char *dir)
{
    if (!chart || !truth || !set || !dir || set->photos < 1 || set->photos > GP__FIT_MAX_PHOTOS)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, dir, "gp__synth_chart_photos: bad arguments");
    char path[4096];
    int pages = gp_chart_pages(chart);
    snprintf(path, sizeof path, "%s/geometry.json", dir);
    FILE *geo = fopen(path, "w"), *far = NULL;
    if (!geo)
        return gp__fail(ctx, GP_ERR_IO, path, "cannot create");
    if (set->distance > 0) {
        snprintf(path, sizeof path, "%s/geometry-distant.json", dir);
        if (!(far = fopen(path, "w"))) {
            fclose(geo);
            return gp__fail(ctx, GP_ERR_IO, path, "cannot create");
        }
        fprintf(far, "{\n  \"photos\": [\n");
    }
    fprintf(geo, "{\n  \"photos\": [\n");
    gp_status st = GP_OK;
    for (int page = 0; page < pages && st == GP_OK; page++) {
        gp_inkmap *map = NULL;
        if ((st = gp_chart_page_inkmap(ctx, chart, page, &map)) != GP_OK)
            break;
        int32_t pw = gp_inkmap_width(map), ph = gp_inkmap_height(map);
        for (int i = 0; i < set->photos && st == GP_OK; i++) {
            uint64_t key = set->seed * 1000003u + (uint64_t)page * 1000u + (uint64_t)i;
            gp__synth_config c;
            memset(&c, 0, sizeof c);
            double h = set->half_deg[i];
            gp__fit_polar(set->view_deg, c.view);
            gp__fit_polar(2 * h - set->view_deg, c.light);
            c.width = (int32_t)lrint(pw * set->scale * 1.15);
            c.height = (int32_t)lrint(ph * set->scale * 1.15);
            /* The camera where the geometry says it is (tilted by the view angle), turned a
             * little differently in each photo. */
            double turn = 8.0 * (uniform01(key * 7 + 1) - 0.5), focal = 0;
            if (set->distance > 0) {
                /* A close camera, where the geometry says it is, seeing each point from its
                 * own direction, the page filling the frame. */
                gp__synth_camera_at(pw, ph, c.width, c.height, c.view, set->distance, turn, 0.95,
                                    c.h, c.camera, &focal);
                c.close = true;
                /* The light where the patches' centre sees half angle h (as a user aims it at
                 * the middle of the patches, not at the page's): in the plane of the normal and
                 * that centre's view, at 2 h less the view's polar angle. */
                const gp_chart_grid *grid = gp_chart_page_grid(chart, page);
                double patch = gp_chart_get_config(chart)->patch_px;
                /* With a spread, the photos aim in turn at four points toward the grid's
                 * corners and at its centre (a close camera's mirror is a spot on the chart). */
                double sx = i % 5 == 4 ? 0 : i % 5 % 2 ? 1 : -1;
                double sy = i % 5 == 4 ? 0 : i % 5 >= 2 ? 1 : -1;
                double gx = grid->x + (0.5 + set->spot_spread * sx) * patch * grid->columns;
                double gy = grid->y + (0.5 + set->spot_spread * sy) * patch * grid->rows;
                double d[3] = {c.camera[0] - gx, c.camera[1] + gy, c.camera[2]};
                double theta = atan2(hypot(d[0], d[1]), d[2]), phi = atan2(d[1], d[0]);
                double tl = 2 * h * PI / 180 - theta;
                c.light[0] = sin(tl) * cos(phi);
                c.light[1] = sin(tl) * sin(phi);
                c.light[2] = cos(tl);
            } else {
                gp__synth_camera(pw, ph, c.width, c.height, set->view_deg * set->tilt_fraction,
                                 turn, 0.85, c.h);
            }
            c.exposure = exp2(4.0 * (uniform01(key * 7 + 2) - 0.5));
            c.photons = set->photons / c.exposure;
            c.read_noise = set->read_noise * c.exposure;
            c.clip_fraction = set->clip_fraction;
            c.blur_px = set->blur_px;
            c.supersample = set->supersample;
            c.seed = key;
            gp_image *photo = NULL;
            if ((st = gp__synth_photo(ctx, truth, map, &c, &photo)) != GP_OK)
                break;
            char file[64];
            snprintf(file, sizeof file, "photo-%d-%02d.exr", page + 1, i);
            snprintf(path, sizeof path, "%s/%s", dir, file);
            gp_write_options wo = GP_WRITE_OPTIONS_INIT;
            wo.exr_half = set->half_float;
            st = gp_image_write(ctx, photo, path, &wo);
            gp_image_destroy(photo);
            bool last = page == pages - 1 && i == set->photos - 1;
            geometry_entry(geo, file, i, h, set->view_deg, c.light, c.view, c.close, focal, c.width,
                           last);
            if (far)
                geometry_entry(far, file, i, h, set->view_deg, c.light, c.view, true, 0, c.width,
                               last);
        }
        gp_inkmap_destroy(map);
    }
    fprintf(geo, "  ]\n}\n");
    if (fclose(geo) != 0 && st == GP_OK)
        st = gp__fail(ctx, GP_ERR_IO, dir, "cannot write geometry.json");
    if (far) {
        fprintf(far, "  ]\n}\n");
        if (fclose(far) != 0 && st == GP_OK)
            st = gp__fail(ctx, GP_ERR_IO, dir, "cannot write geometry-distant.json");
    }
    return st;
}

gp_status
gp__fit_compare(gp_ctx *ctx, const gp_gamut *truth, const gp_gamut *fit, double *median,
                double *p95, double *worst)
{
    size_t n = gp_gamut_sample_count(truth);
    if (gp_gamut_sample_count(fit) != n)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp__fit_compare: %zu samples against %zu",
                        gp_gamut_sample_count(fit), n);
    gp_viewing_config vc = GP_VIEWING_INIT;
    gp_viewing *viewing = NULL;
    gp_appearance *at = NULL, *af = NULL;
    double *err = gp__alloc_array(ctx, n, sizeof *err);
    gp_status st = err ? gp_viewing_create(ctx, &vc, &viewing) : GP_ERR_NOMEM;
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, truth, viewing, &at);
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, fit, viewing, &af);
    if (st == GP_OK) {
        size_t row = (size_t)gp_appearance_frames(at) * 3;
        const float *ta = gp_appearance_table(at), *fa = gp_appearance_table(af);
        for (size_t k = 0; k < n; k++) {
            double num = 0, den = 0;
            for (size_t j = 0; j < row; j++) {
                double d = (double)fa[k * row + j] - (double)ta[k * row + j];
                num += d * d;
                den += (double)ta[k * row + j] * ta[k * row + j];
            }
            err[k] = den > 0 ? sqrt(num / den) : 0;
        }
        qsort(err, n, sizeof *err, gp__fit_cmp_double);
        *median = err[n / 2];
        *p95 = err[(size_t)(0.95 * (double)(n - 1))];
        *worst = err[n - 1];
    }
    gp_appearance_destroy(at);
    gp_appearance_destroy(af);
    gp_viewing_destroy(viewing);
    gp__free(ctx, err);
    return st;
}
