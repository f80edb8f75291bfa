/* SPDX-License-Identifier: MIT */
/*
 * The Radiance RGBE reader and writer (src/formats/fmt_rgbe.c): the shared real files, agreement
 * with the OpenEXR originals and with pfstools and ImageMagick, every orientation, old and new RLE,
 * XYZE, EXPOSURE, COLORCORR, PRIMARIES, real-world header lines, and writer round trips.
 * Small files are built by hand here, byte by byte, with their expected pixels.
 */
#include "gptest.h"
#include "internal.h"
#include "image/image.h"

#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- helpers ---- */

static void
put4(gpt_buf *b, int r, int g, int bl, int e)
{
    uint8_t p[4] = {(uint8_t)r, (uint8_t)g, (uint8_t)bl, (uint8_t)e};
    gpt_put(b, p, 4);
}

/* The value Radiance decodes for mantissa m and exponent byte e: (m + 0.5) * 2^(e - 136). */
static double
rgbe_value(int m, int e)
{
    return e == 0 ? 0.0 : (m + 0.5) * ldexp(1.0, e - 136);
}

/* An independent float -> RGBE encoder for building files: round the largest component's
 * mantissa down, as Radiance's setcolr does. */
static void
put_float(gpt_buf *b, double r, double g, double bl)
{
    double d = fmax(r, fmax(g, bl));
    if (d <= 1e-32) {
        put4(b, 0, 0, 0, 0);
        return;
    }
    int e;
    frexp(d, &e);
    double f = ldexp(1.0, 8 - e);
    put4(b, (int)(r * f), (int)(g * f), (int)(bl * f), e + 128);
}

/* Writes b to a temporary file and reads it with gp_image_read. */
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

/* Counts samples where |a - b| > rel * (the larger pixel's largest component) + floor, and
 * reports the worst one. A sample that the reader of b repaired from a negative value (now 0)
 * is excused, as many as b's info counts: pfstools' writer turns negative components into
 * garbage mantissas (its setcolr casts them to unsigned char), and the DWAB originals have a
 * few small negatives. */
static size_t
compare(const gp_image *a, const gp_image *b, double rel, double floor_abs, const char *what)
{
    GPT_REQUIRE(gp_image_width(a) == gp_image_width(b));
    GPT_REQUIRE(gp_image_height(a) == gp_image_height(b));
    size_t n = (size_t)gp_image_width(a) * (size_t)gp_image_height(a), bad = 0, worst_i = 0;
    uint64_t excused = 0;
    double worst = 0;
    const float *pa = gp_image_pixels_const(a), *pb = gp_image_pixels_const(b);
    for (size_t i = 0; i < n; i++) {
        double ma = fmax(pa[3 * i], fmax(pa[3 * i + 1], pa[3 * i + 2]));
        double mb = fmax(pb[3 * i], fmax(pb[3 * i + 1], pb[3 * i + 2]));
        double tol = rel * fmax(ma, mb) + floor_abs;
        for (int c = 0; c < 3; c++) {
            double d = fabs((double)pa[3 * i + (size_t)c] - (double)pb[3 * i + (size_t)c]);
            if (!(d <= tol) && pb[3 * i + (size_t)c] == 0.0f) {
                excused++;
                continue;
            }
            if (!(d <= tol))
                bad++;
            if (!(d / tol <= worst)) {
                worst = d / tol;
                worst_i = i;
            }
        }
    }
    if (bad)
        gpt_fail_at(__FILE__, __LINE__,
                    "%s: %zu samples differ; worst at pixel %zu: (%g %g %g) vs (%g %g %g), %.2fx "
                    "the tolerance",
                    what, bad, worst_i, (double)pa[3 * worst_i], (double)pa[3 * worst_i + 1],
                    (double)pa[3 * worst_i + 2], (double)pb[3 * worst_i],
                    (double)pb[3 * worst_i + 1], (double)pb[3 * worst_i + 2], worst);
    GPT_CHECK_MSG(excused <= gp_image_get_info(b)->repaired_negative,
                  "%s: %llu samples differ where the reference is 0, only %llu were repaired", what,
                  (unsigned long long)excused,
                  (unsigned long long)gp_image_get_info(b)->repaired_negative);
    return bad;
}

