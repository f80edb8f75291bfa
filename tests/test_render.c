/* SPDX-License-Identifier: MIT */
/*
 * The simulated print (render.c), its compositions, the animated WebP (fmt_webp.c), the viewer's
 * tables (webgl_tables.c) and the HTML report (report_html.c), and the render and report commands.
 */
#include "gptest.h"
#include "image/color.h"
#include "report/webgl_tables.h"
#include "image/image.h"

#include <stdlib.h>
#include <string.h>
#include <webp/demux.h>

/* A small virtual gamut: 6 levels a channel (1,296 samples, each an integer ink) keeps every case
 * fast. */
#define LEVELS 6

typedef struct fixture {
    gp_ctx *ctx;
    gp_gamut *gamut;
    gp_viewing *viewing;
    gp_appearance *table;
} fixture;

static fixture
setup_with(const gp_viewing_config *vc)
{
    fixture f;
    memset(&f, 0, sizeof f);
    f.ctx = gpt_ctx();
    GPT_OK(gp_gamut_virtual(f.ctx, NULL, LEVELS, &f.gamut));
    gp_viewing_config d = GP_VIEWING_INIT;
    GPT_OK(gp_viewing_create(f.ctx, vc ? vc : &d, &f.viewing));
    GPT_OK(gp_appearance_compute(f.ctx, f.gamut, f.viewing, &f.table));
    return f;
}

static fixture
setup(void)
{
    return setup_with(NULL);
}

static void
teardown(fixture *f)
{
    gp_appearance_destroy(f->table);
    gp_viewing_destroy(f->viewing);
    gp_gamut_destroy(f->gamut);
    gpt_ctx_destroy(f->ctx);
}

/* An ink map whose inks vary over every channel, on and off the grid's levels. */
static gp_inkmap *
varied_inkmap(gp_ctx *ctx, int32_t w, int32_t h)
{
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, w, h, &m));
    uint8_t *d = gp_inkmap_data(m);
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++) {
            uint8_t *c = d + ((size_t)y * (size_t)w + (size_t)x) * 4;
            c[0] = (uint8_t)(x * 255 / (w > 1 ? w - 1 : 1));
            c[1] = (uint8_t)(y * 255 / (h > 1 ? h - 1 : 1));
            c[2] = (uint8_t)((x * 37 + y * 11) % 256);
            c[3] = (uint8_t)((x + y) * 255 / (w + h - 2 > 0 ? w + h - 2 : 1));
        }
    return m;
}

static gp_inkmap *
uniform_inkmap(gp_ctx *ctx, int32_t w, int32_t h, const uint8_t ink[4])
{
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, w, h, &m));
    uint8_t *d = gp_inkmap_data(m);
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
        memcpy(d + i * 4, ink, 4);
    return m;
}

/* The weight of level i of one axis for value x, by the definition of a multilinear blend
 * (written here independently of gp_gamut_blend). */
static double
axis_weight(const gp_gamut_levels *lv, int c, int i, double x)
{
    const float *v = lv->value[c];
    int n = lv->count[c];
    if (x <= v[0])
        return i == 0;
    if (x >= v[n - 1])
        return i == n - 1;
    for (int j = 0; j + 1 < n; j++)
        if (x >= v[j] && x < v[j + 1]) {
            double t = (x - v[j]) / (v[j + 1] - v[j]);
            return i == j ? 1 - t : (i == j + 1 ? t : 0);
        }
    return 0;
}

GP_TEST(uniform_inkmap_equals_table)
{
    fixture f = setup();
    const gp_gamut_levels *lv = gp_gamut_get_levels(f.gamut);
    const int T = gp_appearance_frames(f.table);
    const float *A = gp_appearance_table(f.table);
    /* Samples on the grid: each pixel shows exactly its table row, in every frame. */
    const size_t ks[] = {0, 1, 77, 311, gp_gamut_sample_count(f.gamut) - 1};
    for (size_t n = 0; n < sizeof ks / sizeof ks[0]; n++) {
        float inkf[4];
        gp_gamut_sample_ink(f.gamut, ks[n], inkf);
        uint8_t ink[4];
        for (int c = 0; c < 4; c++)
            ink[c] = (uint8_t)lrintf(inkf[c]);
        gp_inkmap *m = uniform_inkmap(f.ctx, 6, 4, ink);
        gp_image *frames[256];
        GPT_OK(gp_render_frames(f.ctx, f.gamut, f.table, m, NULL, frames));
        for (int t = 0; t < T; t++) {
            const float *p = gp_image_pixels_const(frames[t]);
            for (size_t i = 0; i < 24; i++)
                for (int ch = 0; ch < 3; ch++)
                    GPT_NEAR(p[i * 3 + (size_t)ch],
                             fminf(A[(ks[n] * (size_t)T + (size_t)t) * 3 + (size_t)ch], 1.0f),
                             1e-7);
            gp_image_destroy(frames[t]);
        }
        gp_inkmap_destroy(m);
    }
    /* An ink between levels on every axis: the blend of the 16 corners. */
    const uint8_t ink[4] = {40, 100, 170, 230};
    gp_inkmap *m = uniform_inkmap(f.ctx, 3, 2, ink);
    for (int t = 0; t < T; t += 7) {
        gp_image *img;
        GPT_OK(gp_render_frame(f.ctx, f.gamut, f.table, m, t, 1.0, &img));
        double want[3] = {0, 0, 0};
        for (size_t k = 0; k < gp_gamut_sample_count(f.gamut); k++) {
            size_t r = k;
            int idx[4];
            for (int c = 3; c >= 0; c--) {
                idx[c] = (int)(r % (size_t)lv->count[c]);
                r /= (size_t)lv->count[c];
            }
            double wgt = 1;
            for (int c = 0; c < 4; c++)
                wgt *= axis_weight(lv, c, idx[c], ink[c]);
            for (int ch = 0; ch < 3; ch++)
                want[ch] += wgt * A[(k * (size_t)T + (size_t)t) * 3 + (size_t)ch];
        }
        const float *p = gp_image_pixels_const(img);
        for (int ch = 0; ch < 3; ch++)
            GPT_NEAR(p[5 * 3 + ch], want[ch], 1e-6);
        gp_image_destroy(img);
    }
    gp_inkmap_destroy(m);
    teardown(&f);
}

