/* SPDX-License-Identifier: MIT */
/* The ink map: creation limits, the TIFF round trip, 3-sample and 16-bit files, failures. */
#include "gptest.h"
#include "internal.h"
#include "formats/fmt_tiff.h"

#include <stdlib.h>
#include <string.h>

GP_TEST(round_trip)
{
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m, *r;
    GPT_OK(gp_inkmap_create(ctx, 37, 11, &m));
    uint8_t *d = gp_inkmap_data(m);
    for (int i = 0; i < 37 * 11 * 4; i++)
        d[i] = (uint8_t)(i * 7 + i / 5);
    const char *p = gpt_tmp("inks.tif");
    GPT_OK(gp_inkmap_write(ctx, m, p));
    GPT_OK(gp_inkmap_read(ctx, p, &r));
    GPT_CHECK(gp_inkmap_width(r) == 37 && gp_inkmap_height(r) == 11);
    GPT_CHECK(memcmp(gp_inkmap_data_const(r), d, 37 * 11 * 4) == 0);
    /* nothing but the ink map is left in the folder */
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 1);
    gp_inkmap_destroy(m);
    gp_inkmap_destroy(r);
    gpt_ctx_destroy(ctx);
}

GP_TEST(three_samples_and_sixteen_bits)
{
    gp_ctx *ctx = gpt_ctx();
    uint8_t rgb[6 * 3];
    for (int i = 0; i < 18; i++)
        rgb[i] = (uint8_t)(40 * i);
    const char *p3 = gpt_tmp("rgb.tif");
    gp__tiff_layout l3 = {3, 2, 3, 8, 0};
    GPT_OK(gp__tiff_write(ctx, p3, p3, &l3, rgb));
    gp_inkmap *m;
    GPT_OK(gp_inkmap_read(ctx, p3, &m));
    const uint8_t *d = gp_inkmap_data_const(m);
    for (int i = 0; i < 6; i++) {
        GPT_CHECK(d[i * 4] == rgb[i * 3] && d[i * 4 + 2] == rgb[i * 3 + 2]);
        GPT_CHECK(d[i * 4 + 3] == 0);
    }
    gp_inkmap_destroy(m);
    uint16_t px[4 * 4];
    for (int i = 0; i < 16; i++)
        px[i] = (uint16_t)(i * 4000 + 100);
    const char *p16 = gpt_tmp("w16.tif");
    gp__tiff_layout l16 = {2, 2, 4, 16, 0};
    GPT_OK(gp__tiff_write(ctx, p16, p16, &l16, px));
    GPT_OK(gp_inkmap_read(ctx, p16, &m));
    d = gp_inkmap_data_const(m);
    for (int i = 0; i < 16; i++)
        GPT_CHECK(d[i] == (uint8_t)((px[i] + 128) / 257));
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST(bad_files)
{
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = (gp_inkmap *)1;
    const char *missing = gpt_tmp("missing.tif");
    GPT_CHECK(gp_inkmap_read(ctx, missing, &m) == GP_ERR_IO);
    GPT_CHECK(m == NULL);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "missing.tif") != NULL);
    const char *junk = gpt_tmp("junk.tif");
    gpt_write_file(junk, "II*\0garbage that is not a TIFF", 30);
    gp_status st = gp_inkmap_read(ctx, junk, &m);
    GPT_CHECK(st == GP_ERR_BAD_INPUT || st == GP_ERR_UNSUPPORTED);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "junk.tif") != NULL);
    /* a folder that does not exist: an I/O error and no file */
    GPT_OK(gp_inkmap_create(ctx, 2, 2, &m));
    const char *nodir = gpt_tmp("no/such/dir/inks.tif");
    GPT_CHECK(gp_inkmap_write(ctx, m, nodir) == GP_ERR_IO);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "inks.tif") != NULL);
    GPT_CHECK(!gpt_file_exists(nodir));
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST(limits)
{
    gp_ctx_config c = GP_CTX_CONFIG_INIT;
    c.max_pixels = 100;
    gp_ctx *ctx;
    GPT_OK(gp_ctx_create(&c, &ctx));
    gp_inkmap *m = (gp_inkmap *)1;
    GPT_CHECK(gp_inkmap_create(ctx, 11, 10, &m) == GP_ERR_LIMIT);
    GPT_CHECK(m == NULL);
    GPT_CHECK(gp_inkmap_create(ctx, 0, 10, &m) == GP_ERR_BAD_INPUT);
    GPT_OK(gp_inkmap_create(ctx, 10, 10, &m));
    gp_inkmap_destroy(m);
    gp_inkmap_destroy(NULL);
    gp_ctx_destroy(ctx);
}

GP_TEST(allocation_failures)
{
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *src;
    GPT_OK(gp_inkmap_create(ctx, 5, 5, &src));
    const char *p = gpt_tmp("a.tif");
    GPT_OK(gp_inkmap_write(ctx, src, p));
    bool done = false;
    for (long n = 1; n < 100 && !done; n++) {
        gp_inkmap *m = NULL;
        gpt_fail_allocation(n);
        gp_status st = gp_inkmap_read(ctx, p, &m);
        gpt_fail_allocation(0);
        if (st == GP_OK) {
            done = true;
            gp_inkmap_destroy(m);
        } else {
            GPT_CHECK(st == GP_ERR_NOMEM && m == NULL);
        }
    }
    GPT_CHECK(done);
    gp_inkmap_destroy(src);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(round_trip), GPT_CASE(three_samples_and_sixteen_bits), GPT_CASE(bad_files),
             GPT_CASE(limits), GPT_CASE(allocation_failures))
