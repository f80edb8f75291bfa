/* SPDX-License-Identifier: MIT */
/* The virtual press: its physics (white widens the lobe, colour never adds light, a colour ink
 * is dark in its own channel at the mirror), its parameters and their file. */
#include "gptest.h"
#include "internal.h"

#include <math.h>
#include <string.h>

/* Sample index of level indices on an n^4 grid. */
static size_t
index4(int n, int ir, int ig, int ib, int iw)
{
    return (((size_t)ir * (size_t)n + (size_t)ig) * (size_t)n + (size_t)ib) * (size_t)n +
           (size_t)iw;
}

GP_TEST(bare_foil_and_full_white)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    GPT_OK(gp_gamut_virtual(ctx, NULL, 16, &g));
    GPT_CHECK(gp_gamut_sample_count(g) == 65536);
    gp_press_params p;
    gp_press_params_default(&p);
    const gp_ward *s = gp_gamut_samples_const(g);
    const gp_ward *foil = &s[index4(16, 15, 15, 15, 0)];
    for (int ch = 0; ch < 3; ch++) {
        /* No ink at all is the substrate itself. */
        GPT_NEAR(foil->rho_s[ch], p.substrate_rho_s[ch], 1e-6);
        GPT_NEAR(foil->rho_d[ch], p.substrate_rho_d, 1e-6);
        GPT_NEAR(foil->alpha[ch], p.substrate_alpha, 1e-4);
        /* Full white, no colour: the white ink's diffuse reflectance (calibrated on the mean
         * channel), a small residual gloss, a lobe between the metal's and the white's. */
        const gp_ward *white = &s[index4(16, 15, 15, 15, 15)];
        GPT_NEAR(white->rho_d[ch], p.white_rho_d, 0.01);
        GPT_CHECK(white->rho_s[ch] < 0.15 && white->rho_s[ch] > p.surface_reflection);
        GPT_CHECK(white->alpha[ch] > 2 * p.substrate_alpha && white->alpha[ch] <= p.white_alpha);
    }
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(white_widens_lobe)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    GPT_OK(gp_gamut_virtual(ctx, NULL, 16, &g));
    const gp_ward *s = gp_gamut_samples_const(g);
    int bad = 0;
    for (int ir = 0; ir < 16; ir++)
        for (int ig = 0; ig < 16; ig++)
            for (int ib = 0; ib < 16; ib++)
                for (int iw = 0; iw + 1 < 16; iw++)
                    for (int ch = 0; ch < 3; ch++) {
                        float a0 = s[index4(16, ir, ig, ib, iw)].alpha[ch];
                        float a1 = s[index4(16, ir, ig, ib, iw + 1)].alpha[ch];
                        if (!(a1 > a0) && bad++ < 5)
                            gpt_fail_at(__FILE__, __LINE__, "rgb %d,%d,%d w %d->%d ch %d: %g, %g",
                                        ir, ig, ib, iw, iw + 1, ch, (double)a0, (double)a1);
                    }
    GPT_CHECK(bad == 0);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

/* Checks that every step toward more colour ink (a lower r, g or b) darkens or keeps every
 * frame and channel of the appearance table. */
static void
check_colour_darkens(gp_ctx *ctx, const gp_gamut *g, const gp_viewing_config *config)
{
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, config, &vw));
    gp_appearance *a;
    GPT_OK(gp_appearance_compute(ctx, g, vw, &a));
    const float *A = gp_appearance_table(a);
    const int T = gp_appearance_frames(a);
    long bad = 0;
    for (int ir = 0; ir < 16; ir++)
        for (int ig = 0; ig < 16; ig++)
            for (int ib = 0; ib < 16; ib++)
                for (int iw = 0; iw < 16; iw++) {
                    size_t k = index4(16, ir, ig, ib, iw);
                    size_t less[3] = {ir < 15 ? index4(16, ir + 1, ig, ib, iw) : k,
                                      ig < 15 ? index4(16, ir, ig + 1, ib, iw) : k,
                                      ib < 15 ? index4(16, ir, ig, ib + 1, iw) : k};
                    for (int c = 0; c < 3; c++) {
                        if (less[c] == k)
                            continue;
                        for (int i = 0; i < T * 3; i++) {
                            float more_ink = A[k * (size_t)T * 3 + (size_t)i];
                            float less_ink = A[less[c] * (size_t)T * 3 + (size_t)i];
                            if (more_ink > less_ink * (1 + 1e-6f) && bad++ < 5)
                                gpt_fail_at(__FILE__, __LINE__,
                                            "ink %d,%d,%d,%d: more of ink %c brightens frame %d "
                                            "channel %d: %g > %g",
                                            ir, ig, ib, iw, "CMY"[c], i / 3, i % 3,
                                            (double)more_ink, (double)less_ink);
                        }
                    }
                }
    GPT_CHECK(bad == 0);
    gp_appearance_destroy(a);
    gp_viewing_destroy(vw);
}