GP_TEST(frame_and_frames_agree)
{
    fixture f = setup();
    gp_inkmap *m = varied_inkmap(f.ctx, 17, 9);
    const int T = gp_appearance_frames(f.table);
    gp_image *frames[256];
    double gains[256];
    for (int t = 0; t < T; t++)
        gains[t] = 0.5 + t;
    GPT_OK(gp_render_frames(f.ctx, f.gamut, f.table, m, gains, frames));
    for (int t = 0; t < T; t += 5) {
        gp_image *one;
        GPT_OK(gp_render_frame(f.ctx, f.gamut, f.table, m, t, 1.0, &one));
        const float *a = gp_image_pixels_const(one), *b = gp_image_pixels_const(frames[t]);
        double worst = 0;
        for (size_t i = 0; i < 17 * 9 * 3; i++)
            worst = fmax(worst, fabs(a[i] * gains[t] - b[i]));
        GPT_CHECK_MSG(worst < 1e-5, "frame %d differs by %g", t, worst);
        gp_image_destroy(one);
    }
    for (int t = 0; t < T; t++)
        gp_image_destroy(frames[t]);
    gp_inkmap_destroy(m);
    teardown(&f);
}

/* A frame rendered under a one-frame viewing at the same half angle, on the print's scale,
 * is the print's frame: what `render --half-angle` relies on. */
GP_TEST(half_angle_on_print_scale)
{
    const gp_scenario scenarios[2] = {GP_SCENARIO_LIGHT, GP_SCENARIO_TILT};
    const gp_normalize norms[2] = {GP_NORMALIZE_GLOBAL, GP_NORMALIZE_FRAME};
    for (int s = 0; s < 2; s++) {
        gp_viewing_config vc = GP_VIEWING_INIT;
        vc.scenario = scenarios[s];
        vc.normalize = norms[s];
        fixture f = setup_with(&vc);
        gp_inkmap *m = varied_inkmap(f.ctx, 11, 7);
        for (int t = 3; t < vc.frames; t += 8) {
            gp_viewing_config one = vc;
            one.frames = 1;
            one.half_angle_min_deg = one.half_angle_max_deg =
                gp_viewing_half_angle_deg(f.viewing, t);
            gp_viewing *vw;
            gp_appearance *ap;
            GPT_OK(gp_viewing_create(f.ctx, &one, &vw));
            GPT_OK(gp_appearance_compute(f.ctx, f.gamut, vw, &ap));
            double gain = gp_render_gain(ap, 0, f.table, vc.normalize);
            if (vc.normalize == GP_NORMALIZE_FRAME)
                GPT_CHECK(gain == 1.0);
            gp_image *a, *b;
            GPT_OK(gp_render_frame(f.ctx, f.gamut, ap, m, 0, gain, &a));
            GPT_OK(gp_render_frame(f.ctx, f.gamut, f.table, m, t, 1.0, &b));
            const float *pa = gp_image_pixels_const(a), *pb = gp_image_pixels_const(b);
            for (size_t i = 0; i < 11 * 7 * 3; i++)
                GPT_NEAR(pa[i], pb[i], 2e-6);
            gp_image_destroy(a);
            gp_image_destroy(b);
            gp_appearance_destroy(ap);
            gp_viewing_destroy(vw);
        }
        gp_inkmap_destroy(m);
        teardown(&f);
    }
}

/* A small HDR image with a wide range: a smooth ramp over 10 stops with colour. */
static gp_image *
ramp_image(gp_ctx *ctx, int32_t w, int32_t h)
{
    gp_image *img;
    GPT_OK(gp_image_create(ctx, w, h, &img));
    float *p = gp_image_pixels(img);
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++) {
            double v = exp2(-8 + 10.0 * x / (w - 1));
            float *q = p + ((size_t)y * (size_t)w + (size_t)x) * 3;
            q[0] = (float)(v * (0.6 + 0.4 * y / (h - 1)));
            q[1] = (float)v;
            q[2] = (float)(v * (1.0 - 0.5 * y / (h - 1)));
        }
    return img;
}

/* Renders at the print's frames reproduce the optimizer's rmse per frame: an independent
 * evaluation (render minus Eq. 3's targets) of the same printed inks. */
GP_TEST(render_reproduces_rmse_per_frame)
{
    fixture f = setup();
    gp_image *hdr = ramp_image(f.ctx, 24, 8);
    gp_solution *sol;
    gp_optimize_config oc = GP_OPTIMIZE_INIT;
    oc.iterations = 3;
    GPT_OK(gp_optimize(f.ctx, hdr, f.gamut, f.table, &oc, &sol));
    const gp_metrics *m = gp_solution_metrics(sol);
    const double *s = gp_solution_exposures(sol);
    const int T = gp_appearance_frames(f.table);
    gp_image *frames[256];
    GPT_OK(gp_render_frames(f.ctx, f.gamut, f.table, gp_solution_inkmap(sol), NULL, frames));
    double total = 0;
    for (int t = 0; t < T; t++) {
        gp_image *target;
        GPT_OK(gp_render_target(f.ctx, hdr, gp_solution_key(sol), s[t], &target));
        const float *a = gp_image_pixels_const(frames[t]), *b = gp_image_pixels_const(target);
        double sse = 0;
        for (size_t i = 0; i < 24 * 8 * 3; i++)
            sse += ((double)a[i] - b[i]) * ((double)a[i] - b[i]);
        total += sse;
        double rmse = sqrt(sse / (24 * 8 * 3));
        GPT_CHECK_MSG(fabs(rmse - m->rmse_per_frame[t]) <= 1e-6 + 1e-5 * rmse,
                      "frame %d: render gives rmse %.9g, the optimizer %.9g", t, rmse,
                      m->rmse_per_frame[t]);
        gp_image_destroy(target);
        gp_image_destroy(frames[t]);
    }
    GPT_NEAR(sqrt(total / (24.0 * 8 * 3 * T)), m->rmse, 1e-6 + 1e-5 * m->rmse);
    gp_solution_destroy(sol);
    gp_image_destroy(hdr);
    teardown(&f);
}

GP_TEST(target_is_eq3)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *hdr = ramp_image(ctx, 16, 4), *t;
    GPT_OK(gp_render_target(ctx, hdr, 0.5, 2.0, &t));
    const float *a = gp_image_pixels_const(hdr), *b = gp_image_pixels_const(t);
    for (size_t i = 0; i < 16 * 4 * 3; i++)
        GPT_NEAR(b[i], fmin(1.0, 4.0 * a[i] / 0.5), 1e-6);
    gp_image_destroy(t);
    GPT_CHECK(gp_render_target(ctx, hdr, 0.0, 0.0, &t) == GP_ERR_INVALID_ARG);
    GPT_CHECK(t == NULL);
    gp_image_destroy(hdr);
    gpt_ctx_destroy(ctx);
}

