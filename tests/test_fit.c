/* SPDX-License-Identifier: MIT */
/* The calibration fit's parts (src/fit_*.c): the Ward fit of one channel (noise-free data give
 * the parameters back, noisy data within their noise), the exposure scales from the reference
 * blocks, the patch sampler, and marker detection on synthetic photographs. */
#include "gptest.h"
#include "calibration/fit_internal.h"

#include <apriltag/tag36h11.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* A direction at signed polar angle theta (degrees) in the x-z plane. */
static void
dir_deg(double theta_deg, double d[3])
{
    double t = theta_deg * PI / 180;
    d[0] = sin(t);
    d[1] = 0;
    d[2] = cos(t);
}

/* The light scenario's geometry at half angle h: the camera at 45 degrees, the light moving. */
static void
light_geometry(double h_deg, gp__fit_geom *g, double l[3], double v[3])
{
    dir_deg(45.0, v);
    dir_deg(-(45.0 - 2.0 * h_deg), l);
    GPT_REQUIRE(gp__fit_geom_from(l, v, g));
}

/* Half angles a fit sees: dense near the mirror. */
static const double half_angles[] = {0, 0.7, 1.5, 2.5, 3.5, 5, 7, 10, 14, 19, 25, 32, 40, 50};
#define NH ((int)(sizeof half_angles / sizeof half_angles[0]))

/* A deterministic normal deviate (Box-Muller on a 64-bit LCG). */
static double
gauss(uint64_t *state)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    double u1 = ((double)(*state >> 11) + 0.5) / 9007199254740992.0;
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    double u2 = ((double)(*state >> 11) + 0.5) / 9007199254740992.0;
    return sqrt(-2.0 * log(u1)) * cos(2.0 * PI * u2);
}

GP_TEST(geometry_matches_ward_eval)
{
    gp_ward w = {{0.3f, 0.3f, 0.3f}, {0.5f, 0.5f, 0.5f}, {0.12f, 0.12f, 0.12f}};
    for (int i = 0; i < NH; i++) {
        gp__fit_geom g;
        double l[3], v[3];
        light_geometry(half_angles[i], &g, l, v);
        double want = gp_ward_eval(&w, 0, l, v) * l[2];
        GPT_NEAR(gp__fit_geom_eval(&g, (double)0.3f, (double)0.5f, (double)0.12f), want,
                 1e-9 * want + 1e-12);
    }
    gp__fit_geom g;
    double below[3] = {0, 0, -1}, up[3] = {0, 0, 1};
    GPT_CHECK(!gp__fit_geom_from(below, up, &g));
}

/* Parameters like the press's: a sharp metal, a glossy colour, a matte white, a dark ink. */
static const double truths[][3] = {
    {0.02, 0.88, 0.04}, {0.15, 0.3, 0.09}, {0.7, 0.08, 0.2}, {0.003, 0.05, 0.06}, {0.4, 0.01, 0.3}};
#define NCASES ((int)(sizeof truths / sizeof truths[0]))

GP_TEST(channel_exact)
{
    for (int c = 0; c < NCASES; c++) {
        gp__fit_geom g[NH];
        double y[NH], sigma[NH];
        for (int i = 0; i < NH; i++) {
            double l[3], v[3];
            light_geometry(half_angles[i], &g[i], l, v);
            y[i] = gp__fit_geom_eval(&g[i], truths[c][0], truths[c][1], truths[c][2]);
            sigma[i] = 0.01 * y[i] + 1e-6;
        }
        gp__ward_channel_fit f;
        GPT_REQUIRE(gp__ward_fit_channel(g, y, sigma, NH, &f));
        GPT_CHECK(f.used == NH);
        GPT_NEAR(f.rho_d, truths[c][0], 1e-3 * truths[c][0]);
        GPT_NEAR(f.rho_s, truths[c][1], 1e-3 * truths[c][1]);
        GPT_NEAR(f.alpha, truths[c][2], 1e-3 * truths[c][2]);
        GPT_CHECK(f.rms < 1e-3);
    }
}

