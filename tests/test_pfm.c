/* SPDX-License-Identifier: MIT */
/*
 * The PFM reader and writer (src/formats/fmt_pfm.c): the shared file against its OpenEXR original,
 * both byte orders, grey maps, row order, the trailing-bytes policy, repairs, and round trips
 * through our writer and through pfstools.
 */
#include "gptest.h"
#include "internal.h"
#include "image/image.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Appends a float in the given byte order, independently of the host's. */
static void
put_float(gpt_buf *b, float f, bool little)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    uint8_t p[4];
    for (int k = 0; k < 4; k++)
        p[little ? k : 3 - k] = (uint8_t)(u >> (8 * k));
    gpt_put(b, p, 4);
}

static gp_status
read_buf(gp_ctx *ctx, const gpt_buf *b, const char *name, gp_image **img)
{
    const char *path = gpt_tmp(name);
    gpt_write_file(path, b->data, b->len);
    return gp_image_read(ctx, path, img);
}

static const float *
pixel(const gp_image *img, int x, int y)
{
    return gp_image_pixels_const(img) + ((size_t)y * (size_t)gp_image_width(img) + (size_t)x) * 3;
}

static bool
have_tool(const char *name)
{
    char cmd[256];
    snprintf(cmd, sizeof cmd, "command -v %s >/dev/null 2>&1", name);
    return system(cmd) == 0;
}

/* The largest |a - b| over all samples. */
static double
max_difference(const gp_image *a, const gp_image *b)
{
    GPT_REQUIRE(gp_image_width(a) == gp_image_width(b));
    GPT_REQUIRE(gp_image_height(a) == gp_image_height(b));
    size_t n = (size_t)gp_image_width(a) * (size_t)gp_image_height(a) * 3;
    const float *pa = gp_image_pixels_const(a), *pb = gp_image_pixels_const(b);
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        double d = fabs((double)pa[i] - (double)pb[i]);
        if (!(d <= worst))
            worst = d;
    }
    return worst;
}

/* pfstools wrote sunset.pfm from sunset.exr: the floats are the EXR's (half -> float exact),
 * so the two agree to float precision. */
GP_TEST(sunset_matches_exr)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *pfm, *exr;
    GPT_OK(gp_image_read(ctx, gpt_data("radiance/sunset.pfm"), &pfm));
    const gp_image_info *info = gp_image_get_info(pfm);
    GPT_CHECK(info->format == GP_FORMAT_PFM && strcmp(info->channels, "R,G,B") == 0);
    GPT_CHECK(gp_image_width(pfm) == 1024 && gp_image_height(pfm) == 512);
    gp_status st = gp_image_read(ctx, gpt_data("hdri/sunset.exr"), &exr);
    if (st == GP_ERR_UNSUPPORTED) {
        gp_image_destroy(pfm);
        gpt_ctx_destroy(ctx);
        gpt_skip("the OpenEXR reader is not built yet");
    }
    GPT_OK(st);
    /* pfstools passes the pixels through XYZ in float, which moves a small component by a
     * fraction of the pixel's largest. */
    const float *a = gp_image_pixels_const(pfm), *b = gp_image_pixels_const(exr);
    size_t bad = 0;
    for (size_t i = 0; i < (size_t)1024 * 512; i++) {
        double m = fmax(b[3 * i], fmax(b[3 * i + 1], b[3 * i + 2]));
        for (int c = 0; c < 3; c++)
            if (!(fabs(a[3 * i + (size_t)c] - b[3 * i + (size_t)c]) <= 1e-4 * m + 1e-5))
                bad++;
    }
    GPT_CHECK_MSG(bad == 0, "%zu samples differ", bad);
    gp_image_destroy(pfm);
    gp_image_destroy(exr);
    gpt_ctx_destroy(ctx);
}

/* The same against pfstools' own decoding of the EXR. */
GP_TEST(sunset_matches_exr_through_pfstools)
{
    if (!have_tool("pfsin") || !have_tool("pfsout"))
        gpt_skip("pfstools (pfsin, pfsout) is not installed");
    char cmd[4096], ref[1024];
    snprintf(ref, sizeof ref, "%s", gpt_tmp("ref.pfm"));
    snprintf(cmd, sizeof cmd, "pfsin '%s' 2>/dev/null | pfsout '%s'", gpt_data("hdri/sunset.exr"),
             ref);
    GPT_REQUIRE(system(cmd) == 0);
    gp_ctx *ctx = gpt_ctx();
    gp_image *pfm, *exr;
    GPT_OK(gp_image_read(ctx, gpt_data("radiance/sunset.pfm"), &pfm));
    GPT_OK(gp_image_read(ctx, ref, &exr));
    GPT_CHECK(max_difference(pfm, exr) <= 1e-3);
    gp_image_destroy(pfm);
    gp_image_destroy(exr);
    gpt_ctx_destroy(ctx);
}

