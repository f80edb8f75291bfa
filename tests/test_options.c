/* SPDX-License-Identifier: MIT */
/*
 * Option structs and the `size` field (docs/style.md, item 8): a caller built against an older,
 * shorter header passes a size that ends before the newer fields. For every sized struct the
 * library must read only that prefix and give the rest their defaults. Each case first shows
 * that the poisoned field matters (at the full size the call fails or differs), then that a
 * size ending before it makes the call ignore it.
 */
#include "gptest.h"
#include "image/image.h"

#include <stdlib.h>
#include <string.h>

/* A struct's size that leaves out `field` and everything after it. */
#define SIZE_BEFORE(type, field) offsetof(type, field)

/* A small setup: the virtual press with 2 levels, 3 frames, a 6x4 image and its ink map. */
typedef struct setup {
    gp_ctx *ctx;
    gp_gamut *gamut;
    gp_viewing *viewing;
    gp_appearance *app;
    gp_image *image;
    gp_inkmap *inkmap;
} setup;

static void
setup_make(setup *s)
{
    s->ctx = gpt_ctx();
    GPT_OK(gp_gamut_virtual(s->ctx, NULL, 2, &s->gamut));
    gp_viewing_config vc = GP_VIEWING_INIT;
    vc.frames = 3;
    GPT_OK(gp_viewing_create(s->ctx, &vc, &s->viewing));
    GPT_OK(gp_appearance_compute(s->ctx, s->gamut, s->viewing, &s->app));
    GPT_OK(gp_image_create(s->ctx, 6, 4, &s->image));
    float *px = gp_image_pixels(s->image);
    for (int i = 0; i < 6 * 4 * 3; i++)
        px[i] = 0.01f + 0.1f * (float)(i % 17);
    GPT_OK(gp_inkmap_create(s->ctx, 6, 4, &s->inkmap));
    uint8_t *d = gp_inkmap_data(s->inkmap);
    for (int i = 0; i < 6 * 4 * 4; i++)
        d[i] = (uint8_t)(i * 37);
}

static void
setup_free(setup *s)
{
    gp_inkmap_destroy(s->inkmap);
    gp_image_destroy(s->image);
    gp_appearance_destroy(s->app);
    gp_viewing_destroy(s->viewing);
    gp_gamut_destroy(s->gamut);
    gpt_ctx_destroy(s->ctx);
}

GP_TEST(ctx_config)
{
    gp_ctx_config c = GP_CTX_CONFIG_INIT;
    c.adaptation = 99;
    gp_ctx *ctx = NULL;
    GPT_CHECK(gp_ctx_create(&c, &ctx) == GP_ERR_INVALID_ARG);
    c.size = SIZE_BEFORE(gp_ctx_config, adaptation);
    GPT_OK(gp_ctx_create(&c, &ctx));
    gp_ctx_destroy(ctx);
}

GP_TEST(write_options)
{
    setup s;
    setup_make(&s);
    static const float bad[8] = {0};
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.exr_chromaticities = bad;
    GPT_CHECK(gp_image_write(s.ctx, s.image, gpt_tmp("full.exr"), &o) != GP_OK);
    o.size = SIZE_BEFORE(gp_write_options, exr_chromaticities);
    GPT_OK(gp_image_write(s.ctx, s.image, gpt_tmp("short.exr"), &o));
    /* a size that covers no field, or more than the library knows, is refused */
    o.size = sizeof o.size;
    GPT_CHECK(gp_image_write(s.ctx, s.image, gpt_tmp("none.exr"), &o) == GP_ERR_INVALID_ARG);
    o.size = sizeof o + 8;
    GPT_CHECK(gp_image_write(s.ctx, s.image, gpt_tmp("big.exr"), &o) == GP_ERR_INVALID_ARG);
    setup_free(&s);
}