GP_TEST(channel_noisy)
{
    uint64_t rng = 12345;
    for (int c = 0; c < NCASES; c++) {
        gp__fit_geom g[NH];
        double y[NH], sigma[NH];
        for (int i = 0; i < NH; i++) {
            double l[3], v[3];
            light_geometry(half_angles[i], &g[i], l, v);
            double t = gp__fit_geom_eval(&g[i], truths[c][0], truths[c][1], truths[c][2]);
            sigma[i] = 0.01 * t + 1e-5;
            y[i] = t + sigma[i] * gauss(&rng);
        }
        gp__ward_channel_fit f;
        GPT_REQUIRE(gp__ward_fit_channel(g, y, sigma, NH, &f));
        /* 1% noise per observation: the parameters within a few percent, the residuals as
         * large as the noise. */
        if (truths[c][1] > 0.1 * truths[c][0]) {
            GPT_NEAR(f.rho_d, truths[c][0], 0.05 * truths[c][0] + 2e-4);
            GPT_NEAR(f.rho_s, truths[c][1], 0.05 * truths[c][1]);
            GPT_NEAR(f.alpha, truths[c][2], 0.05 * truths[c][2]);
        }
        /* A faint lobe under a bright diffuse term is not pinned by 1% noise; its curve is (within
         * 2.5%, a few times the noise of the fitted curve). */
        for (int i = 0; i < NH; i++) {
            double t = gp__fit_geom_eval(&g[i], truths[c][0], truths[c][1], truths[c][2]);
            GPT_NEAR(gp__fit_geom_eval(&g[i], f.rho_d, f.rho_s, f.alpha), t, 0.025 * t);
        }
        GPT_CHECK_MSG(f.rms > 0.3 && f.rms < 2.0, "rms %g", f.rms);
    }
}

GP_TEST(channel_too_few)
{
    gp__fit_geom g[3];
    double l[3], v[3], y[3] = {1, 1, 1}, sigma[3] = {0.1, INFINITY, 0.1};
    for (int i = 0; i < 3; i++)
        light_geometry(half_angles[i], &g[i], l, v);
    gp__ward_channel_fit f;
    GPT_CHECK(!gp__ward_fit_channel(g, y, sigma, 3, &f));
    GPT_CHECK(f.used == 2);
}

/* The noise on the references, in units of their sigma (built with -DNOISE=0: none). */
#ifndef NOISE
#define NOISE 1.0
#endif
GP_TEST(scales_recovered)
{
    gp_ctx *ctx = gpt_ctx();
    gp__fit_geom g[NH];
    double yw[NH * 3], sw[NH * 3], ym[NH * 3], sm[NH * 3], truth[NH];
    const double white[3][3] = {{0.68, 0.08, 0.21}, {0.7, 0.08, 0.2}, {0.71, 0.08, 0.19}};
    const double metal[3][3] = {{0.02, 0.86, 0.05}, {0.02, 0.87, 0.05}, {0.021, 0.88, 0.05}};
    uint64_t rng = 99;
    for (int p = 0; p < NH; p++) {
        double l[3], v[3];
        light_geometry(half_angles[p], &g[p], l, v);
        truth[p] = p == 0 ? 1.0 : exp(0.7 * gauss(&rng));
        for (int c = 0; c < 3; c++) {
            double tw = truth[p] * gp__fit_geom_eval(&g[p], white[c][0], white[c][1], white[c][2]);
            double tm = truth[p] * gp__fit_geom_eval(&g[p], metal[c][0], metal[c][1], metal[c][2]);
            sw[p * 3 + c] = 0.002 * tw;
            sm[p * 3 + c] = 0.002 * tm + 1e-4 * truth[p];
            yw[p * 3 + c] = tw + NOISE * sw[p * 3 + c] * gauss(&rng);
            ym[p * 3 + c] = tm + NOISE * sm[p * 3 + c] * gauss(&rng);
        }
    }
    gp__fit_reference_obs w = {yw, sw}, m = {ym, sm};
    double scale[NH];
    gp_ward wf, mf;
    GPT_OK(gp__fit_scales(ctx, g, NH, &w, &m, NULL, 0, NULL, scale, &wf, &mf));
    /* 0.2% noise on the references: the scales within 3%, the references' parameters within
     * 3% (noise-free data give them to 1e-3: NOISE=0). */
    double tol = NOISE > 0 ? 0.03 : 1e-3;
    for (int p = 0; p < NH; p++)
        GPT_NEAR(scale[p] / truth[p], 1.0, tol);
    for (int c = 0; c < 3; c++) {
        GPT_NEAR(wf.rho_d[c], white[c][0], tol * white[c][0]);
        GPT_NEAR(mf.alpha[c], metal[c][2], tol * metal[c][2]);
    }
    /* A photo that sees no reference is named. */
    for (int c = 0; c < 3; c++)
        sw[3 + c] = sm[3 + c] = INFINITY;
    const char *names[NH];
    for (int p = 0; p < NH; p++)
        names[p] = p == 1 ? "second.exr" : "other.exr";
    GPT_CHECK(gp__fit_scales(ctx, g, NH, &w, &m, NULL, 0, names, scale, &wf, &mf) ==
              GP_ERR_BAD_INPUT);
    GPT_CHECK(strstr(gpt_last_message(), "second.exr") != NULL);
    gpt_ctx_destroy(ctx);
}