/* Both byte orders, rows from the bottom up: a 2x2 file whose first row stored is the bottom. */
GP_TEST(byte_orders_and_rows)
{
    gp_ctx *ctx = gpt_ctx();
    for (int le = 0; le < 2; le++) {
        static gpt_buf b;
        b.len = 0;
        gpt_put_str(&b, le ? "PF\n2 2\n-1.0\n" : "PF\n2 2\n1.0\n");
        /* Stored order: bottom-left, bottom-right, top-left, top-right. */
        const float stored[4][3] = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {1.5f, 1e-20f, 3e30f}};
        for (int i = 0; i < 4; i++)
            for (int c = 0; c < 3; c++)
                put_float(&b, stored[i][c], le);
        gp_image *img;
        GPT_OK(read_buf(ctx, &b, "order.pfm", &img));
        GPT_CHECK(pixel(img, 0, 1)[0] == 1 && pixel(img, 1, 1)[2] == 6);
        GPT_CHECK(pixel(img, 0, 0)[1] == 8 && pixel(img, 1, 0)[0] == 1.5f);
        GPT_CHECK(pixel(img, 1, 0)[1] == 1e-20f && pixel(img, 1, 0)[2] == 3e30f);
        GPT_CHECK(strcmp(gp_image_get_info(img)->note, le ? "little-endian" : "big-endian") == 0);
        gp_image_destroy(img);
    }
    gpt_ctx_destroy(ctx);
}

/* Grey maps give R = G = B; any whitespace separates the header; the scale's magnitude is
 * ignored; CR LF after the scale is taken as the one separator when the size shows it. */
GP_TEST(grey_and_header_forms)
{
    static const char *const heads[] = {"Pf\n3 1\n-2.5\n", "Pf 3 1 -1 ", "Pf\t3\r\n1\n-0.5\t",
                                        "Pf\n3 1\n-1.0\r\n"};
    gp_ctx *ctx = gpt_ctx();
    for (int k = 0; k < 4; k++) {
        static gpt_buf b;
        b.len = 0;
        gpt_put_str(&b, heads[k]);
        for (int x = 0; x < 3; x++)
            put_float(&b, 0.25f * (float)(x + 1), true);
        gp_image *img;
        GPT_OK(read_buf(ctx, &b, "grey.pfm", &img));
        GPT_CHECK(strcmp(gp_image_get_info(img)->channels, "Y") == 0);
        for (int x = 0; x < 3; x++)
            for (int c = 0; c < 3; c++)
                GPT_CHECK_MSG(pixel(img, x, 0)[c] == 0.25f * (float)(x + 1), "header %d", k);
        gp_image_destroy(img);
    }
    gpt_ctx_destroy(ctx);
}

/* Bytes after the pixels are ignored, with a warning that says how many. */
GP_TEST(trailing_bytes_warn)
{
    static gpt_buf b;
    b.len = 0;
    gpt_put_str(&b, "PF\n1 1\n-1\n");
    for (int c = 0; c < 3; c++)
        put_float(&b, 2.0f, true);
    gpt_put_str(&b, "\nextra");
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(read_buf(ctx, &b, "trail.pfm", &img));
    GPT_CHECK(pixel(img, 0, 0)[2] == 2.0f);
    GPT_CHECK_MSG(strstr(gpt_last_warning(), "trail.pfm: ignored 6 bytes after the pixel data"),
                  "%s", gpt_last_warning());
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* NaN, +Inf, -Inf and negatives are repaired and counted. */
GP_TEST(repairs)
{
    static gpt_buf b;
    b.len = 0;
    gpt_put_str(&b, "PF\n2 1\n-1\n");
    const float v[6] = {NAN, 5.0f, -2.0f, INFINITY, -INFINITY, 1.0f};
    for (int i = 0; i < 6; i++)
        put_float(&b, v[i], true);
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(read_buf(ctx, &b, "nan.pfm", &img));
    const gp_image_info *info = gp_image_get_info(img);
    GPT_CHECK(info->repaired_nan == 1 && info->repaired_posinf == 1 &&
              info->repaired_negative == 2);
    GPT_CHECK(pixel(img, 0, 0)[0] == 0 && pixel(img, 0, 0)[2] == 0);
    GPT_CHECK(pixel(img, 1, 0)[0] == 0.0f); /* +Inf: the largest finite red, none: 0 */
    GPT_CHECK(pixel(img, 1, 0)[1] == 0.0f && pixel(img, 1, 0)[2] == 1.0f);
    GPT_CHECK(strstr(gpt_last_warning(), "nan.pfm: repaired 1 NaN") != NULL);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* Our writer: little-endian colour, exact floats; the exposure option scales. */
GP_TEST(write_round_trip)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *src, *back;
    GPT_OK(gp_image_create(ctx, 7, 3, &src));
    float *p = gp_image_pixels(src);
    for (int i = 0; i < 7 * 3 * 3; i++)
        p[i] = (float)(i * i) * 0.37f + 1e-7f * (float)i;
    const char *path = gpt_tmp("rt.pfm");
    GPT_OK(gp_image_write(ctx, src, path, NULL));
    GPT_OK(gp_image_read(ctx, path, &back));
    GPT_CHECK(memcmp(gp_image_pixels(back), p, 7 * 3 * 3 * sizeof(float)) == 0);
    GPT_CHECK(gp_image_get_info(back)->format == GP_FORMAT_PFM);
    gp_image_destroy(back);
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp != NULL);
    uint8_t head[64];
    size_t got = fread(head, 1, sizeof head, fp);
    fclose(fp);
    GPT_CHECK(got == sizeof head && memcmp(head, "PF\n7 3\n-1.0\n", 12) == 0);
    /* The first stored float is the bottom-left red, little-endian. */
    float first;
    uint32_t u = (uint32_t)head[12] | (uint32_t)head[13] << 8 | (uint32_t)head[14] << 16 |
                 (uint32_t)head[15] << 24;
    memcpy(&first, &u, 4);
    GPT_CHECK(first == p[2 * 7 * 3]);

    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.exposure_stops = -2.0;
    GPT_OK(gp_image_write(ctx, src, path, &o));
    GPT_OK(gp_image_read(ctx, path, &back));
    GPT_CHECK(gp_image_pixels(back)[20] == p[20] * 0.25f);
    gp_image_destroy(back);
    gp_image_destroy(src);
    gpt_ctx_destroy(ctx);
}