GP_TEST(bad_arguments)
{
    fixture f = setup();
    gp_inkmap *m = varied_inkmap(f.ctx, 4, 4);
    gp_image *img = (gp_image *)&f; /* must be reset to NULL */
    GPT_CHECK(gp_render_frame(f.ctx, f.gamut, f.table, m, 20, 1.0, &img) == GP_ERR_INVALID_ARG);
    GPT_CHECK(img == NULL);
    GPT_CHECK(strstr(gpt_last_message(), "frame 20") != NULL);
    GPT_CHECK(gp_render_frame(f.ctx, f.gamut, f.table, m, -1, 1.0, &img) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_render_frame(f.ctx, f.gamut, f.table, m, 0, -1.0, &img) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_render_frame(f.ctx, f.gamut, f.table, m, 0, NAN, &img) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_render_frame(f.ctx, f.gamut, f.table, NULL, 0, 1.0, &img) == GP_ERR_INVALID_ARG);
    /* A table of another gamut. */
    gp_gamut *other;
    GPT_OK(gp_gamut_virtual(f.ctx, NULL, 3, &other));
    GPT_CHECK(gp_render_frame(f.ctx, other, f.table, m, 0, 1.0, &img) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gpt_last_message(), "another gamut") != NULL);
    gp_image *frames[256];
    double gains[256];
    for (int t = 0; t < 256; t++)
        gains[t] = 1;
    gains[4] = INFINITY;
    GPT_CHECK(gp_render_frames(f.ctx, f.gamut, f.table, m, gains, frames) == GP_ERR_INVALID_ARG);
    GPT_CHECK(frames[0] == NULL && frames[19] == NULL);
    gp_gamut_destroy(other);
    gp_inkmap_destroy(m);
    teardown(&f);
}

GP_TEST(allocation_failures)
{
    fixture f = setup();
    gp_inkmap *m = varied_inkmap(f.ctx, 8, 8);
    gp_image *frames[256];
    for (long n = 1;; n++) {
        gpt_fail_allocation(n);
        gp_status st = gp_render_frames(f.ctx, f.gamut, f.table, m, NULL, frames);
        gpt_fail_allocation(0);
        if (st == GP_OK) {
            for (int t = 0; t < gp_appearance_frames(f.table); t++)
                gp_image_destroy(frames[t]);
            break;
        }
        GPT_CHECK(st == GP_ERR_NOMEM);
        GPT_CHECK(frames[0] == NULL);
        GPT_REQUIRE(n < 100);
    }
    gp_image *a = ramp_image(f.ctx, 8, 8), *b = ramp_image(f.ctx, 8, 8);
    for (long n = 1;; n++) {
        gp_image *out;
        gpt_fail_allocation(n);
        gp_status st = gp_render_compose(f.ctx, a, b, NULL, &out);
        gpt_fail_allocation(0);
        if (st == GP_OK) {
            gp_image_destroy(out);
            break;
        }
        GPT_CHECK(st == GP_ERR_NOMEM && out == NULL);
        GPT_REQUIRE(n < 100);
    }
    gp_image_destroy(a);
    gp_image_destroy(b);
    gp_inkmap_destroy(m);
    teardown(&f);
}

GP_TEST(auto_exposure)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 100, 10, &img));
    GPT_CHECK(gp_render_auto_exposure(img) == 0); /* black */
    float *p = gp_image_pixels(img);
    for (size_t i = 0; i < 1000; i++)
        p[i * 3 + 1] = 0.25f * (float)(i + 1) / 1000;
    /* The 99.5th percentile is 0.24875: about 2 stops up, to the histogram's 1/32 stop. */
    GPT_NEAR(gp_render_auto_exposure(img), -log2(0.24875), 1.0 / 32 + 1e-9);
    /* Five hot pixels (0.5%) do not set the exposure. */
    for (size_t i = 0; i < 5; i++)
        p[i * 3] = 100;
    GPT_CHECK(gp_render_auto_exposure(img) > 1.5);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

static void
pixel(const gp_image *img, int32_t x, int32_t y, float out[3])
{
    memcpy(out,
           gp_image_pixels_const(img) + ((size_t)y * (size_t)gp_image_width(img) + (size_t)x) * 3,
           3 * sizeof(float));
}

GP_TEST(false_colour_scale)
{
    double last = -1;
    for (int i = 0; i <= 100; i++) {
        float rgb[3];
        gp_render_false_colour(i / 100.0, rgb);
        double y = gp_luminance(rgb);
        GPT_CHECK_MSG(y > last, "luminance falls at %d", i);
        last = y;
    }
    float lo[3], below[3], hi[3], above[3];
    gp_render_false_colour(0, lo);
    gp_render_false_colour(-3, below);
    gp_render_false_colour(1, hi);
    gp_render_false_colour(7, above);
    GPT_CHECK(memcmp(lo, below, sizeof lo) == 0 && memcmp(hi, above, sizeof hi) == 0);
    /* Viridis ends: #440154 and #fde725. */
    GPT_NEAR(gp_srgb_encode(lo[0]) * 255, 0x44, 0.01);
    GPT_NEAR(gp_srgb_encode(hi[1]) * 255, 0xe7, 0.01);
}

