/* SPDX-License-Identifier: MIT */
/* The calibration fit's parts (src/fit_*.c): the Ward fit of one channel (noise-free data give
 * the parameters back, noisy data within their noise), the exposure scales from the reference
 * blocks, the patch sampler, and marker detection on synthetic photographs. */
#include "gptest.h"
#include "fit_internal.h"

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
    GPT_OK(gp__fit_scales(ctx, g, NH, &w, &m, NULL, scale, &wf, &mf));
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
    GPT_CHECK(gp__fit_scales(ctx, g, NH, &w, &m, names, scale, &wf, &mf) == GP_ERR_BAD_INPUT);
    GPT_CHECK(strstr(gpt_last_message(), "second.exr") != NULL);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(geometry_matches_ward_eval), GPT_CASE(channel_exact), GPT_CASE(channel_noisy),
             GPT_CASE(channel_too_few), GPT_CASE(scales_recovered))
