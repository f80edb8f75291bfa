/* SPDX-License-Identifier: MIT */
/* Viewing conditions: the frames' geometry of both scenarios and every setting that makes no
 * sense, named with its frame. */
#include "gptest.h"
#include "internal.h"
#include "appearance/probe.h"
#include "appearance/viewing.h"
#include "image/image.h"

#include <math.h>
#include <string.h>

static void
expect_invalid(const gp_viewing_config *c, const char *a, const char *b)
{
    gp_ctx *ctx = gpt_ctx();
    gp_viewing *vw = (gp_viewing *)1;
    gp_status st = gp_viewing_create(ctx, c, &vw);
    GPT_CHECK_MSG(st == GP_ERR_INVALID_ARG, "status %s, expected GP_ERR_INVALID_ARG for '%s'",
                  gp_status_name(st), a);
    GPT_CHECK(vw == NULL);
    const char *msg = gp_ctx_last_error(ctx);
    GPT_CHECK_MSG(strstr(msg, a) != NULL, "'%s' lacks '%s'", msg, a);
    if (b)
        GPT_CHECK_MSG(strstr(msg, b) != NULL, "'%s' lacks '%s'", msg, b);
    gpt_ctx_destroy(ctx);
}

GP_TEST(light_scenario)
{
    gp_ctx *ctx = gpt_ctx();
    gp_viewing_config c = GP_VIEWING_INIT;
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    GPT_CHECK(gp_viewing_frames(vw) == 20);
    for (int t = 0; t < 20; t++) {
        double th = 45.0 * t / 19, l, v;
        GPT_NEAR(gp_viewing_half_angle_deg(vw, t), th, 1e-12);
        gp_viewing_angles_deg(vw, t, &l, &v);
        GPT_NEAR(v, 45, 1e-12);
        GPT_NEAR(l, 2 * th - 45, 1e-12);
        /* the half angle is the mean of the two polar angles in the plane */
        GPT_NEAR((l + v) / 2, th, 1e-12);
        GPT_CHECK(gp__viewing_tilt(vw, t) == 0);
    }
    double l0;
    gp_viewing_angles_deg(vw, 0, &l0, NULL);
    GPT_NEAR(l0, -45, 1e-12); /* frame 0 is the mirror direction */
    GPT_CHECK(isnan(gp_viewing_half_angle_deg(vw, 20)));
    gp_viewing_destroy(vw);
    gpt_ctx_destroy(ctx);
}

GP_TEST(tilt_scenario)
{
    gp_ctx *ctx = gpt_ctx();
    gp_viewing_config c = GP_VIEWING_INIT;
    c.scenario = GP_SCENARIO_TILT;
    c.separation_deg = 50;
    c.frames = 11;
    c.half_angle_min_deg = 5;
    c.half_angle_max_deg = 25;
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    for (int t = 0; t < 11; t++) {
        double th = 5 + 2.0 * t, l, v;
        GPT_NEAR(gp_viewing_half_angle_deg(vw, t), th, 1e-12);
        gp_viewing_angles_deg(vw, t, &l, &v);
        GPT_NEAR(v, 25 - th, 1e-12);
        GPT_NEAR(l, -(25 + th), 1e-12);
        GPT_NEAR(v - l, 50, 1e-12); /* light and view stay 50 degrees apart */
        GPT_NEAR(gp__viewing_tilt(vw, t), th * 3.14159265358979323846 / 180, 1e-12);
    }
    gp_viewing_destroy(vw);
    /* One frame: the first half angle. */
    c.frames = 1;
    c.half_angle_max_deg = 5;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    GPT_NEAR(gp_viewing_half_angle_deg(vw, 0), 5, 1e-12);
    gp_viewing_destroy(vw);
    gpt_ctx_destroy(ctx);
}