GP_TEST(compose_layout)
{
    gp_ctx *ctx = gpt_ctx();
    const int32_t w = 128, h = 96;
    gp_image *target = ramp_image(ctx, w, h), *print;
    GPT_OK(gp_image_create(ctx, w, h, &print));
    /* print = target + 0.1 everywhere in every channel: an RMS difference of 0.1. */
    const float *t = gp_image_pixels_const(target);
    float *p = gp_image_pixels(print);
    for (size_t i = 0; i < (size_t)w * (size_t)h * 3; i++)
        p[i] = t[i] + 0.1f;
    gp_compose_options o = GP_COMPOSE_INIT;
    o.diff_max = 0.2;
    gp_image *out;
    GPT_OK(gp_render_compose(ctx, target, print, &o, &out));
    const int32_t gap = 2, bar = 4;
    GPT_CHECK(gp_image_width(out) == gap + 3 * (w + gap));
    GPT_CHECK(gp_image_height(out) == gap + h + gap + bar + gap + 5 + gap);
    float a[3], b[3], want[3];
    /* The target panel is the target; the print panel is the print. */
    pixel(out, gap + 5, gap + 7, a);
    GPT_NEAR(a[1], t[(7 * (size_t)w + 5) * 3 + 1], 1e-7);
    pixel(out, gap + (w + gap) + 5, gap + 7, a);
    GPT_NEAR(a[1], p[(7 * (size_t)w + 5) * 3 + 1], 1e-7);
    /* The difference panel: half-way up the scale everywhere. */
    gp_render_false_colour(0.5, want);
    for (int32_t y = 0; y < h; y += 13)
        for (int32_t x = 0; x < w; x += 17) {
            pixel(out, gap + 2 * (w + gap) + x, gap + y, a);
            for (int c = 0; c < 3; c++)
                GPT_NEAR(a[c], want[c], 1e-5);
        }
    /* The scale bar runs from the bottom of the scale to its top. */
    pixel(out, gap + 2 * (w + gap), gap + h + gap + 1, a);
    pixel(out, gap + 2 * (w + gap) + w - 1, gap + h + gap + 1, b);
    gp_render_false_colour(0, want);
    GPT_NEAR(a[0], want[0], 1e-6);
    gp_render_false_colour(1, want);
    GPT_NEAR(b[1], want[1], 1e-6);
    gp_image_destroy(out);
    /* The print panel's exposure doesn't change the difference. */
    o.print_stops = 1;
    GPT_OK(gp_render_compose(ctx, target, print, &o, &out));
    pixel(out, gap + (w + gap) + 5, gap + 7, a);
    GPT_NEAR(a[1], 2 * p[(7 * (size_t)w + 5) * 3 + 1], 1e-6);
    pixel(out, gap + 2 * (w + gap) + 50, gap + 50, a);
    gp_render_false_colour(0.5, want);
    GPT_NEAR(a[2], want[2], 1e-5);
    gp_image_destroy(out);
    gp_image *small;
    GPT_OK(gp_image_create(ctx, 10, 10, &small));
    GPT_CHECK(gp_render_compose(ctx, target, small, NULL, &out) == GP_ERR_INVALID_ARG);
    GPT_CHECK(out == NULL);
    o.diff_max = 0;
    GPT_CHECK(gp_render_compose(ctx, target, print, &o, &out) == GP_ERR_INVALID_ARG);
    gp_image_destroy(small);
    gp_image_destroy(target);
    gp_image_destroy(print);
    gpt_ctx_destroy(ctx);
}

GP_TEST(contact_sheet_layout)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *frames[20];
    double labels[20];
    for (int i = 0; i < 20; i++) {
        GPT_OK(gp_image_create(ctx, 64, 32, &frames[i]));
        float *p = gp_image_pixels(frames[i]);
        for (size_t j = 0; j < 64 * 32 * 3; j++)
            p[j] = (float)i / 20;
        labels[i] = 45.0 * i / 19;
    }
    gp_image *sheet;
    GPT_OK(gp_render_contact_sheet(ctx, (const gp_image *const *)frames, 20, labels, NULL, 0, 32,
                                   &sheet));
    /* 5 x 4 tiles of 32 x 16, gaps of 2, a label row of 5 + 2 under each. */
    GPT_CHECK(gp_image_width(sheet) == 2 + 5 * (32 + 2));
    GPT_CHECK(gp_image_height(sheet) == 2 + 4 * (16 + 7 + 2));
    for (int i = 0; i < 20; i++) {
        float a[3];
        pixel(sheet, 2 + (i % 5) * 34 + 16, 2 + (i / 5) * 25 + 8, a);
        GPT_NEAR(a[0], (float)i / 20, 1e-6);
    }
    gp_image_destroy(sheet);
    double stops[20] = {0};
    stops[3] = 1;
    GPT_OK(gp_render_contact_sheet(ctx, (const gp_image *const *)frames, 20, NULL, stops, 10, 0,
                                   &sheet));
    GPT_CHECK(gp_image_width(sheet) == 2 + 10 * (64 + 2));
    GPT_CHECK(gp_image_height(sheet) == 2 + 2 * (32 + 2));
    float a[3];
    pixel(sheet, 2 + 3 * 66 + 10, 2 + 10, a);
    GPT_NEAR(a[0], 2 * 3.0 / 20, 1e-6);
    gp_image_destroy(sheet);
    gp_image_destroy(frames[7]);
    GPT_OK(gp_image_create(ctx, 10, 10, &frames[7]));
    GPT_CHECK(gp_render_contact_sheet(ctx, (const gp_image *const *)frames, 20, NULL, NULL, 0, 0,
                                      &sheet) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gpt_last_message(), "frame 7") != NULL);
    for (int i = 0; i < 20; i++)
        gp_image_destroy(frames[i]);
    gpt_ctx_destroy(ctx);
}

/* Reads an animated WebP back through libwebp's demuxer and animation decoder. */
static void
read_webp(const char *path, int *frames, int *w, int *h, int *loops, int *last_ms, uint8_t **first)
{
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp != NULL);
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    uint8_t *buf = malloc((size_t)n);
    GPT_REQUIRE(buf && fread(buf, 1, (size_t)n, fp) == (size_t)n);
    fclose(fp);
    WebPData data = {buf, (size_t)n};
    WebPDemuxer *demux = WebPDemux(&data);
    GPT_REQUIRE(demux != NULL);
    *frames = (int)WebPDemuxGetI(demux, WEBP_FF_FRAME_COUNT);
    *w = (int)WebPDemuxGetI(demux, WEBP_FF_CANVAS_WIDTH);
    *h = (int)WebPDemuxGetI(demux, WEBP_FF_CANVAS_HEIGHT);
    *loops = (int)WebPDemuxGetI(demux, WEBP_FF_LOOP_COUNT);
    GPT_CHECK((WebPDemuxGetI(demux, WEBP_FF_FORMAT_FLAGS) & ANIMATION_FLAG) != 0);
    WebPDemuxDelete(demux);
    WebPAnimDecoderOptions opt;
    GPT_REQUIRE(WebPAnimDecoderOptionsInit(&opt));
    opt.color_mode = MODE_RGBA;
    WebPAnimDecoder *dec = WebPAnimDecoderNew(&data, &opt);
    GPT_REQUIRE(dec != NULL);
    int decoded = 0, ts = 0;
    uint8_t *px;
    while (WebPAnimDecoderHasMoreFrames(dec)) {
        GPT_REQUIRE(WebPAnimDecoderGetNext(dec, &px, &ts));
        if (decoded == 0 && first) {
            *first = malloc((size_t)*w * (size_t)*h * 4);
            memcpy(*first, px, (size_t)*w * (size_t)*h * 4);
        }
        decoded++;
    }
    GPT_CHECK(decoded == *frames);
    *last_ms = ts;
    WebPAnimDecoderDelete(dec);
    free(buf);
}