GP_TEST(optimize_config)
{
    setup s;
    setup_make(&s);
    gp_optimize_config c = GP_OPTIMIZE_INIT;
    c.iterations = 1;
    c.bin_stops = 0;
    gp_solution *sol = NULL;
    GPT_CHECK(gp_optimize(s.ctx, s.image, s.gamut, s.app, &c, &sol) == GP_ERR_INVALID_ARG);
    c.size = SIZE_BEFORE(gp_optimize_config, bin_stops);
    GPT_OK(gp_optimize(s.ctx, s.image, s.gamut, s.app, &c, &sol));
    GPT_CHECK(gp_solution_config(sol)->bin_stops == 0.25);
    GPT_CHECK(gp_solution_config(sol)->iterations == 1);
    gp_solution_destroy(sol);
    setup_free(&s);
}

GP_TEST(press_params)
{
    gp_ctx *ctx = gpt_ctx();
    gp_press_params p;
    gp_press_params_default(&p);
    p.white_alpha = -1;
    gp_gamut *g = NULL;
    GPT_CHECK(gp_gamut_virtual(ctx, &p, 2, &g) == GP_ERR_INVALID_ARG);
    p.size = SIZE_BEFORE(gp_press_params, white_alpha);
    GPT_OK(gp_gamut_virtual(ctx, &p, 2, &g));
    gp_gamut_destroy(g);
    /* the loader changes only the fields the caller has, and keeps its size */
    const char *path = gpt_tmp("press.txt");
    gpt_write_file(path, "white_rho_d = 0.6\nwhite_alpha = 0.3\n", 36);
    GPT_OK(gp_press_params_load(ctx, path, &p));
    GPT_CHECK(p.white_rho_d == 0.6);
    GPT_CHECK(p.white_alpha == -1);
    GPT_CHECK(p.size == SIZE_BEFORE(gp_press_params, white_alpha));
    gpt_ctx_destroy(ctx);
}

GP_TEST(viewing_config)
{
    gp_ctx *ctx = gpt_ctx();
    gp_viewing_config c = GP_VIEWING_INIT;
    c.normalize = (gp_normalize)7;
    gp_viewing *vw = NULL;
    GPT_CHECK(gp_viewing_create(ctx, &c, &vw) == GP_ERR_INVALID_ARG);
    c.size = SIZE_BEFORE(gp_viewing_config, normalize);
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    GPT_CHECK(gp_viewing_get_config(vw)->normalize == GP_NORMALIZE_WHITE);
    GPT_CHECK(gp_viewing_get_config(vw)->size == sizeof(gp_viewing_config));
    gp_viewing_destroy(vw);
    gpt_ctx_destroy(ctx);
}

GP_TEST(compose_options)
{
    setup s;
    setup_make(&s);
    gp_compose_options o = GP_COMPOSE_INIT;
    o.print_stops = 1e9;
    gp_image *out = NULL;
    GPT_CHECK(gp_render_compose(s.ctx, s.image, s.image, &o, &out) == GP_ERR_INVALID_ARG);
    o.size = SIZE_BEFORE(gp_compose_options, print_stops);
    GPT_OK(gp_render_compose(s.ctx, s.image, s.image, &o, &out));
    gp_image_destroy(out);
    setup_free(&s);
}

GP_TEST(animation_options)
{
    setup s;
    setup_make(&s);
    const gp_image *frames[2] = {s.image, s.image};
    gp_animation_options o = GP_ANIMATION_INIT;
    o.quality = 500;
    GPT_CHECK(gp_animation_write(s.ctx, frames, 2, gpt_tmp("full.webp"), &o) == GP_ERR_INVALID_ARG);
    o.size = SIZE_BEFORE(gp_animation_options, quality);
    GPT_OK(gp_animation_write(s.ctx, frames, 2, gpt_tmp("short.webp"), &o));
    setup_free(&s);
}