GP_TEST(bad_settings)
{
    gp_viewing_config c = GP_VIEWING_INIT;
    c.frames = 0;
    expect_invalid(&c, "frames is 0", NULL);
    c.frames = 257;
    expect_invalid(&c, "frames is 257", NULL);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.view_angle_deg = 10;
    c.half_angle_max_deg = 60;
    /* light at 2 th - 10 >= 90 from th = 50, first reached in frame 16 (th = 50.5) */
    expect_invalid(&c, "frame 16 (half angle", "view_angle_deg 10, half_angle_max_deg 60");
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.view_angle_deg = 90;
    expect_invalid(&c, "view_angle_deg 90", NULL);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.scenario = GP_SCENARIO_TILT;
    c.separation_deg = 120;
    /* light at -(60 + th): below the horizon from th = 30, frame 13 (th = 30.79) */
    expect_invalid(&c, "frame 13", "separation_deg 120");
    c.separation_deg = 180;
    expect_invalid(&c, "separation_deg 180", NULL);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.half_angle_max_deg = 0;
    expect_invalid(&c, "half_angle_max_deg 0 is not above half_angle_min_deg 0", NULL);
    c.half_angle_max_deg = NAN;
    expect_invalid(&c, "half_angle_max_deg", NULL);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.light_rgb[1] = -1;
    expect_invalid(&c, "light_rgb (1, -1, 1)", NULL);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.ambient_ratio = -0.5;
    expect_invalid(&c, "ambient_ratio -0.5", NULL);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.ambient_rgb[2] = INFINITY;
    expect_invalid(&c, "ambient_rgb", NULL);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.light_rgb[0] = c.light_rgb[1] = c.light_rgb[2] = 0;
    c.ambient_ratio = 0;
    expect_invalid(&c, "nothing lights the print", NULL);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.normalize = (gp_normalize)7;
    expect_invalid(&c, "normalize 7", NULL);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.scenario = (gp_scenario)3;
    expect_invalid(&c, "scenario 3", NULL);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.size = 8;
    expect_invalid(&c, "gp_viewing_config.size", NULL);
}

GP_TEST(probe_errors)
{
    gp_ctx *ctx = gpt_ctx();
    /* not 2:1 */
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 8, 8, &img));
    for (int i = 0; i < 8 * 8 * 3; i++)
        gp_image_pixels(img)[i] = 1;
    const char *square = gpt_tmp("square.pfm");
    GPT_OK(gp_image_write(ctx, img, square, NULL));
    gp_image_destroy(img);
    gp_viewing_config c = GP_VIEWING_INIT;
    c.probe_path = square;
    gp_viewing *vw;
    GPT_CHECK(gp_viewing_create(ctx, &c, &vw) == GP_ERR_BAD_INPUT);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "square.pfm: probe is 8x8") != NULL);
    /* black */
    GPT_OK(gp_image_create(ctx, 8, 4, &img));
    const char *black = gpt_tmp("black.pfm");
    GPT_OK(gp_image_write(ctx, img, black, NULL));
    gp_image_destroy(img);
    c.probe_path = black;
    GPT_CHECK(gp_viewing_create(ctx, &c, &vw) == GP_ERR_BAD_INPUT);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "black.pfm: probe is black") != NULL);
    /* missing */
    c.probe_path = gpt_tmp("none.exr");
    GPT_CHECK(gp_viewing_create(ctx, &c, &vw) == GP_ERR_IO);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "none.exr") != NULL);
    gpt_ctx_destroy(ctx);
}