GP_TEST(webp_frames_and_size)
{
    fixture f = setup();
    gp_inkmap *m = varied_inkmap(f.ctx, 40, 24);
    const int T = gp_appearance_frames(f.table);
    gp_image *frames[256];
    GPT_OK(gp_render_frames(f.ctx, f.gamut, f.table, m, NULL, frames));
    /* The half angle changes the print in every frame, so no two consecutive frames are alike
     * (libwebp's encoder merges identical ones into one longer frame). */
    const char *path = gpt_tmp("sweep.webp");
    gp_animation_options o = GP_ANIMATION_INIT;
    o.frame_ms = 80;
    o.lossless = 1;
    GPT_OK(gp_animation_write(f.ctx, (const gp_image *const *)frames, T, path, &o));
    int n, w, h, loops, last_ms;
    uint8_t *first = NULL;
    read_webp(path, &n, &w, &h, &loops, &last_ms, &first);
    GPT_CHECK_MSG(n == 2 * T - 2, "%d frames, expected %d", n, 2 * T - 2);
    GPT_CHECK(w == 40 && h == 24);
    GPT_CHECK(loops == 0);
    /* The decoder's timestamp is the end of the last frame. */
    GPT_CHECK_MSG(last_ms == (2 * T - 2) * 80, "animation ends at %d ms", last_ms);
    /* Lossless: the first frame is frame 0's sRGB encoding, exactly. */
    uint8_t *want = malloc(40 * 24 * 3);
    gp__encode_srgb(gp_image_pixels_const(frames[0]), 40 * 24, 1.0, 8, want);
    int bad = 0;
    for (size_t i = 0; i < 40 * 24; i++)
        for (int c = 0; c < 3; c++)
            bad += first[i * 4 + (size_t)c] != want[i * 3 + (size_t)c];
    GPT_CHECK_MSG(bad == 0, "%d samples differ", bad);
    free(first);
    free(want);
    /* Forward only, lossless: T frames. */
    o.sweep = 0;
    GPT_OK(gp_animation_write(f.ctx, (const gp_image *const *)frames, T, path, &o));
    read_webp(path, &n, &w, &h, &loops, &last_ms, NULL);
    GPT_CHECK_MSG(n == T, "%d frames, expected %d", n, T);
    /* Lossy: libwebp merges a frame that differs from the one before by less than its
     * quality's threshold into that frame, lengthening it, so the animation plays the same
     * with fewer frames; the sweep's length and its first frame stay. */
    o.sweep = 1;
    o.lossless = 0;
    GPT_OK(gp_animation_write(f.ctx, (const gp_image *const *)frames, T, path, &o));
    read_webp(path, &n, &w, &h, &loops, &last_ms, NULL);
    GPT_CHECK_MSG(n >= 2 && n <= 2 * T - 2, "%d frames", n);
    GPT_CHECK(last_ms == (2 * T - 2) * 80);
    for (int t = 0; t < T; t++)
        gp_image_destroy(frames[t]);
    gp_inkmap_destroy(m);
    teardown(&f);
}

GP_TEST(webp_errors)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *a, *b;
    GPT_OK(gp_image_create(ctx, 8, 8, &a));
    GPT_OK(gp_image_create(ctx, 8, 9, &b));
    const gp_image *two[2] = {a, b};
    const char *path = gpt_tmp("bad.webp");
    GPT_CHECK(gp_animation_write(ctx, two, 2, path, NULL) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gpt_last_message(), "bad.webp") != NULL);
    GPT_CHECK(!gpt_file_exists(path));
    GPT_CHECK(gp_animation_write(ctx, two, 0, path, NULL) == GP_ERR_INVALID_ARG);
    gp_animation_options o = GP_ANIMATION_INIT;
    o.frame_ms = 0;
    GPT_CHECK(gp_animation_write(ctx, two, 1, path, &o) == GP_ERR_INVALID_ARG);
    const char *nowhere = "/nonexistent-dir/x.webp";
    GPT_CHECK(gp_animation_write(ctx, two, 1, nowhere, NULL) == GP_ERR_IO);
    GPT_CHECK(strstr(gpt_last_message(), nowhere) != NULL);
    /* A failed write leaves the old file as it was. */
    gpt_write_file(path, "old", 3);
    const gp_image *one[1] = {a};
    o.frame_ms = 100;
    GPT_OK(gp_animation_write(ctx, one, 1, path, &o));
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 1);
    gp_image_destroy(a);
    gp_image_destroy(b);
    gpt_ctx_destroy(ctx);
}

/* The viewer's decomposition rho_d D + rho_s S, evaluated as the shader does, gives back the
 * appearance table at every frame of the viewing, under each scenario and normalization. */
static double
viewer_error(const gp_viewing_config *vc, int *dense)
{
    fixture f = setup_with(vc);
    gp__viewer_tables vt;
    GPT_OK(gp__viewer_tables_compute(f.ctx, f.gamut, f.viewing, f.table, &vt));
    const int T = gp_appearance_frames(f.table);
    GPT_CHECK(vt.frames == (T - 1) * vt.per_frame + 1);
    const float *A = gp_appearance_table(f.table);
    const gp_ward *w = gp_gamut_samples_const(f.gamut);
    double worst = 0;
    for (size_t k = 0; k < gp_gamut_sample_count(f.gamut); k++)
        for (int t = 0; t < T; t++) {
            float v[3];
            gp__viewer_eval(&vt, &w[k], t * vt.per_frame, v);
            /* as displayed: both clip at 1 (the glare of the metal near the mirror is far
             * above it under the white normalization) */
            for (int ch = 0; ch < 3; ch++)
                worst =
                    fmax(worst, fabs(fmin(v[ch], 1.0) -
                                     fmin(A[(k * (size_t)T + (size_t)t) * 3 + (size_t)ch], 1.0)));
        }
    for (int t = 0; t < T; t++)
        GPT_NEAR(vt.half_deg[t * vt.per_frame], gp_viewing_half_angle_deg(f.viewing, t), 1e-9);
    *dense = vt.frames;
    gp__viewer_tables_free(f.ctx, &vt);
    teardown(&f);
    return worst;
}