GP_TEST(report_sources)
{
    setup s;
    setup_make(&s);
    gp_report_html_source h = GP_REPORT_HTML_INIT;
    h.inkmap = s.inkmap;
    h.gamut = s.gamut;
    h.viewing = s.viewing;
    h.appearance = s.app;
    h.viewer_max = -5;
    GPT_CHECK(gp_report_html_write(s.ctx, gpt_tmp("full.html"), &h) == GP_ERR_INVALID_ARG);
    h.size = SIZE_BEFORE(gp_report_html_source, viewer_max);
    GPT_OK(gp_report_html_write(s.ctx, gpt_tmp("short.html"), &h));

    /* the report JSON: appearance_s, left out, must not reach the total */
    gp_solution *sol = NULL;
    GPT_OK(gp_evaluate(s.ctx, s.image, s.gamut, s.app, s.inkmap, NULL, &sol));
    gp_report_source r = GP_REPORT_SOURCE_INIT;
    r.gamut = s.gamut;
    r.viewing = s.viewing;
    r.image = s.image;
    r.appearance_s = 1e6;
    r.size = SIZE_BEFORE(gp_report_source, appearance_s);
    const char *json = gpt_tmp("short.json");
    GPT_OK(gp_report_write(s.ctx, json, &r, sol));
    char *text = NULL;
    size_t n = 0;
    GPT_OK(gp_file_read(s.ctx, json, 0, &text, &n));
    GPT_CHECK(strstr(text, "1000000") == NULL);
    gp_file_free(s.ctx, text);
    r.size = sizeof r;
    GPT_OK(gp_report_write(s.ctx, json, &r, sol));
    GPT_OK(gp_file_read(s.ctx, json, 0, &text, &n));
    GPT_CHECK(strstr(text, "1000000") != NULL);
    gp_file_free(s.ctx, text);

    /* the reader fills only the fields the caller's struct has */
    gp_report_info info = GP_REPORT_INFO_INIT;
    gp_viewing_config viewing = GP_VIEWING_INIT;
    info.viewing = &viewing;
    info.exposure_count = -7;
    info.size = SIZE_BEFORE(gp_report_info, exposure_count);
    GPT_OK(gp_report_read(s.ctx, json, &info));
    GPT_CHECK(info.exposure_count == -7);
    GPT_CHECK(viewing.frames == 3);
    GPT_CHECK(info.size == SIZE_BEFORE(gp_report_info, exposure_count));
    gp_report_info_clear(s.ctx, &info);
    info = (gp_report_info)GP_REPORT_INFO_INIT;
    GPT_OK(gp_report_read(s.ctx, json, &info));
    GPT_CHECK(info.exposure_count == 3);
    for (int t = 0; t < 3; t++)
        GPT_CHECK(info.exposures[t] == gp_solution_exposures(sol)[t]);
    gp_report_info_clear(s.ctx, &info);
    gp_solution_destroy(sol);
    setup_free(&s);
}

GP_TEST(separate_config)
{
    if (!gpt_file_exists(GP_SEPARATE_DEFAULT_PRESS_PROFILE))
        gpt_skip(GP_SEPARATE_DEFAULT_PRESS_PROFILE " is missing (apt-get install libgs-common)");
    setup s;
    setup_make(&s);
    gp_separate_config c = GP_SEPARATE_INIT;
    c.white_alternate[0] = 5;
    GPT_CHECK(gp_separate_inkmap(s.ctx, s.inkmap, gpt_tmp("full.pdf"), &c, NULL) ==
              GP_ERR_INVALID_ARG);
    c.size = SIZE_BEFORE(gp_separate_config, white_alternate);
    GPT_OK(gp_separate_inkmap(s.ctx, s.inkmap, gpt_tmp("short.pdf"), &c, NULL));
    setup_free(&s);
}

GP_TEST_MAIN(GPT_CASE(ctx_config), GPT_CASE(write_options), GPT_CASE(optimize_config),
             GPT_CASE(press_params), GPT_CASE(viewing_config), GPT_CASE(compose_options),
             GPT_CASE(animation_options), GPT_CASE(report_sources), GPT_CASE(separate_config))