static bool
have_tool(const char *name)
{
    char cmd[256];
    snprintf(cmd, sizeof cmd, "command -v %s >/dev/null 2>&1", name);
    return system(cmd) == 0;
}

static void
run_tool(const char *cmd)
{
    char full[4200];
    snprintf(full, sizeof full, "%s 2>/dev/null", cmd);
    GPT_REQUIRE(system(full) == 0);
}

/* A test picture with smooth gradients, flat areas (for runs) and an asymmetry that shows any
 * flip; values from about 1e-3 to `peak`. */
static gp_image *
test_picture(gp_ctx *ctx, int w, int h, double peak)
{
    gp_image *img;
    GPT_OK(gp_image_create(ctx, w, h, &img));
    float *p = gp_image_pixels(img);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            float *q = p + ((size_t)y * (size_t)w + (size_t)x) * 3;
            double t = (double)x / (w - 1), u = (double)y / (h - 1);
            if (x < w / 4) {
                q[0] = q[1] = q[2] = (float)(0.25 * peak); /* flat: runs in every component */
            } else {
                q[0] = (float)(peak * pow(t, 3) * (1 - 0.5 * u) + 1e-3);
                q[1] = (float)(peak * 0.5 * u * u + 2e-3);
                q[2] = (float)(peak * 0.3 * (1 - t) * u + 1e-3);
            }
        }
    return img;
}

/* ---- the shared real files ---- */