GP_TEST(viewer_tables_match_table)
{
    gp_viewing_config vc = GP_VIEWING_INIT;
    int dense;
    double e = viewer_error(&vc, &dense);
    GPT_CHECK_MSG(e < 2e-4, "light: the viewer's model differs by %g", e);
    GPT_CHECK(dense > 100);
    /* frames placed unevenly, as gp_viewing_fit_gamut places them: each still a dense frame */
    gp_viewing_config uneven = GP_VIEWING_INIT;
    const double at[5] = {5, 5.3, 6, 8, 12};
    uneven.frames = 5;
    uneven.half_angles_listed = 1;
    memcpy(uneven.half_angles_deg, at, sizeof at);
    e = viewer_error(&uneven, &dense);
    GPT_CHECK_MSG(e < 2e-4 && dense > 4, "uneven: the viewer's model differs by %g", e);
    vc.scenario = GP_SCENARIO_TILT;
    vc.normalize = GP_NORMALIZE_FRAME;
    vc.frames = 7;
    e = viewer_error(&vc, &dense);
    GPT_CHECK_MSG(e < 2e-4, "tilt, per frame: the viewer's model differs by %g", e);
    vc.frames = 1;
    vc.half_angle_min_deg = vc.half_angle_max_deg = 10;
    e = viewer_error(&vc, &dense);
    GPT_CHECK_MSG(e < 2e-4 && dense == 1, "one frame: differs by %g, %d dense frames", e, dense);
}

GP_TEST(viewer_tables_with_probe)
{
    gp_viewing_config vc = GP_VIEWING_INIT;
    vc.probe_path = gpt_data("hdri/courtyard.exr");
    vc.scenario = GP_SCENARIO_TILT;
    vc.frames = 6;
    int dense;
    double e = viewer_error(&vc, &dense);
    GPT_CHECK_MSG(e < 2e-4, "probe: the viewer's model differs by %g", e);
}

static char *
read_text(const char *path)
{
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp != NULL);
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    GPT_REQUIRE(s && fread(s, 1, (size_t)n, fp) == (size_t)n);
    s[n] = 0;
    fclose(fp);
    return s;
}

static int
count_of(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = s; (p = strstr(p, what)) != NULL; p += strlen(what))
        n++;
    return n;
}

GP_TEST(report_html_self_contained)
{
    fixture f = setup();
    gp_image *hdr = ramp_image(f.ctx, 48, 16);
    gp_solution *sol;
    gp_optimize_config oc = GP_OPTIMIZE_INIT;
    oc.iterations = 2;
    GPT_OK(gp_optimize(f.ctx, hdr, f.gamut, f.table, &oc, &sol));
    double initial[256], key;
    GPT_OK(gp_exposures_initial(f.ctx, hdr, 20, GP_INIT_MINMAX, 1.0, initial, &key));
    gp_report_html_source src = GP_REPORT_HTML_INIT;
    src.title = "ramp <test> & co";
    src.inkmap = gp_solution_inkmap(sol);
    src.inkmap_path = "ramp.tif";
    src.gamut = f.gamut;
    src.gamut_name = "virtual press, 6 levels";
    src.viewing = f.viewing;
    src.appearance = f.table;
    src.hdr = hdr;
    src.hdr_path = "ramp.exr";
    src.key = gp_solution_key(sol);
    src.exposures = gp_solution_exposures(sol);
    src.initial_exposures = initial;
    src.metrics = gp_solution_metrics(sol);
    src.report_json = "{\"a\": \"</script><b>\"}";
    const char *path = gpt_tmp("report.html");
    GPT_OK(gp_report_html_write(f.ctx, path, &src));
    char *html = read_text(path);
    GPT_CHECK(strncmp(html, "<!DOCTYPE html>", 15) == 0);
    GPT_CHECK(strstr(html, "ramp &lt;test&gt; &amp; co") != NULL);
    GPT_CHECK(strstr(html, "<b>") == NULL); /* the JSON text is escaped */
    GPT_CHECK(count_of(html, "<script") == count_of(html, "</script>"));
    GPT_CHECK(count_of(html, "<script") == 2);
    GPT_CHECK(strstr(html, "<canvas id=\"gp-canvas\"") != NULL);
    GPT_CHECK(strstr(html, "id=\"gp-viewer-data\"") != NULL);
    GPT_CHECK(count_of(html, "data:image/png;base64,") == 3);
    /* exposures, SSIM as seen, rmse, pixel curves, gamut scatter, gamut curves */
    GPT_CHECK_MSG(count_of(html, "<svg class=\"plot\"") == 6, "%d plots",
                  count_of(html, "<svg class=\"plot\""));
    GPT_CHECK(strstr(html, "median SSIM (as seen)") != NULL);
    /* Nothing is fetched: no external reference of any kind. */
    GPT_CHECK(strstr(html, "<link") == NULL);
    GPT_CHECK(strstr(html, "src=\"http") == NULL && strstr(html, "href=\"http") == NULL);
    GPT_CHECK(strstr(html, "url(http") == NULL && strstr(html, "@import") == NULL);
    GPT_CHECK(strstr(html, "fetch(") == NULL && strstr(html, "XMLHttpRequest") == NULL);
    int http = count_of(html, "http://") + count_of(html, "https://");
    int svgns = count_of(html, "http://www.w3.org/2000/svg");
    GPT_CHECK_MSG(http == svgns, "%d URLs, %d of them the SVG namespace", http, svgns);
    free(html);
    /* Without the image: no thumbnail, no error plots, still a viewer. */
    gp_report_html_source bare = GP_REPORT_HTML_INIT;
    bare.inkmap = src.inkmap;
    bare.gamut = f.gamut;
    bare.viewing = f.viewing;
    bare.appearance = f.table;
    GPT_OK(gp_report_html_write(f.ctx, path, &bare));
    html = read_text(path);
    GPT_CHECK(count_of(html, "data:image/png;base64,") == 2);
    GPT_CHECK(count_of(html, "<svg class=\"plot\"") == 2);
    free(html);
    gp_solution_destroy(sol);
    gp_image_destroy(hdr);
    teardown(&f);
}