GP_TEST(probe_path_copied)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 16, 8, &img));
    for (int i = 0; i < 16 * 8 * 3; i++)
        gp_image_pixels(img)[i] = (float)(i % 7);
    char path[1024];
    snprintf(path, sizeof path, "%s", gpt_tmp("probe.pfm"));
    GPT_OK(gp_image_write(ctx, img, path, NULL));
    gp_image_destroy(img);
    gp_viewing_config c = GP_VIEWING_INIT;
    c.probe_path = path;
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    char saved[1024];
    snprintf(saved, sizeof saved, "%s", path);
    path[0] = 'X';
    GPT_CHECK(strcmp(gp_viewing_get_config(vw)->probe_path, saved) == 0);
    /* Scaled to a mean luminance of ambient_ratio over the sphere. */
    const gp__probe *p = gp__viewing_probe(vw);
    GPT_REQUIRE(p != NULL);
    double mean = 0;
    for (int j = 0; j < 8; j++) {
        double omega =
            2 * 3.14159265358979323846 / 16 *
            (cos(3.14159265358979323846 * j / 8) - cos(3.14159265358979323846 * (j + 1) / 8));
        for (int i = 0; i < 16; i++)
            mean += gp_luminance(p->rgb + 3 * (j * 16 + i)) * omega;
    }
    GPT_NEAR(mean / (4 * 3.14159265358979323846), 0.01, 1e-7);
    gp_viewing_destroy(vw);
    /* allocation failures: each fails cleanly */
    c.probe_path = saved;
    for (long n = 1; n < 30; n++) {
        gpt_fail_allocation(n);
        gp_viewing *v2 = NULL;
        gp_status st = gp_viewing_create(ctx, &c, &v2);
        gpt_fail_allocation(0);
        GPT_CHECK(st == GP_OK || st == GP_ERR_NOMEM);
        gp_viewing_destroy(v2);
        if (st == GP_OK)
            break;
    }
    gpt_ctx_destroy(ctx);
}

/* Listed half angles: the frames are where the list says, its ends are the min and max, and a
 * list that does not strictly rise is refused naming the entry. */
GP_TEST(listed_half_angles)
{
    gp_ctx *ctx = gpt_ctx();
    gp_viewing_config c = GP_VIEWING_INIT;
    const double at[4] = {2, 3.5, 7, 20};
    c.frames = 4;
    c.half_angles_listed = 1;
    memcpy(c.half_angles_deg, at, sizeof at);
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    for (int t = 0; t < 4; t++) {
        double l, v;
        GPT_NEAR(gp_viewing_half_angle_deg(vw, t), at[t], 1e-12);
        gp_viewing_angles_deg(vw, t, &l, &v);
        GPT_NEAR(l, 2 * at[t] - 45, 1e-12);
    }
    GPT_NEAR(gp_viewing_get_config(vw)->half_angle_min_deg, 2, 1e-12);
    GPT_NEAR(gp_viewing_get_config(vw)->half_angle_max_deg, 20, 1e-12);
    gp_viewing_destroy(vw);
    gpt_ctx_destroy(ctx);
    c.half_angles_deg[2] = 3.5;
    expect_invalid(&c, "half_angles_deg[2]", "strictly rising");
    c.half_angles_deg[2] = NAN;
    expect_invalid(&c, "half_angles_deg[2]", NULL);
}

/* The virtual press (16 levels) and the default viewing fitted to it. */
static void
fitted_to_virtual_press(gp_ctx *ctx, gp_gamut **g, gp_viewing_config *c)
{
    GPT_OK(gp_gamut_virtual(ctx, NULL, 16, g));
    *c = (gp_viewing_config)GP_VIEWING_INIT;
    GPT_OK(gp_viewing_fit_gamut(ctx, c, *g));
}

/* Fitted to the virtual press, the frames start where its darkest ink falls to 1/16 of the
 * white (4.5 degrees), rise strictly, end at most at half_angle_max_deg, and are densest where the
 * gamut changes fastest (near the first frame); the press's range reaches beyond the last frame. */