GP_TEST(real_files)
{
    const char *dir_path = gpt_data("radiance");
    char dir_copy[1024];
    snprintf(dir_copy, sizeof dir_copy, "%s", dir_path);
    DIR *dir = opendir(dir_copy);
    GPT_REQUIRE(dir != NULL);
    struct dirent *e;
    int files = 0;
    gp_ctx *ctx = gpt_ctx();
    while ((e = readdir(dir)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        char path[2048];
        snprintf(path, sizeof path, "%s/%s", dir_copy, e->d_name);
        gp_image *img;
        GPT_OK(gp_image_read(ctx, path, &img));
        const gp_image_info *info = gp_image_get_info(img);
        bool pfm = strstr(e->d_name, ".pfm") != NULL;
        GPT_CHECK(info->format == (pfm ? GP_FORMAT_PFM : GP_FORMAT_RGBE));
        GPT_CHECK(gp_image_width(img) == 1024 && gp_image_height(img) == 512);
        if (!pfm) {
            GPT_CHECK(strcmp(info->pixel_type, "rgbe") == 0);
            GPT_CHECK(strcmp(info->channels, "R,G,B") == 0);
            GPT_CHECK_MSG(strcmp(info->compression, "rle") == 0, "%s: %s", e->d_name,
                          info->compression);
            /* ImageMagick's all-zero PRIMARIES line means none. */
            GPT_CHECK(info->has_chromaticities == 0);
        }
        gp_image_stats s = GP_IMAGE_STATS_INIT;
        GPT_OK(gp_image_compute_stats(img, &s));
        GPT_CHECK_MSG(s.y_max > 0.5 && s.key > 0.01 && s.key < s.y_max, "%s: key %g max %g",
                      e->d_name, s.key, s.y_max);
        gp_image_destroy(img);
        files++;
    }
    closedir(dir);
    GPT_CHECK(files == 5);
    gpt_ctx_destroy(ctx);
}

/* Reads data/radiance/<file> and hdri/<name>.exr; clamp01 for ImageMagick's file, which its
 * non-HDRI build wrote from values clipped to [0, 1]. ImageMagick also drops the EXR's
 * chromaticities (Rec.709 Bradford-adapted to D50) and keeps its RGB numbers: those are what
 * our reader gives when asked to adapt the white back, not OpenEXR's unadapted reading. */
static void
check_against_exr(const char *file, const char *name, bool clamp01)
{
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.adaptation = clamp01 ? GP_ADAPT_BRADFORD : GP_ADAPT_NONE;
    gp_ctx *ctx = gpt_ctx_from(&config);
    char rel[256];
    gp_image *hdr, *exr;
    snprintf(rel, sizeof rel, "radiance/%s", file);
    GPT_OK(gp_image_read(ctx, gpt_data(rel), &hdr));
    snprintf(rel, sizeof rel, "hdri/%s.exr", name);
    gp_status st = gp_image_read(ctx, gpt_data(rel), &exr);
    if (st == GP_ERR_UNSUPPORTED) {
        gp_image_destroy(hdr);
        gpt_ctx_destroy(ctx);
        gpt_skip("the OpenEXR reader is not built yet");
    }
    GPT_OK(st);
    if (clamp01) {
        float *p = gp_image_pixels(exr);
        for (size_t i = 0; i < (size_t)1024 * 512 * 3; i++)
            p[i] = p[i] > 1.0f ? 1.0f : p[i];
    }
    /* RGBE keeps 8 bits of the largest component: 2^-8 relative, 1% leaves room for the
     * writers' own colour round trips; the floor covers tiny or negative EXR samples. */
    compare(hdr, exr, 0.01, 1e-4, file);
    gp_image_destroy(hdr);
    gp_image_destroy(exr);
    gpt_ctx_destroy(ctx);
}

GP_TEST(courtyard_matches_exr)
{
    check_against_exr("courtyard.hdr", "courtyard", false);
}

GP_TEST(forest_matches_exr)
{
    check_against_exr("forest.hdr", "forest", false);
}

GP_TEST(night_matches_exr)
{
    check_against_exr("night.hdr", "night", false);
}

GP_TEST(city_imagemagick_matches_exr)
{
    check_against_exr("city_imagemagick.hdr", "city", true);
}

/* The same comparison against pfstools' own decoding of the EXR, independent of our EXR
 * reader: pfsin X.exr | pfsout X.pfm. */
GP_TEST(matches_exr_through_pfstools)
{
    if (!have_tool("pfsin") || !have_tool("pfsout"))
        gpt_skip("pfstools (pfsin, pfsout) is not installed");
    static const char *const names[] = {"courtyard", "forest", "night", "city"};
    gp_ctx *ctx = gpt_ctx();
    for (int k = 0; k < 4; k++) {
        char rel[256], cmd[2048], pfm[1024];
        snprintf(rel, sizeof rel, "hdri/%s.exr", names[k]);
        snprintf(pfm, sizeof pfm, "%s", gpt_tmp("ref.pfm"));
        snprintf(cmd, sizeof cmd, "pfsin '%s' | pfsout '%s'", gpt_data(rel), pfm);
        run_tool(cmd);
        gp_image *ref, *hdr;
        GPT_OK(gp_image_read(ctx, pfm, &ref));
        bool im = k == 3;
        snprintf(rel, sizeof rel, "radiance/%s%s.hdr", names[k], im ? "_imagemagick" : "");
        GPT_OK(gp_image_read(ctx, gpt_data(rel), &hdr));
        if (im) {
            float *p = gp_image_pixels(ref);
            for (size_t i = 0; i < (size_t)1024 * 512 * 3; i++)
                p[i] = p[i] > 1.0f ? 1.0f : p[i];
        }
        compare(hdr, ref, 0.01, 1e-4, names[k]);
        gp_image_destroy(ref);
        gp_image_destroy(hdr);
    }
    gpt_ctx_destroy(ctx);
}

/* pfstools reads what we write and writes what we read: our PFM -> pfstools -> .hdr -> us,
 * and our .hdr -> pfstools -> .pfm -> us. */
GP_TEST(pfstools_round_trips)
{
    if (!have_tool("pfsin") || !have_tool("pfsout"))
        gpt_skip("pfstools (pfsin, pfsout) is not installed");
    gp_ctx *ctx = gpt_ctx();
    gp_image *src = test_picture(ctx, 64, 32, 50.0), *back;
    char ours[1024], theirs[1024], cmd[4096];
    snprintf(ours, sizeof ours, "%s", gpt_tmp("ours.pfm"));
    snprintf(theirs, sizeof theirs, "%s", gpt_tmp("theirs.hdr"));
    GPT_OK(gp_image_write(ctx, src, ours, NULL));
    snprintf(cmd, sizeof cmd, "pfsin '%s' | pfsout '%s'", ours, theirs);
    run_tool(cmd);
    GPT_OK(gp_image_read(ctx, theirs, &back));
    GPT_CHECK(gp_image_get_info(back)->format == GP_FORMAT_RGBE);
    compare(back, src, 0.01, 1e-6, "pfstools-written .hdr");
    gp_image_destroy(back);

    snprintf(ours, sizeof ours, "%s", gpt_tmp("ours.hdr"));
    snprintf(theirs, sizeof theirs, "%s", gpt_tmp("theirs.pfm"));
    GPT_OK(gp_image_write(ctx, src, ours, NULL));
    snprintf(cmd, sizeof cmd, "pfsin '%s' | pfsout '%s'", ours, theirs);
    run_tool(cmd);
    GPT_OK(gp_image_read(ctx, theirs, &back));
    /* pfstools decodes m * 2^(e-136), without Radiance's half step: up to 2^-7 apart. */
    compare(back, src, 0.015, 1e-6, "pfstools' reading of our .hdr");
    gp_image_destroy(back);
    gp_image_destroy(src);
    gpt_ctx_destroy(ctx);
}

/* The same with ImageMagick (a Q16 build without HDRI clips to [0, 1], so the picture does). */
GP_TEST(imagemagick_round_trips)
{
    if (!have_tool("convert"))
        gpt_skip("ImageMagick (convert) is not installed");
    gp_ctx *ctx = gpt_ctx();
    gp_image *src = test_picture(ctx, 48, 20, 1.0), *back;
    char ours[1024], theirs[1024], cmd[4096];
    snprintf(ours, sizeof ours, "%s", gpt_tmp("ours.pfm"));
    snprintf(theirs, sizeof theirs, "%s", gpt_tmp("theirs.hdr"));
    GPT_OK(gp_image_write(ctx, src, ours, NULL));
    snprintf(cmd, sizeof cmd, "convert '%s' '%s'", ours, theirs);
    run_tool(cmd);
    GPT_OK(gp_image_read(ctx, theirs, &back));
    compare(back, src, 0.01, 1e-4, "ImageMagick-written .hdr");
    gp_image_destroy(back);

    snprintf(ours, sizeof ours, "%s", gpt_tmp("ours.hdr"));
    snprintf(theirs, sizeof theirs, "%s", gpt_tmp("theirs.pfm"));
    GPT_OK(gp_image_write(ctx, src, ours, NULL));
    snprintf(cmd, sizeof cmd, "convert '%s' '%s'", ours, theirs);
    run_tool(cmd);
    GPT_OK(gp_image_read(ctx, theirs, &back));
    compare(back, src, 0.015, 1e-4, "ImageMagick's reading of our .hdr");
    gp_image_destroy(back);
    gp_image_destroy(src);
    gpt_ctx_destroy(ctx);
}

/* ---- hand-built files ---- */

/* All eight orientations of the 3x2 picture
 *     A B C
 *     D E F
 * with the pixels in the order each resolution string stores them (Radiance's y axis points
 * up; the first axis named is the slow one). */
GP_TEST(orientations)
{
    static const struct {
        const char *res;
        const char *order;
    } cases[8] = {{"-Y 2 +X 3", "ABCDEF"}, {"-Y 2 -X 3", "CBAFED"}, {"+Y 2 +X 3", "DEFABC"},
                  {"+Y 2 -X 3", "FEDCBA"}, {"+X 3 -Y 2", "ADBECF"}, {"+X 3 +Y 2", "DAEBFC"},
                  {"-X 3 -Y 2", "CFBEAD"}, {"-X 3 +Y 2", "FCEBDA"}};
    gp_ctx *ctx = gpt_ctx();
    for (int k = 0; k < 8; k++) {
        static gpt_buf b;
        b.len = 0;
        gpt_put_str(&b, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n");
        gpt_put_str(&b, cases[k].res);
        gpt_put_str(&b, "\n");
        /* Letter L is the pixel with red mantissa 130 + 10 * (L - 'A'). */
        for (int i = 0; i < 6; i++)
            put4(&b, 130 + 10 * (cases[k].order[i] - 'A'), 0, 0, 129);
        gp_image *img;
        GPT_OK(read_buf(ctx, &b, "orient.hdr", &img));
        GPT_REQUIRE(gp_image_width(img) == 3 && gp_image_height(img) == 2);
        for (int y = 0; y < 2; y++)
            for (int x = 0; x < 3; x++) {
                int letter = y * 3 + x;
                GPT_CHECK_MSG(fabs(pixel(img, x, y)[0] - rgbe_value(130 + 10 * letter, 129)) < 1e-6,
                              "%s: pixel (%d,%d) is %g, expected letter %c", cases[k].res, x, y,
                              (double)pixel(img, x, y)[0], 'A' + letter);
            }
        GPT_CHECK(strcmp(gp_image_get_info(img)->compression, "flat") == 0);
        gp_image_destroy(img);
    }
    gpt_ctx_destroy(ctx);
}

/* Old-style runs: "1 1 1 n" repeats the previous pixel n times, and a second repeat adds
 * n << 8. A 300-pixel scanline: P, 43 repeats, 256 repeats (1 << 8). The second scanline is
 * flat and starts with a pixel that begins 2 2 (blue >= 128), which is not a new-RLE marker. */
GP_TEST(old_rle)
{
    static gpt_buf b;
    b.len = 0;
    gpt_put_str(&b, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 300\n");
    put4(&b, 200, 100, 50, 130);
    put4(&b, 1, 1, 1, 43);
    put4(&b, 1, 1, 1, 1);
    for (int x = 0; x < 300; x++)
        put4(&b, x == 0 ? 2 : 150, 2, x == 0 ? 200 : 10, 131);
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(read_buf(ctx, &b, "old.hdr", &img));
    int bad = 0;
    for (int x = 0; x < 300; x++) {
        const float *p = pixel(img, x, 0);
        if (fabs(p[0] - rgbe_value(200, 130)) > 1e-6 || fabs(p[1] - rgbe_value(100, 130)) > 1e-6 ||
            fabs(p[2] - rgbe_value(50, 130)) > 1e-6)
            bad++;
    }
    GPT_CHECK_MSG(bad == 0, "%d pixels of the repeated scanline are wrong", bad);
    GPT_NEAR(pixel(img, 0, 1)[0], rgbe_value(2, 131), 1e-7);
    GPT_NEAR(pixel(img, 0, 1)[2], rgbe_value(200, 131), 1e-7);
    GPT_NEAR(pixel(img, 299, 1)[0], rgbe_value(150, 131), 1e-7);
    GPT_CHECK(strcmp(gp_image_get_info(img)->compression, "mixed") == 0);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* New-style RLE by hand, width 8: red is a run of 8, green literals 0..7, blue a run of 3
 * then a literal of 5, exponent a run of 8; then a scanline with a run of 5 and a literal 3. */
GP_TEST(new_rle)
{
    static gpt_buf b;
    b.len = 0;
    gpt_put_str(&b, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 8\n");
    const uint8_t line0[] = {2,   2,   0,  8,                      /* marker */
                             136, 200,                             /* red */
                             8,   10,  20, 30, 40, 50, 60, 70, 80, /* green */
                             131, 7,   5,  1,  2,  3,  4,  5,      /* blue */
                             136, 129};                            /* exp */
    const uint8_t line1[] = {2, 2, 0, 8, 133, 255, 3, 1, 2, 3, 136, 128, 136, 0, 136, 130};
    gpt_put(&b, line0, sizeof line0);
    gpt_put(&b, line1, sizeof line1);
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(read_buf(ctx, &b, "new.hdr", &img));
    for (int x = 0; x < 8; x++) {
        GPT_NEAR(pixel(img, x, 0)[0], rgbe_value(200, 129), 1e-7);
        GPT_NEAR(pixel(img, x, 0)[1], rgbe_value(10 * (x + 1), 129), 1e-7);
        GPT_NEAR(pixel(img, x, 0)[2], rgbe_value(x < 3 ? 7 : x - 2, 129), 1e-7);
        GPT_NEAR(pixel(img, x, 1)[0], rgbe_value(x < 5 ? 255 : x - 4, 130), 1e-7);
        GPT_NEAR(pixel(img, x, 1)[1], rgbe_value(128, 130), 1e-7);
        GPT_NEAR(pixel(img, x, 1)[2], 0.5 * ldexp(1.0, 130 - 136), 1e-7);
    }
    GPT_CHECK(strcmp(gp_image_get_info(img)->compression, "rle") == 0);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* 32-bit_rle_xyze: the CIE XYZ of D65 white and of the Rec.709 primaries (IEC 61966-2-1's
 * matrix columns) read as linear Rec.709 (1,1,1), (1,0,0), (0,1,0), (0,0,1). */
GP_TEST(xyze)
{
    static gpt_buf b;
    b.len = 0;
    gpt_put_str(&b, "#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 4\n");
    put_float(&b, 0.9505, 1.0, 1.0890);
    put_float(&b, 0.4124, 0.2126, 0.0193);
    put_float(&b, 0.3576, 0.7152, 0.1192);
    put_float(&b, 0.1805, 0.0722, 0.9505);
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(read_buf(ctx, &b, "xyz.hdr", &img));
    GPT_CHECK(strcmp(gp_image_get_info(img)->channels, "X,Y,Z") == 0);
    static const double expect[4][3] = {{1, 1, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int x = 0; x < 4; x++)
        for (int c = 0; c < 3; c++)
            GPT_NEAR(pixel(img, x, 0)[c], expect[x][c], 0.02);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* EXPOSURE= and COLORCORR= accumulate (products) and the pixels are divided by them. */
GP_TEST(exposure_colorcorr)
{
    static gpt_buf b;
    b.len = 0;
    gpt_put_str(&b, "#?RADIANCE\nEXPOSURE=2\nFORMAT=32-bit_rle_rgbe\nCOLORCORR=1 2 4\n"
                    "EXPOSURE= 4.0\nCOLORCORR= 0.5 1 1\n\n-Y 1 +X 2\n");
    put4(&b, 128, 128, 128, 136);
    put4(&b, 200, 100, 0, 140);
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(read_buf(ctx, &b, "expo.hdr", &img));
    const double cc[3] = {0.5, 2, 4};
    const int m1[3] = {200, 100, 0};
    for (int c = 0; c < 3; c++) {
        GPT_NEAR(pixel(img, 0, 0)[c], 128.5 / (8 * cc[c]), 1e-5);
        GPT_NEAR(pixel(img, 1, 0)[c], rgbe_value(m1[c], 140) / (8 * cc[c]), 1e-4);
    }
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* PRIMARIES=: Rec.2020 pixels come out in Rec.709 by the well-known BT.2087 matrix (both D65,
 * so no adaptation); the out-of-gamut negatives are repaired and counted. Rec.709 primaries
 * change nothing; all zeros mean none. */
GP_TEST(primaries)
{
    static gpt_buf b;
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    b.len = 0;
    gpt_put_str(&b, "#?RADIANCE\nPRIMARIES=0.708 0.292 0.170 0.797 0.131 0.046 0.3127 0.3290\n"
                    "FORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n");
    put4(&b, 128, 0, 0, 129); /* red of 1.0039 */
    put4(&b, 0, 128, 0, 129);
    GPT_OK(read_buf(ctx, &b, "p2020.hdr", &img));
    const gp_image_info *info = gp_image_get_info(img);
    GPT_CHECK(info->has_chromaticities == 1);
    GPT_NEAR(info->chromaticities[0], 0.708, 1e-6);
    GPT_NEAR(info->chromaticities[7], 0.3290, 1e-6);
    /* A zero mantissa reads as half a step, as in Radiance's colr_color. */
    const double v = rgbe_value(128, 129), z = rgbe_value(0, 129);
    GPT_NEAR(pixel(img, 0, 0)[0], 1.6605 * v - 0.5876 * z - 0.0728 * z, 2e-3);
    GPT_NEAR(pixel(img, 0, 0)[1], 0.0, 1e-7); /* -0.1246 v + 1.1246 z, repaired */
    GPT_NEAR(pixel(img, 0, 0)[2], 0.0, 1e-7); /* -0.0182 v + 1.0181 z */
    GPT_NEAR(pixel(img, 1, 0)[1], -0.1246 * z + 1.1329 * v - 0.0083 * z, 2e-3);
    GPT_CHECK(info->repaired_negative == 4);
    gp_image_destroy(img);

    for (int k = 0; k < 2; k++) {
        b.len = 0;
        gpt_put_str(&b, k == 0 ? "#?RADIANCE\nPRIMARIES=0.640 0.330 0.300 0.600 0.150 0.060 "
                                 "0.3127 0.3290\n\n-Y 1 +X 1\n"
                               : "#?RADIANCE\nGAMMA=1\nPRIMARIES=0 0 0 0 0 0 0 0\n\n-Y 1 +X 1\n");
        put4(&b, 128, 64, 32, 129);
        GPT_OK(read_buf(ctx, &b, "p709.hdr", &img));
        GPT_CHECK(gp_image_get_info(img)->has_chromaticities == (k == 0));
        GPT_NEAR(pixel(img, 0, 0)[0], rgbe_value(128, 129), 1e-4);
        GPT_NEAR(pixel(img, 0, 0)[1], rgbe_value(64, 129), 1e-4);
        GPT_NEAR(pixel(img, 0, 0)[2], rgbe_value(32, 129), 1e-4);
        gp_image_destroy(img);
    }
    gpt_ctx_destroy(ctx);
}

/* Header lines as real files carry them: other programs' magic, comments, the commands that
 * made the file, VIEW=, SOFTWARE=, PIXASPECT=, GAMMA=, CAPDATE=, CR LF line ends; and files
 * without the magic line, which Radiance's header reader accepts. */
GP_TEST(header_lines)
{
    static const char *const headers[] = {
        "#?RGBE\r\n# Made with Photosphere\r\nFORMAT=32-bit_rle_rgbe\r\nSOFTWARE=x 1.0\r\n\r\n",
        "#?RADIANCE\nrpict -vtv -vp 0 0 1 -x 512 scene.oct\nVIEW= -vtv -vp 0 0 1 -vd 0 1 0\n"
        "pfilt -x /2 -y /2\nPIXASPECT=1.000000\nGAMMA=2.2\nCAPDATE=2024:01:01 12:00:00\n"
        "FORMAT=32-bit_rle_rgbe\n\n",
        "FORMAT=32-bit_rle_rgbe\n\n",
        "EXPOSURE=1\nFORMAT=32-bit_rle_rgbe\n\n",
    };
    gp_ctx *ctx = gpt_ctx();
    for (int k = 0; k < 4; k++) {
        static gpt_buf b;
        b.len = 0;
        gpt_put_str(&b, headers[k]);
        gpt_put_str(&b, "-Y 1 +X 2\n");
        put4(&b, 128, 64, 32, 130);
        put4(&b, 255, 255, 255, 120);
        gp_image *img;
        GPT_OK(read_buf(ctx, &b, "header.hdr", &img));
        GPT_NEAR(pixel(img, 0, 0)[1], rgbe_value(64, 130), 1e-7);
        GPT_NEAR(pixel(img, 1, 0)[2], rgbe_value(255, 120), 1e-9);
        gp_image_destroy(img);
    }
    gpt_ctx_destroy(ctx);
}

/* ---- the writer ---- */

static void
check_round_trip(int w, int h, bool expect_rle)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *src = test_picture(ctx, w, h, 1e4), *back;
    /* Values across the whole float range RGBE covers, and ones it cannot hold. */
    float *p = gp_image_pixels(src);
    p[0] = 1e-30f;
    p[1] = 3e37f;
    p[2] = 0.0f;
    const char *path = gpt_tmp("rt.hdr");
    GPT_OK(gp_image_write(ctx, src, path, NULL));
    GPT_OK(gp_image_read(ctx, path, &back));
    GPT_CHECK(strcmp(gp_image_get_info(back)->compression, expect_rle ? "rle" : "flat") == 0);
    /* Within RGBE's precision: 2^-8 of each pixel's largest component. */
    compare(back, src, ldexp(1.0, -8) * 1.0001, 0, "round trip");
    gp_image_destroy(back);

    /* The header as Radiance writes it, then the first scanline's marker. */
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp != NULL);
    char head[256] = {0};
    size_t got = fread(head, 1, sizeof head - 1, fp);
    fclose(fp);
    char res[64];
    snprintf(res, sizeof res, "\n\n-Y %d +X %d\n", h, w);
    GPT_CHECK(got > 40 && strncmp(head, "#?RADIANCE\n", 11) == 0);
    GPT_CHECK(strstr(head, "\nFORMAT=32-bit_rle_rgbe\n") != NULL);
    const char *r = strstr(head, res);
    GPT_REQUIRE(r != NULL);
    const uint8_t *px = (const uint8_t *)r + strlen(res);
    if (expect_rle)
        GPT_CHECK(px[0] == 2 && px[1] == 2 && px[2] == (w >> 8) && px[3] == (w & 255));

    /* The exposure option scales the values written. */
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.exposure_stops = 1.0;
    GPT_OK(gp_image_write(ctx, src, path, &o));
    GPT_OK(gp_image_read(ctx, path, &back));
    GPT_NEAR(pixel(back, w - 1, h - 1)[0], 2 * pixel(src, w - 1, h - 1)[0],
             0.01 * 2 * pixel(src, w - 1, h - 1)[0]);
    gp_image_destroy(back);
    gp_image_destroy(src);
    gpt_ctx_destroy(ctx);
}

GP_TEST(write_round_trip_rle)
{
    check_round_trip(50, 7, true);
}

GP_TEST(write_round_trip_flat)
{
    check_round_trip(5, 3, false);     /* too narrow for RLE */
    check_round_trip(33000, 2, false); /* too wide for its 15-bit length */
}

/* Flat areas compress; NaN, negatives and +Inf become 0, 0 and the largest value. */
GP_TEST(write_special_values)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img, *back;
    GPT_OK(gp_image_create(ctx, 1000, 10, &img));
    float *p = gp_image_pixels(img);
    for (size_t i = 0; i < (size_t)1000 * 10 * 3; i++)
        p[i] = 0.5f;
    p[0] = NAN;
    p[1] = -3.0f;
    p[2] = INFINITY;
    const char *path = gpt_tmp("special.hdr");
    GPT_OK(gp_image_write(ctx, img, path, NULL));
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp != NULL);
    fseek(fp, 0, SEEK_END);
    long size = ftell(fp);
    fclose(fp);
    GPT_CHECK_MSG(size < 1000, "a flat 1000x10 picture took %ld bytes", size);
    GPT_OK(gp_image_read(ctx, path, &back));
    /* 0 has no exact RGBE form beside a large component: half a mantissa step. */
    const float *q = pixel(back, 0, 0);
    GPT_CHECK(q[2] > 1e37f && isfinite(q[2]));
    GPT_CHECK(q[0] <= ldexp(q[2], -8) && q[1] <= ldexp(q[2], -8));
    GPT_NEAR(pixel(back, 5, 5)[1], 0.5, 0.5 / 256);
    gp_image_destroy(back);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* Every allocation of a read and of a write can fail: NOMEM, nothing leaks, no file is left. */
GP_TEST(allocation_failures)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *src = test_picture(ctx, 40, 6, 10.0), *back;
    const char *path = gpt_tmp("alloc.hdr");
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
    GPT_CHECK(failed >= 3); /* the file, the image, its pixels, the RGBE buffer */
    const char *out = gpt_tmp("alloc-out.hdr");
    for (long n = 1; n < 50; n++) {
        gpt_fail_allocation(n);
        gp_status st = gp_image_write(ctx, src, out, NULL);
        gpt_fail_allocation(0);
        if (st == GP_OK)
            break;
        GPT_CHECK(st == GP_ERR_NOMEM);
        GPT_CHECK(!gpt_file_exists(out));
    }
    gp_image_destroy(src);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(real_files), GPT_CASE(courtyard_matches_exr), GPT_CASE(forest_matches_exr),
             GPT_CASE(night_matches_exr), GPT_CASE(city_imagemagick_matches_exr),
             GPT_CASE(matches_exr_through_pfstools), GPT_CASE(pfstools_round_trips),
             GPT_CASE(imagemagick_round_trips), GPT_CASE(orientations), GPT_CASE(old_rle),
             GPT_CASE(new_rle), GPT_CASE(xyze), GPT_CASE(exposure_colorcorr), GPT_CASE(primaries),
             GPT_CASE(header_lines), GPT_CASE(write_round_trip_rle),
             GPT_CASE(write_round_trip_flat), GPT_CASE(write_special_values),
             GPT_CASE(allocation_failures))