GP_TEST(report_html_errors)
{
    fixture f = setup();
    gp_inkmap *m = varied_inkmap(f.ctx, 8, 8);
    gp_image *hdr = ramp_image(f.ctx, 9, 8);
    gp_report_html_source src = GP_REPORT_HTML_INIT;
    src.inkmap = m;
    src.gamut = f.gamut;
    src.viewing = f.viewing;
    src.appearance = f.table;
    src.hdr = hdr;
    src.key = 0.1;
    const char *path = gpt_tmp("bad.html");
    GPT_CHECK(gp_report_html_write(f.ctx, path, &src) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gpt_last_message(), "bad.html") != NULL);
    GPT_CHECK(strstr(gpt_last_message(), "9x8") != NULL);
    src.hdr = NULL;
    const char *nowhere = "/nonexistent-dir/r.html";
    GPT_CHECK(gp_report_html_write(f.ctx, nowhere, &src) == GP_ERR_IO);
    GPT_CHECK(strstr(gpt_last_message(), nowhere) != NULL);
    src.appearance = NULL;
    GPT_CHECK(gp_report_html_write(f.ctx, path, &src) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 0);
    src.appearance = f.table;
    for (long n = 1;; n++) {
        gpt_fail_allocation(n);
        gp_status st = gp_report_html_write(f.ctx, path, &src);
        gpt_fail_allocation(0);
        if (st == GP_OK)
            break;
        GPT_CHECK_MSG(st == GP_ERR_NOMEM, "allocation %ld: %s", n, gp_status_name(st));
        GPT_CHECK(!gpt_file_exists(path));
        GPT_REQUIRE(n < 500);
    }
    gp_image_destroy(hdr);
    gp_inkmap_destroy(m);
    teardown(&f);
}

/* ---- the commands ---- */

/* The numbers of a JSON array `key` in a report's text, up to max; returns the count. */
static int
json_array(const char *text, const char *key, double *out, int max)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = strstr(text, pat);
    if (!p)
        return -1;
    p = strchr(p, '[');
    int n = 0;
    while (p && *p != ']' && n < max) {
        char *end;
        double v = strtod(p + 1, &end);
        if (end == p + 1)
            break;
        out[n++] = v;
        p = end;
        while (*p == ' ' || *p == '\n')
            p++;
    }
    return n;
}

/* A small print made by `glossprint print`: the ramp image, a 6-level gamut, 8 frames. Fills
 * the paths of the image, the gamut and the ink map (its report is beside it). */
static void
make_print(char *hdr, char *gamut, char *inks, size_t n)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = ramp_image(ctx, 40, 12);
    snprintf(hdr, n, "%s", gpt_tmp("ramp.exr"));
    GPT_OK(gp_image_write(ctx, img, hdr, NULL));
    gp_gamut *g;
    GPT_OK(gp_gamut_virtual(ctx, NULL, LEVELS, &g));
    snprintf(gamut, n, "%s", gpt_tmp("gamut.csv"));
    GPT_OK(gp_gamut_save(ctx, g, gamut));
    snprintf(inks, n, "%s", gpt_tmp("print.tif"));
    char args[4096];
    snprintf(args, sizeof args, "print '%s' -o '%s' --gamut '%s' --frames 8 --iterations 3 -q", hdr,
             inks, gamut);
    GPT_REQUIRE(gpt_cli(args) == 0);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* Every frame rendered by the command, read back as EXR, against the targets at the print's
 * exposures, gives the rmse per frame that `print` and `eval` report. */
GP_TEST(cli_render_reproduces_eval)
{
    char hdr[1024], gamut[1024], inks[1024], args[4096];
    make_print(hdr, gamut, inks, sizeof hdr);
    const char *json = gpt_tmp("print.json");
    char *text = read_text(json);
    double exposures[8], printed[8], evaluated[8], key;
    int nexp = 0;
    gp_ctx *rc = gpt_ctx();
    GPT_OK(gp_report_read_exposures(rc, json, exposures, 8, &nexp));
    gpt_ctx_destroy(rc);
    GPT_REQUIRE(nexp == 8);
    GPT_REQUIRE(json_array(text, "rmse_per_frame", printed, 8) == 8);
    free(text);
    snprintf(args, sizeof args, "eval '%s' --hdr '%s' --gamut '%s' --frames 8 --exposures '%s'",
             inks, hdr, gamut, json);
    GPT_REQUIRE(gpt_cli(args) == 0);
    GPT_REQUIRE(json_array(gpt_cli_stdout(), "rmse_per_frame", evaluated, 8) == 8);
    /* The ink map and the report JSON give the viewing (8 frames) and the gamut. */
    snprintf(args, sizeof args, "render '%s' -o '%s/f%%02d.exr'", inks, gpt_tmpdir());
    GPT_REQUIRE(gpt_cli(args) == 0);
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_read(ctx, hdr, &img));
    double initial[8];
    GPT_OK(gp_exposures_initial(ctx, img, 8, GP_INIT_MINMAX, 1, initial, &key));
    for (int t = 0; t < 8; t++) {
        char name[32];
        snprintf(name, sizeof name, "f%02d.exr", t);
        gp_image *frame, *target;
        GPT_OK(gp_image_read(ctx, gpt_tmp(name), &frame));
        GPT_OK(gp_render_target(ctx, img, key, exposures[t], &target));
        const float *a = gp_image_pixels_const(frame), *b = gp_image_pixels_const(target);
        double sse = 0;
        for (size_t i = 0; i < 40 * 12 * 3; i++)
            sse += ((double)a[i] - b[i]) * ((double)a[i] - b[i]);
        double rmse = sqrt(sse / (40 * 12 * 3));
        GPT_CHECK_MSG(fabs(rmse - evaluated[t]) <= 1e-6 + 1e-5 * rmse,
                      "frame %d: render %.9g, eval %.9g", t, rmse, evaluated[t]);
        GPT_CHECK_MSG(fabs(rmse - printed[t]) <= 1e-6 + 1e-5 * rmse,
                      "frame %d: render %.9g, print %.9g", t, rmse, printed[t]);
        gp_image_destroy(frame);
        gp_image_destroy(target);
    }
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(cli_render_outputs)
{
    char hdr[1024], gamut[1024], inks[1024], args[8192];
    make_print(hdr, gamut, inks, sizeof hdr);
    const char *dir = gpt_tmpdir();
    snprintf(args, sizeof args,
             "render '%s' -o '%s/sweep.webp' --lossless --fps 25 --contact-sheet '%s/sheet.png' "
             "--tile-width 20 -o '%s/p%%d.png'",
             inks, dir, dir, dir);
    GPT_REQUIRE(gpt_cli(args) == 0);
    int n, w, h, loops, last_ms;
    read_webp(gpt_tmp("sweep.webp"), &n, &w, &h, &loops, &last_ms, NULL);
    /* 2 * 8 - 2 steps of 40 ms; identical neighbours (dark frames far from the mirror, at
     * 8 bits) are merged into longer frames by libwebp (the library's test counts exactly). */
    GPT_CHECK_MSG(n >= 2 && n <= 14, "%d frames", n);
    GPT_CHECK(w == 40 && h == 12 && last_ms == 14 * 40);
    for (int t = 0; t < 8; t++) {
        char name[32];
        snprintf(name, sizeof name, "p%d.png", t);
        GPT_CHECK_MSG(gpt_file_exists(gpt_tmp(name)), "%s", name);
    }
    GPT_CHECK(!gpt_file_exists(gpt_tmp("p8.png")));
    GPT_CHECK(gpt_file_exists(gpt_tmp("sheet.png")));
    /* Side by side at a half angle, with the report's exposures. */
    snprintf(args, sizeof args,
             "render '%s' --side-by-side '%s' --half-angle 10 -o '%s/sbs.exr' --diff-max 0.5", inks,
             hdr, dir);
    GPT_REQUIRE(gpt_cli(args) == 0);
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_read(ctx, gpt_tmp("sbs.exr"), &img));
    /* Three 40-wide panels with gaps of 2: the compose layout. */
    GPT_CHECK(gp_image_width(img) == 2 + 3 * 42);
    GPT_CHECK(gp_image_height(img) == 2 + 12 + 2 + 4 + 2 + 5 + 2);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
    /* --auto-exposure brightens the dark frames far from the mirror. */
    snprintf(args, sizeof args, "render '%s' --frame 7 -o '%s/dark.exr'", inks, dir);
    GPT_REQUIRE(gpt_cli(args) == 0);
    snprintf(args, sizeof args, "render '%s' --frame 7 --auto-exposure -o '%s/auto.png'", inks,
             dir);
    GPT_REQUIRE(gpt_cli(args) == 0);
}