/* ---- synthetic photographs, markers, sampling ---- */

/* A small page drawn here (the chart's own drawer is tested in test_chart.c): white ink, a
 * tag36h11 marker of `cell` px cells in each corner (ids 0..3, black ink on white ink, the
 * quiet zone white), and a 4 x 4 grid of 20 px patches of distinct inks in the middle. */
#define PAGE 320
#define CELL 6
static gp_inkmap *
small_page(gp_ctx *ctx, gp_chart_marker markers[4])
{
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, PAGE, PAGE, &m));
    uint8_t *d = gp_inkmap_data(m);
    for (size_t i = 0; i < (size_t)PAGE * PAGE; i++)
        d[i * 4] = d[i * 4 + 1] = d[i * 4 + 2] = d[i * 4 + 3] = 255;
    apriltag_family_t *tf = tag36h11_create();
    int32_t at[4][2] = {{8, 8},
                        {PAGE - 8 - 10 * CELL, 8},
                        {8, PAGE - 8 - 10 * CELL},
                        {PAGE - 8 - 10 * CELL, PAGE - 8 - 10 * CELL}};
    for (int id = 0; id < 4; id++) {
        bool cellv[10][10];
        for (int cy = 0; cy < 10; cy++)
            for (int cx = 0; cx < 10; cx++)
                cellv[cy][cx] = cx == 0 || cy == 0 || cx == 9 || cy == 9; /* quiet zone */
        for (uint32_t i = 0; i < tf->nbits; i++)
            if (tf->codes[id] >> (tf->nbits - 1 - i) & 1)
                cellv[tf->bit_y[i] + 1][tf->bit_x[i] + 1] = true;
        for (int y = 0; y < 10 * CELL; y++)
            for (int x = 0; x < 10 * CELL; x++)
                if (!cellv[y / CELL][x / CELL]) {
                    uint8_t *q = d + ((size_t)(at[id][1] + y) * PAGE + (size_t)(at[id][0] + x)) * 4;
                    q[0] = q[1] = q[2] = 0;
                }
        gp_chart_marker *mk = &markers[id];
        mk->id = id;
        mk->x = at[id][0];
        mk->y = at[id][1];
        mk->cell_px = CELL;
        double c = CELL, x = mk->x, y = mk->y;
        double corners[4][2] = {
            {x + c, y + 9 * c}, {x + 9 * c, y + 9 * c}, {x + 9 * c, y + c}, {x + c, y + c}};
        memcpy(mk->corners, corners, sizeof corners);
    }
    tag36h11_destroy(tf);
    for (int k = 0; k < 16; k++) {
        int32_t x0 = 120 + (k % 4) * 20, y0 = 120 + (k / 4) * 20;
        for (int y = y0; y < y0 + 20; y++)
            for (int x = x0; x < x0 + 20; x++) {
                uint8_t *q = d + ((size_t)y * PAGE + (size_t)x) * 4;
                q[0] = (uint8_t)(85 * (k % 4));
                q[1] = (uint8_t)(85 * (k / 4));
                q[2] = 255;
                q[3] = (uint8_t)(k % 2 ? 255 : 0);
            }
    }
    return m;
}

/* A photo's defaults: the light scenario at half angle 10 degrees, a mild perspective. */
static gp__synth_config
photo_config(void)
{
    gp__synth_config c;
    memset(&c, 0, sizeof c);
    gp__fit_geom g;
    light_geometry(10, &g, c.light, c.view);
    c.width = c.height = 560;
    gp__synth_camera(PAGE, PAGE, c.width, c.height, 20, 10, 0.8, c.h);
    c.exposure = 1;
    c.photons = 1e5;
    c.read_noise = 1e-4;
    c.supersample = 2;
    c.seed = 7;
    return c;
}