GP_TEST(frames_placed_where_the_press_changes)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    gp_viewing_config c;
    fitted_to_virtual_press(ctx, &g, &c);
    GPT_CHECK(c.half_angles_listed == 1);
    GPT_NEAR(c.half_angles_deg[0], 4.5, 1e-9);
    for (int t = 1; t < c.frames; t++)
        GPT_CHECK_MSG(c.half_angles_deg[t] > c.half_angles_deg[t - 1], "frame %d", t);
    const double last = c.half_angles_deg[c.frames - 1];
    fprintf(stderr, "frames %.2f to %.2f; the press changes from %.2f to %.2f\n",
            c.half_angles_deg[0], last, c.press_changes_from_deg, c.press_changes_to_deg);
    GPT_CHECK(last > 6 && last < 12);
    GPT_NEAR(c.half_angle_max_deg, last, 1e-12);
    GPT_NEAR(c.press_changes_from_deg, 4.5, 1e-9);
    GPT_CHECK(c.press_changes_to_deg > 12 && c.press_changes_to_deg < 25);
    /* steps grow away from the mirror, where the gamut changes more slowly */
    GPT_CHECK(c.half_angles_deg[c.frames - 1] - c.half_angles_deg[c.frames - 2] >
              2 * (c.half_angles_deg[1] - c.half_angles_deg[0]));
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    GPT_NEAR(gp_viewing_half_angle_deg(vw, 7), c.half_angles_deg[7], 1e-12);
    gp_viewing_destroy(vw);
    /* a given list, or even frames, stand */
    gp_viewing_config even = GP_VIEWING_INIT;
    even.half_angles_auto = 0;
    GPT_OK(gp_viewing_fit_gamut(ctx, &even, g));
    GPT_CHECK(even.half_angles_listed == 0);
    GPT_NEAR(even.half_angle_min_deg, 4.5, 1e-9);
    GPT_NEAR(even.half_angle_max_deg, 45, 1e-12);
    gp_viewing_config again = c;
    GPT_OK(gp_viewing_fit_gamut(ctx, &again, g));
    GPT_CHECK(memcmp(again.half_angles_deg, c.half_angles_deg, sizeof c.half_angles_deg) == 0);
    /* a lower max ends the frames there */
    gp_viewing_config low = GP_VIEWING_INIT;
    low.half_angle_max_deg = 6;
    GPT_OK(gp_viewing_fit_gamut(ctx, &low, g));
    GPT_CHECK(low.half_angles_listed == 1 && low.half_angles_deg[low.frames - 1] <= 6 + 1e-9);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

/* The sweep around a viewing's frames, and frames moved to where a sweep shows them: a made-up
 * sweep that falls 1 stop a degree from 2 stops at 3.5 degrees, stalls at -1 from 6.5 to 7,
 * jumps to -2 by 7.125, falls on to its darkest, -4, and has one sample that shows nothing. */
