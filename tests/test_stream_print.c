/* SPDX-License-Identifier: MIT */
/*
 * Prints in rows (docs/design.md): a print streamed from the file in
 * strips equals the print of the image in memory bit for bit (inks, exposures,
 * every measure), whatever the threads; an evaluation in rows equals one in
 * memory and reproduces the print's measures; an input that changes between the
 * two passes is refused.
 */
#include "gptest.h"
#include "image/image.h"

#include <stdlib.h>
#include <string.h>

static void
setup(gp_ctx *ctx, gp_gamut **g, gp_viewing **v, gp_appearance **a)
{
    GPT_OK(gp_gamut_virtual(ctx, NULL, 16, g));
    gp_viewing_config vc = GP_VIEWING_INIT;
    GPT_OK(gp_viewing_fit_gamut(ctx, &vc, *g));
    GPT_OK(gp_viewing_create(ctx, &vc, v));
    GPT_OK(gp_appearance_compute(ctx, *g, *v, a));
}

static gp_status
reader_rows(void *user, int32_t y0, int32_t rows, float *rgb)
{
    return gp_image_reader_read(user, y0, rows, rgb);
}

/* The inks a streamed print sends, collected; and how the rows came. */
typedef struct collected {
    uint8_t *inks;
    int32_t width, next_row, calls;
} collected;

static gp_status
collect(void *user, int32_t y0, int32_t rows, const uint8_t *inks)
{
    collected *c = user;
    GPT_CHECK(y0 == c->next_row);
    memcpy(c->inks + (size_t)y0 * (size_t)c->width * 4, inks, (size_t)rows * (size_t)c->width * 4);
    c->next_row = y0 + rows;
    c->calls++;
    return GP_OK;
}

static void
same_solution(const gp_solution *a, const gp_solution *b)
{
    int frames = gp_solution_frames(a);
    GPT_CHECK(frames == gp_solution_frames(b));
    GPT_CHECK(memcmp(gp_solution_exposures(a), gp_solution_exposures(b),
                     (size_t)frames * sizeof(double)) == 0);
    GPT_CHECK(gp_solution_key(a) == gp_solution_key(b));
    GPT_CHECK(memcmp(gp_solution_metrics(a), gp_solution_metrics(b), sizeof(gp_metrics)) == 0);
}

/* One photograph at full size, as `print` streams it and as a caller prints it
 * in memory. */