GP_TEST(colour_never_adds_light)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    GPT_OK(gp_gamut_virtual(ctx, NULL, 16, &g));
    gp_viewing_config c = GP_VIEWING_INIT;
    check_colour_darkens(ctx, g, &c);
    c.scenario = GP_SCENARIO_TILT;
    c.ambient_ratio = 0.2;
    check_colour_darkens(ctx, g, &c);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(colour_dark_at_mirror)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    GPT_OK(gp_gamut_virtual(ctx, NULL, 16, &g));
    gp_viewing_config c = GP_VIEWING_INIT;
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    gp_appearance *a;
    GPT_OK(gp_appearance_compute(ctx, g, vw, &a));
    const float *A = gp_appearance_table(a);
    const size_t T = (size_t)gp_appearance_frames(a);
    const float *foil = A + index4(16, 15, 15, 15, 0) * T * 3;
    /* Full cyan, magenta, yellow on bare foil, each darkest in the channel it absorbs, in the
     * mirror frame (frame 0), where the metal's lobe shows the filter most. */
    const size_t ink[3] = {index4(16, 0, 15, 15, 0), index4(16, 15, 0, 15, 0),
                           index4(16, 15, 15, 0, 0)};
    for (int c3 = 0; c3 < 3; c3++) {
        const float *x = A + ink[c3] * T * 3;
        for (int ch = 0; ch < 3; ch++) {
            if (ch != c3)
                GPT_CHECK_MSG(x[c3] < x[ch], "ink %c: channel %d %g not below %d %g", "CMY"[c3], c3,
                              (double)x[c3], ch, (double)x[ch]);
        }
        GPT_CHECK(x[c3] < 0.2f * foil[c3]);
    }
    gp_appearance_destroy(a);
    gp_viewing_destroy(vw);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(levels)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g = (gp_gamut *)1;
    GPT_CHECK(gp_gamut_virtual(ctx, NULL, 1, &g) == GP_ERR_INVALID_ARG && g == NULL);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "1 levels") != NULL);
    GPT_CHECK(gp_gamut_virtual(ctx, NULL, 257, &g) == GP_ERR_INVALID_ARG);
    GPT_OK(gp_gamut_virtual(ctx, NULL, 2, &g));
    GPT_CHECK(gp_gamut_sample_count(g) == 16);
    GPT_CHECK(gp_gamut_get_levels(g)->value[3][1] == 255.0f);
    gp_gamut_destroy(g);
    GPT_OK(gp_gamut_virtual(ctx, NULL, 7, &g));
    GPT_CHECK(gp_gamut_get_levels(g)->value[0][3] == 127.5f);
    gp_gamut_destroy(g);
    /* 256 levels would be 2^32 samples: refused by the allocation limit, not by a crash. */
    GPT_CHECK(gp_gamut_virtual(ctx, NULL, 256, &g) == GP_ERR_LIMIT);
    gpt_ctx_destroy(ctx);
}

GP_TEST(params_file)
{
    gp_ctx *ctx = gpt_ctx();
    const char *path = gpt_tmp("press.txt");
    const char *text = "# a sharper foil\n"
                       "substrate_alpha = 0.02\n"
                       "substrate_rho_s = 0.9, 0.91 0.92\r\n"
                       "\n"
                       "density_y = 0.1   # one value for all three filters\n"
                       "white_rho_d=0.65\n";
    gpt_write_file(path, text, strlen(text));
    gp_press_params p;
    gp_press_params_default(&p);
    GPT_OK(gp_press_params_load(ctx, path, &p));
    GPT_CHECK(p.substrate_alpha == 0.02 && p.substrate_rho_s[2] == 0.92);
    GPT_CHECK(p.density[2][0] == 0.1 && p.density[2][2] == 0.1 && p.density[0][0] == 1.52);
    GPT_CHECK(p.white_rho_d == 0.65 && p.white_alpha == 0.2);
    gp_gamut *g;
    GPT_OK(gp_gamut_virtual(ctx, &p, 4, &g));
    GPT_NEAR(gp_gamut_samples_const(g)[index4(4, 3, 3, 3, 0)].alpha[1], 0.02, 1e-6);
    gp_gamut_destroy(g);
    struct {
        const char *text, *expect;
    } bad[] = {
        {"substrate_alpha = 0.02\nshininess = 3\n", "line 2: unknown parameter 'shininess'"},
        {"white_alpha = fast\n", "line 1: white_alpha: 'fast' is not one or three numbers"},
        {"white_alpha = 1 2 3\n", "line 1: white_alpha takes one number"},
        {"white_alpha\n", "line 1: expected 'name = value'"},
        {"substrate_alpha = -1\n", "substrate_alpha (must be in (0, 10])"},
        {"substrate_rho_s = 0.99\nsubstrate_rho_d = 0.1\n", "substrate_rho_s + substrate_rho_d"},
        {"white_rho_d = 0.99\n", "white_rho_d is 0.99"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        gpt_write_file(path, bad[i].text, strlen(bad[i].text));
        gp_press_params q;
        gp_press_params_default(&q);
        GPT_CHECK(gp_press_params_load(ctx, path, &q) == GP_ERR_BAD_INPUT);
        GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), bad[i].expect) != NULL, "'%s' lacks '%s'",
                      gp_ctx_last_error(ctx), bad[i].expect);
        GPT_CHECK(strstr(gp_ctx_last_error(ctx), "press.txt") != NULL);
        GPT_CHECK(q.substrate_alpha == 0.04); /* untouched on failure */
    }
    /* The API checks the same ranges. */
    gp_press_params_default(&p);
    p.white_alpha = 0;
    GPT_CHECK(gp_gamut_virtual(ctx, &p, 4, &g) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "white_alpha") != NULL);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(bare_foil_and_full_white), GPT_CASE(white_widens_lobe),
             GPT_CASE(colour_never_adds_light), GPT_CASE(colour_dark_at_mirror), GPT_CASE(levels),
             GPT_CASE(params_file))