GP_TEST(cli_render_errors)
{
    char args[4096];
    GPT_CHECK(gpt_cli("render") == 1);
    GPT_CHECK(gpt_cli("render /nonexistent/inks.tif -o x.png") == 3);
    GPT_CHECK(strstr(gpt_cli_stderr(), "/nonexistent/inks.tif") != NULL);
    char hdr[1024], gamut[1024], inks[1024];
    make_print(hdr, gamut, inks, sizeof hdr);
    const char *dir = gpt_tmpdir();
    snprintf(args, sizeof args, "render '%s'", inks);
    GPT_CHECK(gpt_cli(args) == 1); /* no output */
    snprintf(args, sizeof args, "render '%s' -o '%s/f%%d%%d.png'", inks, dir);
    GPT_CHECK(gpt_cli(args) == 1);
    snprintf(args, sizeof args, "render '%s' -o '%s/x.jpg'", inks, dir);
    GPT_CHECK(gpt_cli(args) == 1);
    snprintf(args, sizeof args, "render '%s' -o '%s/x.png' --frame 8", inks, dir);
    GPT_CHECK(gpt_cli(args) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "frames 0 to 7") != NULL);
    snprintf(args, sizeof args, "render '%s' -o '%s'", inks, inks);
    GPT_CHECK(gpt_cli(args) == 1);
    snprintf(args, sizeof args, "render '%s' -o '%s/x.png' --frame 1 --half-angle 3", inks, dir);
    GPT_CHECK(gpt_cli(args) == 1);
    /* An image of another size. */
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = ramp_image(ctx, 30, 12);
    const char *other = gpt_tmp("other.exr");
    GPT_OK(gp_image_write(ctx, img, other, NULL));
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
    snprintf(args, sizeof args, "render '%s' --side-by-side '%s' -o '%s/x.png'", inks, other, dir);
    GPT_CHECK(gpt_cli(args) == 2);
    GPT_CHECK(strstr(gpt_cli_stderr(), "sizes differ") != NULL);
    GPT_CHECK(!gpt_file_exists(gpt_tmp("x.png")));
    snprintf(args, sizeof args, "render '%s' --side-by-side '%s' --resize -o '%s/x.png' -q", inks,
             other, dir);
    GPT_CHECK(gpt_cli(args) == 0);
    /* A report JSON that is not one. */
    const char *junk = gpt_tmp("junk.json");
    gpt_write_file(junk, "[1, 2", 5);
    snprintf(args, sizeof args, "render '%s' --json '%s' -o '%s/y.png'", inks, junk, dir);
    GPT_CHECK(gpt_cli(args) == 2);
    GPT_CHECK(strstr(gpt_cli_stderr(), "junk.json") != NULL);
}

GP_TEST(cli_report)
{
    char hdr[1024], gamut[1024], inks[1024], args[4096];
    make_print(hdr, gamut, inks, sizeof hdr);
    const char *out = gpt_tmp("report.html");
    /* The image comes from the report JSON's input. */
    snprintf(args, sizeof args, "report '%s' -o '%s' --title 'A ramp'", inks, out);
    GPT_REQUIRE(gpt_cli(args) == 0);
    char *html = read_text(out);
    GPT_CHECK(strstr(html, "<title>A ramp</title>") != NULL);
    GPT_CHECK(count_of(html, "<svg class=\"plot\"") == 6);
    GPT_CHECK(strstr(html, "Report JSON") != NULL);
    GPT_CHECK(strstr(html, "\"frames\":") != NULL);
    free(html);
    snprintf(args, sizeof args, "report '%s'", inks);
    GPT_CHECK(gpt_cli(args) == 1);
    snprintf(args, sizeof args, "report '%s' -o '%s/r.html' --hdr /nonexistent.exr", inks,
             gpt_tmpdir());
    GPT_CHECK(gpt_cli(args) == 3);
    GPT_CHECK(strstr(gpt_cli_stderr(), "/nonexistent.exr") != NULL);
    GPT_CHECK(!gpt_file_exists(gpt_tmp("r.html")));
}

GP_TEST_MAIN(GPT_CASE(uniform_inkmap_equals_table), GPT_CASE(frame_and_frames_agree),
             GPT_CASE(half_angle_on_print_scale), GPT_CASE(render_reproduces_rmse_per_frame),
             GPT_CASE(target_is_eq3), GPT_CASE(bad_arguments), GPT_CASE(allocation_failures),
             GPT_CASE(auto_exposure), GPT_CASE(false_colour_scale), GPT_CASE(compose_layout),
             GPT_CASE(contact_sheet_layout), GPT_CASE(webp_frames_and_size), GPT_CASE(webp_errors),
             GPT_CASE(viewer_tables_match_table), GPT_CASE(viewer_tables_with_probe),
             GPT_CASE(report_html_self_contained), GPT_CASE(report_html_errors),
             GPT_CASE(cli_render_reproduces_eval), GPT_CASE(cli_render_outputs),
             GPT_CASE(cli_render_errors), GPT_CASE(cli_report))