GP_TEST(frames_moved_where_shown)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    gp_viewing_config c;
    fitted_to_virtual_press(ctx, &g, &c);
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    double s[20], se[GP_MAX_FRAMES];
    for (int t = 0; t < 20; t++)
        s[t] = 1.5 - 0.3 * t;
    gp_viewing_config sw;
    GPT_OK(gp_viewing_sweep_config(ctx, vw, s, &sw, se));
    /* the virtual press's frames, 4.5 to 7 degrees: 3.5 to 10, 1/8 degree apart */
    GPT_CHECK(sw.frames == 53 && sw.half_angles_listed == 1);
    GPT_NEAR(sw.half_angles_deg[0], 3.5, 1e-9);
    GPT_NEAR(sw.half_angles_deg[52], 10, 1e-9);
    GPT_NEAR(se[0], 1.5, 1e-12);
    GPT_NEAR(se[52], 1.5 - 0.3 * 19, 1e-12);
    gp_viewing *swv;
    GPT_OK(gp_viewing_create(ctx, &sw, &swv));
    GPT_CHECK(gp_viewing_frames(swv) == 53);
    gp_viewing_destroy(swv);
    /* frames near the mirror: the sweep starts at it, not across it */
    gp_viewing_config near = GP_VIEWING_INIT;
    near.half_angles_auto = near.half_angle_min_auto = 0;
    near.half_angle_min_deg = 0.5;
    near.half_angle_max_deg = 2;
    gp_viewing *nv;
    GPT_OK(gp_viewing_create(ctx, &near, &nv));
    gp_viewing_config nsw;
    GPT_OK(gp_viewing_sweep_config(ctx, nv, s, &nsw, se));
    GPT_CHECK(nsw.frames == 41);
    GPT_NEAR(nsw.half_angles_deg[0], 0, 1e-12);
    GPT_NEAR(nsw.half_angles_deg[40], 5, 1e-9);
    gp_viewing_destroy(nv);
    double shown[GP_MAX_FRAMES], ssim[GP_MAX_FRAMES];
    for (int k = 0; k < sw.frames; k++) {
        const double a = sw.half_angles_deg[k];
        shown[k] = a <= 6.5 ? 2 - (a - 3.5) : (a <= 7 ? -1 : fmax(-2 - (a - 7.125), -4));
        ssim[k] = 0.9;
    }
    ssim[4] = 0; /* 4.0 degrees shows nothing: skipped, the sweep linear across it */
    shown[4] = 100;
    gp_viewing_config moved = c;
    GPT_OK(gp_viewing_where_shown(ctx, &sw, shown, ssim, s, 20, &moved));
    GPT_CHECK(moved.half_angles_listed == 1 && moved.half_angles_auto == 0 && moved.frames == 20);
    for (int t = 0; t < 20; t++) {
        const double e = s[t], a = moved.half_angles_deg[t];
        if (t > 0)
            GPT_CHECK(a > moved.half_angles_deg[t - 1]);
        if (e >= -1) /* on the first fall: 3.5 + (2 - e) degrees */
            GPT_NEAR(a, 3.5 + (2 - e), 1e-9);
        else if (e > -2) /* in the jump, linear from 7 to 7.125 */
            GPT_NEAR(a, 7 + 0.125 * (-1 - e), 1e-9);
        else if (e >= -4) /* on the second fall */
            GPT_NEAR(a, 7.125 + (-2 - e), 1e-9);
        else /* darker than the sweep shows: where it shows its darkest */
            GPT_NEAR(a, 9.125, 1e-9);
    }
    /* a rising schedule on a rising sweep is the same, mirrored */
    double rs[20], rshown[GP_MAX_FRAMES];
    for (int t = 0; t < 20; t++)
        rs[t] = -s[t];
    for (int k = 0; k < sw.frames; k++)
        rshown[k] = -shown[k];
    gp_viewing_config rising = c;
    GPT_OK(gp_viewing_where_shown(ctx, &sw, rshown, ssim, rs, 20, &rising));
    GPT_CHECK(memcmp(rising.half_angles_deg, moved.half_angles_deg, 20 * sizeof(double)) == 0);
    /* a sweep that is one picture puts every frame at its start */
    for (int k = 0; k < sw.frames; k++)
        shown[k] = -0.6;
    GPT_OK(gp_viewing_where_shown(ctx, &sw, shown, ssim, s, 20, &moved));
    GPT_NEAR(moved.half_angles_deg[19] - moved.half_angles_deg[0], 0.019, 1e-9);
    /* nothing shown anywhere, or no sweep */
    for (int k = 0; k < sw.frames; k++)
        ssim[k] = 0;
    GPT_CHECK(gp_viewing_where_shown(ctx, &sw, shown, ssim, s, 20, &moved) == GP_ERR_BAD_INPUT);
    gp_viewing_config unlisted = GP_VIEWING_INIT;
    GPT_CHECK(gp_viewing_where_shown(ctx, &unlisted, shown, ssim, s, 20, &moved) ==
              GP_ERR_INVALID_ARG);
    gp_viewing_destroy(vw);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(light_scenario), GPT_CASE(tilt_scenario), GPT_CASE(bad_settings),
             GPT_CASE(probe_errors), GPT_CASE(probe_path_copied), GPT_CASE(listed_half_angles),
             GPT_CASE(frames_placed_where_the_press_changes), GPT_CASE(frames_moved_where_shown))