/* pfstools reads our file and writes it back (its own PFM writer), unchanged. */
GP_TEST(pfstools_round_trip)
{
    if (!have_tool("pfsin") || !have_tool("pfsout"))
        gpt_skip("pfstools (pfsin, pfsout) is not installed");
    gp_ctx *ctx = gpt_ctx();
    gp_image *src, *back;
    GPT_OK(gp_image_create(ctx, 9, 4, &src));
    float *p = gp_image_pixels(src);
    for (int i = 0; i < 9 * 4 * 3; i++)
        p[i] = 0.01f + 0.3f * (float)(i % 17) + (float)(i / 3 % 9); /* no symmetry */
    char ours[1024], theirs[1024], cmd[4096];
    snprintf(ours, sizeof ours, "%s", gpt_tmp("ours.pfm"));
    snprintf(theirs, sizeof theirs, "%s", gpt_tmp("theirs.pfm"));
    GPT_OK(gp_image_write(ctx, src, ours, NULL));
    snprintf(cmd, sizeof cmd, "pfsin '%s' | pfsout '%s'", ours, theirs);
    GPT_REQUIRE(system(cmd) == 0);
    GPT_OK(gp_image_read(ctx, theirs, &back));
    /* pfstools keeps XYZ inside: float rounding only. */
    GPT_CHECK(max_difference(src, back) <= 1e-5 * 12);
    gp_image_destroy(back);
    gp_image_destroy(src);
    gpt_ctx_destroy(ctx);
}

GP_TEST(allocation_failures)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *src, *back;
    GPT_OK(gp_image_create(ctx, 5, 4, &src));
    const char *path = gpt_tmp("alloc.pfm");
    GPT_OK(gp_image_write(ctx, src, path, NULL));
    int failed = 0;
    for (long n = 1; n < 50; n++) {
        gpt_fail_allocation(n);
        gp_status st = gp_image_read(ctx, path, &back);
        gpt_fail_allocation(0);
        if (st == GP_OK) {
            gp_image_destroy(back);
            break;
        }
        GPT_CHECK(st == GP_ERR_NOMEM && back == NULL);
        failed++;
    }
    GPT_CHECK(failed >= 3);
    const char *out = gpt_tmp("alloc-out.pfm");
    for (long n = 1; n < 50; n++) {
        gpt_fail_allocation(n);
        gp_status st = gp_image_write(ctx, src, out, NULL);
        gpt_fail_allocation(0);
        if (st == GP_OK)
            break;
        GPT_CHECK(st == GP_ERR_NOMEM && !gpt_file_exists(out));
    }
    gp_image_destroy(src);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(sunset_matches_exr), GPT_CASE(sunset_matches_exr_through_pfstools),
             GPT_CASE(byte_orders_and_rows), GPT_CASE(grey_and_header_forms),
             GPT_CASE(trailing_bytes_warn), GPT_CASE(repairs), GPT_CASE(write_round_trip),
             GPT_CASE(pfstools_round_trip), GPT_CASE(allocation_failures))