/* The virtual press's 4-level gamut and the small page: what the photo cases start from. */
static gp_inkmap *
fixture(gp_ctx *ctx, gp_gamut **truth, gp_chart_marker markers[4])
{
    GPT_OK(gp_gamut_virtual(ctx, NULL, 4, truth));
    return small_page(ctx, markers);
}

/* The largest distance between the page's points mapped by two homographies. */
static double
homography_distance(const double a[9], const double b[9])
{
    double worst = 0;
    for (int j = 0; j <= 4; j++)
        for (int i = 0; i <= 4; i++) {
            double x = PAGE * i / 4.0, y = PAGE * j / 4.0, ua, va, ub, vb;
            GPT_REQUIRE(gp__homography_apply(a, x, y, &ua, &va));
            GPT_REQUIRE(gp__homography_apply(b, x, y, &ub, &vb));
            worst = fmax(worst, hypot(ua - ub, va - vb));
        }
    return worst;
}

GP_TEST(homography_fit_exact)
{
    double h[9], src[8][2], dst[8][2], fit[9];
    gp__synth_camera(PAGE, PAGE, 500, 400, 40, 25, 0.7, h);
    for (int i = 0; i < 8; i++) {
        src[i][0] = 37.0 * i;
        src[i][1] = 300 - 23.0 * i * (i % 3);
        GPT_REQUIRE(gp__homography_apply(h, src[i][0], src[i][1], &dst[i][0], &dst[i][1]));
    }
    GPT_REQUIRE(gp__homography_fit(8, (const double(*)[2])src, (const double(*)[2])dst, fit));
    GPT_CHECK(homography_distance(h, fit) < 1e-6);
    double inv[9], back[9];
    GPT_REQUIRE(gp__homography_invert(h, inv));
    GPT_REQUIRE(gp__homography_invert(inv, back));
    GPT_CHECK(homography_distance(h, back) < 1e-6);
    /* Collinear points give none. */
    for (int i = 0; i < 8; i++)
        src[i][1] = 5;
    GPT_CHECK(!gp__homography_fit(8, (const double(*)[2])src, (const double(*)[2])dst, fit) ||
              homography_distance(h, fit) > 1);
}

/* A close camera's pose comes back from its homography: the centre exactly from the exact
 * homography, and within a fraction of a degree from one fitted to corners off by 0.3 px. */
GP_TEST(pose_from_homography)
{
    static const double views[][3] = {{0.7071, 0, 0.7071}, {-0.3, 0.2, 0.93}, {0, 0, 1}};
    for (size_t i = 0; i < sizeof views / sizeof views[0]; i++) {
        double h[9], cam[3], f, c[3];
        gp__synth_camera_at(PAGE, 450, 600, 500, views[i], 1.3, 7.0 * (double)i - 4, 0.7, h, cam,
                            &f);
        GPT_REQUIRE(gp__fit_pose_from_homography(h, f, 300, 250, c));
        /* The page's frame: y and z turned over against the print's. */
        GPT_NEAR(c[0], cam[0], 1e-6 * PAGE);
        GPT_NEAR(c[1], -cam[1], 1e-6 * PAGE);
        GPT_NEAR(c[2], -cam[2], 1e-6 * PAGE);
        /* The camera where it was put: 1.3 diagonals along the view from the centre. */
        double d[3] = {cam[0] - 0.5 * PAGE, cam[1] + 225, cam[2]};
        double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), vn = 0;
        for (int k = 0; k < 3; k++)
            vn += views[i][k] * views[i][k];
        GPT_NEAR(n, 1.3 * hypot(PAGE, 450), 1e-6 * PAGE);
        for (int k = 0; k < 3; k++)
            GPT_NEAR(d[k] / n, views[i][k] / sqrt(vn), 1e-9);
        /* Noisy corners: 16 points off by up to 0.3 px. */
        double src[16][2], dst[16][2], fit[9];
        for (int k = 0; k < 16; k++) {
            src[k][0] = 20 + 93.0 * (k % 4);
            src[k][1] = 20 + 136.0 * (k / 4);
            GPT_REQUIRE(gp__homography_apply(h, src[k][0], src[k][1], &dst[k][0], &dst[k][1]));
            dst[k][0] += 0.3 * sin(1.7 * k + (double)i);
            dst[k][1] += 0.3 * cos(2.3 * k);
        }
        GPT_REQUIRE(gp__homography_fit(16, (const double(*)[2])src, (const double(*)[2])dst, fit));
        GPT_REQUIRE(gp__fit_pose_from_homography(fit, f, 300, 250, c));
        double e[3] = {c[0] - 0.5 * PAGE, -c[1] + 225, -c[2]};
        double en = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        double dot = (e[0] * d[0] + e[1] * d[1] + e[2] * d[2]) / (en * n);
        GPT_CHECK_MSG(acos(fmin(dot, 1.0)) * 180 / PI < 0.5, "view %zu off by %.3f degrees", i,
                      acos(fmin(dot, 1.0)) * 180 / PI);
    }
    double h[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, c[3];
    GPT_CHECK(!gp__fit_pose_from_homography(h, 0, 0, 0, c));
}