static void
streamed_equals_memory(const char *file, gp_init_rule init)
{
    gp_ctx *ctx = gpt_ctx();
    const char *path = gpt_data(file);
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    setup(ctx, &g, &v, &a);
    gp_optimize_config cfg = GP_OPTIMIZE_INIT;
    cfg.init = init;
    gp_image *img;
    GPT_OK(gp_image_read(ctx, path, &img));
    gp_solution *mem;
    GPT_OK(gp_optimize(ctx, img, g, a, &cfg, &mem));
    gp_image_reader *r;
    GPT_OK(gp_image_reader_open(ctx, path, &r));
    int32_t w = gp_image_reader_width(r), h = gp_image_reader_height(r);
    collected c = {malloc((size_t)w * (size_t)h * 4), w, 0, 0};
    GPT_REQUIRE(c.inks);
    gp_solution *streamed;
    GPT_OK(gp_optimize_rows(ctx, w, h, reader_rows, r, g, a, &cfg, collect, &c, &streamed));
    GPT_CHECK(c.next_row == h && c.calls > 1);
    GPT_CHECK(gp_solution_inkmap(streamed) == NULL);
    GPT_CHECK(gp_solution_width(streamed) == w && gp_solution_height(streamed) == h);
    GPT_CHECK(memcmp(c.inks, gp_inkmap_data_const(gp_solution_inkmap(mem)),
                     (size_t)w * (size_t)h * 4) == 0);
    same_solution(mem, streamed);
    /* the measures are a real print's, not a degenerate one's */
    const gp_seen *seen = &gp_solution_metrics(streamed)->seen;
    GPT_CHECK(seen->coverage > 0.5 && seen->distinct_exposures > 1);
    gp_solution_destroy(streamed);
    gp_solution_destroy(mem);
    gp_image_reader_close(r);
    gp_image_destroy(img);
    free(c.inks);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(streamed_print_equals_memory_exr)
{
    streamed_equals_memory("hdri/courtyard.exr", GP_INIT_SWEEP);
}

GP_TEST(streamed_print_equals_memory_rgbe)
{
    streamed_equals_memory("radiance/city_imagemagick.hdr", GP_INIT_SWEEP);
}

/* The order repair's pairs are gathered in pass 1 too. */
GP_TEST(streamed_print_equals_memory_order_repair)
{
    streamed_equals_memory("radiance/night.hdr", GP_INIT_MINMAX);
}

/* The same print with one thread and with several: the sums are taken in row
 * order. */
GP_TEST(print_independent_of_threads)
{
    gp_solution *sol[2];
    gp_ctx *ctx[2];
    gp_image *img = NULL;
    for (int k = 0; k < 2; k++) {
        gp_ctx_config cc = GP_CTX_CONFIG_INIT;
        cc.threads = k == 0 ? 1 : 3;
        /* the second context is not the counted one: the leak count covers one at a time */
        if (k == 0)
            ctx[k] = gpt_ctx_from(&cc);
        else
            GPT_OK(gp_ctx_create(&cc, &ctx[k]));
        if (!img)
            img = gpt_real_image(ctx[k], "forest", 512, 256);
        gp_gamut *g;
        gp_viewing *v;
        gp_appearance *a;
        setup(ctx[k], &g, &v, &a);
        GPT_OK(gp_optimize(ctx[k], img, g, a, NULL, &sol[k]));
        gp_appearance_destroy(a);
        gp_viewing_destroy(v);
        gp_gamut_destroy(g);
    }
    same_solution(sol[0], sol[1]);
    GPT_CHECK(memcmp(gp_inkmap_data_const(gp_solution_inkmap(sol[0])),
                     gp_inkmap_data_const(gp_solution_inkmap(sol[1])), 512 * 256 * 4) == 0);
    for (int k = 0; k < 2; k++)
        gp_solution_destroy(sol[k]);
    gp_image_destroy(img);
    gp_ctx_destroy(ctx[1]);
    gpt_ctx_destroy(ctx[0]);
}

typedef struct image_source {
    const gp_image *image;
    int passes;
    bool change; /* the second pass sees a brighter image */
} image_source;

static gp_status
image_rows(void *user, int32_t y0, int32_t rows, float *rgb)
{
    image_source *s = user;
    int32_t w = gp_image_width(s->image);
    if (y0 == 0)
        s->passes++;
    size_t n = (size_t)rows * (size_t)w * 3;
    memcpy(rgb, gp_image_pixels_const(s->image) + (size_t)y0 * (size_t)w * 3, n * sizeof(float));
    if (s->change && s->passes == 2)
        for (size_t i = 0; i < n; i++)
            rgb[i] *= 3;
    return GP_OK;
}

static gp_status
inkmap_rows(void *user, int32_t y0, int32_t rows, uint8_t *inks)
{
    const gp_inkmap *m = user;
    size_t row = (size_t)gp_inkmap_width(m) * 4;
    memcpy(inks, gp_inkmap_data_const(m) + (size_t)y0 * row, (size_t)rows * row);
    return GP_OK;
}

/* An evaluation in rows equals one in memory, and at the print's exposures both
 * reproduce the print's measures. */
GP_TEST(evaluation_in_rows_equals_memory)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "interior", 600, 300);
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    setup(ctx, &g, &v, &a);
    gp_solution *print, *mem, *rows, *fitted;
    GPT_OK(gp_optimize(ctx, img, g, a, NULL, &print));
    const gp_inkmap *inks = gp_solution_inkmap(print);
    const double *s = gp_solution_exposures(print);
    image_source src = {img, 0, false};
    GPT_OK(gp_evaluate(ctx, img, g, a, inks, s, &mem));
    GPT_OK(gp_evaluate_rows(ctx, 600, 300, image_rows, &src, inkmap_rows, (void *)inks, g, a, s,
                            &rows));
    GPT_CHECK(src.passes == 2);
    same_solution(mem, rows);
    same_solution(print, rows);
    /* fitted exposures: the same in rows and in memory */
    GPT_OK(gp_evaluate_rows(ctx, 600, 300, image_rows, &src, inkmap_rows, (void *)inks, g, a, NULL,
                            &fitted));
    gp_solution *fitted_mem;
    GPT_OK(gp_evaluate(ctx, img, g, a, inks, NULL, &fitted_mem));
    same_solution(fitted, fitted_mem);
    gp_solution_destroy(fitted_mem);
    gp_solution_destroy(fitted);
    gp_solution_destroy(rows);
    gp_solution_destroy(mem);
    gp_solution_destroy(print);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

static gp_status
discard(void *user, int32_t y0, int32_t rows, const uint8_t *inks)
{
    (void)user;
    (void)y0;
    (void)rows;
    (void)inks;
    return GP_OK;
}

/* A file rewritten while it is printed: the second reading finds colours the
 * first did not. */
GP_TEST(input_changed_between_passes)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "city", 256, 128);
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    setup(ctx, &g, &v, &a);
    image_source src = {img, 0, true};
    gp_solution *sol = NULL;
    GPT_CHECK(gp_optimize_rows(ctx, 256, 128, image_rows, &src, g, a, NULL, discard, NULL, &sol) ==
              GP_ERR_BAD_INPUT);
    GPT_CHECK(sol == NULL);
    GPT_CHECK(strstr(gpt_last_message(), "changed") != NULL);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(streamed_print_equals_memory_exr),
             GPT_CASE(streamed_print_equals_memory_rgbe),
             GPT_CASE(streamed_print_equals_memory_order_repair),
             GPT_CASE(print_independent_of_threads), GPT_CASE(evaluation_in_rows_equals_memory),
             GPT_CASE(input_changed_between_passes))