/* Detects the markers of a photo made with `c` and checks the homography against the true one
 * to within tol photo pixels. */
static void
check_detection(gp_ctx *ctx, const gp_gamut *truth, const gp_inkmap *page,
                const gp_chart_marker markers[4], const gp__synth_config *c, double tol)
{
    gp_image *photo;
    GPT_OK(gp__synth_photo(ctx, truth, page, c, &photo));
    gp__fit_page_markers pm = {markers, 4};
    gp__fit_pose pose;
    GPT_OK(gp__fit_find_markers(ctx, photo, "photo.exr", &pm, 1, 3, &pose));
    GPT_CHECK(pose.page == 0);
    GPT_CHECK_MSG(pose.markers == 4, "%d markers", pose.markers);
    double err = homography_distance(pose.h, c->h);
    GPT_CHECK_MSG(err < tol, "homography off by %.3f px (rms %.3f)", err, pose.rms_px);
    gp_image_destroy(photo);
}

GP_TEST(markers_survive)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *truth;
    gp_chart_marker markers[4];
    gp_inkmap *page = fixture(ctx, &truth, markers);
    gp__synth_config c = photo_config();
    /* Straight on, one photo pixel per page pixel: the corners' convention (pixel edges). */
    double one[9] = {1, 0, 40, 0, 1, 40, 0, 0, 1};
    memcpy(c.h, one, sizeof one);
    c.supersample = 4;
    check_detection(ctx, truth, page, markers, &c, 0.25);
    c.supersample = 2;
    gp__synth_camera(PAGE, PAGE, c.width, c.height, 20, 10, 0.8, c.h);
    check_detection(ctx, truth, page, markers, &c, 0.5);
    /* Rotation. */
    gp__synth_camera(PAGE, PAGE, c.width, c.height, 0, 75, 0.7, c.h);
    check_detection(ctx, truth, page, markers, &c, 0.5);
    /* Perspective of 45 degrees, turned. */
    gp__synth_camera(PAGE, PAGE, c.width, c.height, 45, -30, 0.8, c.h);
    check_detection(ctx, truth, page, markers, &c, 0.7);
    /* Blur of 2 px (sigma), the markers' cells about 10 px wide as a camera framing the chart
     * sees them (a 24 MP frame over an A4 page: 15 px). */
    gp__synth_config wide = c;
    wide.width = wide.height = 800;
    wide.blur_px = 2;
    gp__synth_camera(PAGE, PAGE, wide.width, wide.height, 30, 15, 0.9, wide.h);
    check_detection(ctx, truth, page, markers, &wide, 0.7);
    /* Four times the exposure, then a quarter, with clipped pixels. */
    c.exposure = 4;
    c.clip_fraction = 0.01;
    check_detection(ctx, truth, page, markers, &c, 0.7);
    c.exposure = 0.25;
    check_detection(ctx, truth, page, markers, &c, 0.7);
    /* Near the mirror: the bare metal around the page glints. */
    gp__fit_geom g;
    light_geometry(0.5, &g, c.light, c.view);
    check_detection(ctx, truth, page, markers, &c, 0.7);
    gp_inkmap_destroy(page);
    gp_gamut_destroy(truth);
    gpt_ctx_destroy(ctx);
}

GP_TEST(markers_refuse_other_photo)
{
    gp_ctx *ctx = gpt_ctx();
    gp_chart_marker markers[4];
    gp_inkmap *page = small_page(ctx, markers);
    gp_image *photo;
    GPT_OK(gp_image_create(ctx, 300, 200, &photo));
    float *px = gp_image_pixels(photo);
    for (int y = 0; y < 200; y++)
        for (int x = 0; x < 300; x++)
            for (int c = 0; c < 3; c++)
                px[((size_t)y * 300 + (size_t)x) * 3 + (size_t)c] =
                    (float)(0.5 + 0.4 * sin(x * 0.05 + c) * cos(y * 0.07));
    gp__fit_page_markers pm = {markers, 4};
    gp__fit_pose pose;
    GPT_CHECK(gp__fit_find_markers(ctx, photo, "holiday.exr", &pm, 1, 3, &pose) ==
              GP_ERR_BAD_INPUT);
    GPT_CHECK(strstr(gpt_last_message(), "holiday.exr") != NULL);
    GPT_CHECK(strstr(gpt_last_message(), "0 of the chart's markers found") != NULL);
    gp_image_destroy(photo);
    gp_inkmap_destroy(page);
    gpt_ctx_destroy(ctx);
}

GP_TEST(sample_patch)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *truth;
    gp_chart_marker markers[4];
    gp_inkmap *page = fixture(ctx, &truth, markers);
    gp__synth_config c = photo_config();
    c.exposure = 3;
    c.clip_fraction = 0.01;
    c.blur_px = 0.7;
    gp_image *photo;
    GPT_OK(gp__synth_photo(ctx, truth, page, &c, &photo));
    double inv[9];
    GPT_REQUIRE(gp__homography_invert(c.h, inv));
    double buf[3][4096];
    gp__fit_scratch scratch = {{buf[0], buf[1], buf[2]}, 4096};
    double clip = gp__fit_clip_level(photo);
    int clipped = 0;
    for (int k = 0; k < 16; k++) {
        double x0 = 120 + (k % 4) * 20, y0 = 120 + (k / 4) * 20, m = 0.2 * 20;
        gp__fit_sample s;
        gp__fit_sample_rect(photo, c.h, inv, x0 + m, y0 + m, x0 + 20 - m, y0 + 20 - m, clip,
                            &scratch, &s);
        GPT_CHECK(s.used > 50);
        clipped += s.clipped;
        uint8_t ink[4] = {(uint8_t)(85 * (k % 4)), (uint8_t)(85 * (k / 4)), 255,
                          (uint8_t)(k % 2 ? 255 : 0)};
        float f[4] = {ink[0], ink[1], ink[2], ink[3]};
        gp_blend b;
        gp_gamut_blend(truth, f, &b);
        for (int ch = 0; ch < 3; ch++) {
            double want = 0;
            for (int j = 0; j < b.count; j++)
                want += b.weight[j] * gp_ward_eval(&gp_gamut_samples_const(truth)[b.index[j]], ch,
                                                   c.light, c.view);
            want *= c.exposure * c.light[2];
            /* Within 4 standard errors, and the standard error honest (under 1%). */
            GPT_CHECK_MSG(fabs(s.mean[ch] - want) < 4 * s.stderr_[ch] + 1e-3 * want,
                          "patch %d ch %d: %g against %g (se %g)", k, ch, s.mean[ch], want,
                          s.stderr_[ch]);
            GPT_CHECK(s.stderr_[ch] < 0.01 * want + 1e-4);
        }
    }
    /* 1% of about 16 x 100 pixels are clipped and left out. */
    GPT_CHECK_MSG(clipped >= 4 && clipped <= 50, "%d clipped", clipped);
    gp_image_destroy(photo);
    gp_inkmap_destroy(page);
    gp_gamut_destroy(truth);
    gpt_ctx_destroy(ctx);
}

GP_TEST(geometry_file)
{
    gp_ctx *ctx = gpt_ctx();
    static const char text[] =
        "{\"photos\": [{\"file\": \"dir/a.exr\", \"scenario\": \"light\", \"half_angle_deg\": 5},"
        " {\"file\": \"b.exr\", \"scenario\": \"tilt\", \"half_angle_deg\": 7,"
        " \"separation_deg\": 40},"
        " {\"file\": \"c.exr\", \"light\": [0, 0, 2], \"camera\": [1, 0, 1],"
        " \"focal_length_mm\": 50, \"sensor_width_mm\": 23.5},"
        " {\"file\": \"e.exr\", \"scenario\": \"light\", \"half_angle_deg\": 5,"
        " \"focal_length_px\": 4100}]}";
    gpt_write_file(gpt_tmp("geo.json"), text, sizeof text - 1);
    const char *paths[4] = {"shots/a.exr", "b.exr", "c.exr", "e.exr"};
    gp_fit_photo ph[4];
    GPT_OK(gp_fit_geometry_read(ctx, gpt_tmp("geo.json"), paths, 4, ph));
    /* The scenarios as the viewing makes them (gp_viewing_angles_deg). */
    static const gp_scenario sc[2] = {GP_SCENARIO_LIGHT, GP_SCENARIO_TILT};
    static const double half[2] = {5, 7};
    for (int i = 0; i < 2; i++) {
        gp_viewing_config vc = GP_VIEWING_INIT;
        vc.scenario = sc[i];
        vc.separation_deg = 40;
        vc.frames = 1;
        vc.half_angles_listed = 1;
        vc.half_angles_deg[0] = half[i];
        gp_viewing *vw;
        GPT_OK(gp_viewing_create(ctx, &vc, &vw));
        double tl, tv;
        gp_viewing_angles_deg(vw, 0, &tl, &tv);
        GPT_NEAR(atan2(ph[i].light[0], ph[i].light[2]) * 180 / PI, tl, 1e-9);
        GPT_NEAR(atan2(ph[i].view[0], ph[i].view[2]) * 180 / PI, tv, 1e-9);
        gp_viewing_destroy(vw);
    }
    GPT_CHECK(ph[2].light[2] == 2 && ph[2].view[0] == 1);
    /* The focal lengths: none (a distant camera), in mm with the sensor, in pixels. */
    GPT_CHECK(ph[0].focal_px == 0 && ph[0].focal_mm == 0 && ph[0].sensor_mm == 0);
    GPT_CHECK(ph[2].focal_mm == 50 && ph[2].sensor_mm == 23.5 && ph[2].focal_px == 0);
    GPT_CHECK(ph[3].focal_px == 4100 && ph[3].focal_mm == 0);
    /* A focal length in mm without the sensor's width, or in both units, is refused. */
    static const struct {
        const char *entry, *why;
    } bad[] = {
        {"\"focal_length_mm\": 50", "needs \"sensor_width_mm\""},
        {"\"focal_length_mm\": 50, \"sensor_width_mm\": 36, \"focal_length_px\": 900", "give one"},
        {"\"focal_length_px\": -3", "outside 1-1e7"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char doc[512];
        int len = snprintf(doc, sizeof doc,
                           "{\"photos\": [{\"file\": \"a.exr\", \"scenario\": \"light\", "
                           "\"half_angle_deg\": 5, %s}]}",
                           bad[i].entry);
        gpt_write_file(gpt_tmp("bad.json"), doc, (size_t)len);
        const char *one[1] = {"a.exr"};
        GPT_CHECK(gp_fit_geometry_read(ctx, gpt_tmp("bad.json"), one, 1, ph) == GP_ERR_BAD_INPUT);
        GPT_CHECK_MSG(strstr(gpt_last_message(), "photos[0] ('a.exr')") != NULL &&
                          strstr(gpt_last_message(), bad[i].why) != NULL,
                      "%s", gpt_last_message());
    }
    /* A photo without an entry is named, with the file. */
    const char *more[2] = {"a.exr", "d.exr"};
    GPT_CHECK(gp_fit_geometry_read(ctx, gpt_tmp("geo.json"), more, 2, ph) == GP_ERR_BAD_INPUT);
    GPT_CHECK(strstr(gpt_last_message(), "geo.json: no entry for the photograph 'd.exr'") != NULL);
    /* Allocation failures: each refused cleanly, no leak. */
    for (long n = 1; n < 20; n++) {
        gpt_fail_allocation(n);
        gp_status st = gp_fit_geometry_read(ctx, gpt_tmp("geo.json"), paths, 4, ph);
        gpt_fail_allocation(0);
        GPT_CHECK(st == GP_OK || st == GP_ERR_NOMEM);
        if (st == GP_OK)
            break;
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(geometry_matches_ward_eval), GPT_CASE(channel_exact), GPT_CASE(channel_noisy),
             GPT_CASE(channel_too_few), GPT_CASE(scales_recovered), GPT_CASE(homography_fit_exact),
             GPT_CASE(pose_from_homography), GPT_CASE(markers_survive),
             GPT_CASE(markers_refuse_other_photo), GPT_CASE(sample_patch), GPT_CASE(geometry_file))
