/* SPDX-License-Identifier: MIT */
/*
 * Colour: a file's chromaticities are converted through XYZ as OpenEXR's
 * RGBtoXYZ and XYZtoRGB do (ImfChromaticities.cpp), with any primaries, CIE XYZ's and ACES
 * AP0's included, and no white adaptation unless the context asks for Bradford's.
 */
#include "gptest.h"
#include "image/image.h"

#include <math.h>
#include <string.h>

static const float xyz_chroma[8] = {1.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 1.0f / 3, 1.0f / 3};
/* ACES AP0 (SMPTE ST 2065-1): its blue primary has a negative y. */
static const float ap0_chroma[8] = {0.7347f, 0.2653f, 0.0f,     1.0f,
                                    0.0001f, -0.077f, 0.32168f, 0.33767f};

/* Every sample of b within 1% of a's pixel's largest component (and a tiny floor). */
static void
check_alike(const gp_image *a, const gp_image *b, const char *what)
{
    GPT_REQUIRE(gp_image_width(a) == gp_image_width(b));
    GPT_REQUIRE(gp_image_height(a) == gp_image_height(b));
    const float *pa = gp_image_pixels_const(a), *pb = gp_image_pixels_const(b);
    size_t n = (size_t)gp_image_width(a) * (size_t)gp_image_height(a), bad = 0;
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        double m = fmax(pa[3 * i], fmax(pa[3 * i + 1], pa[3 * i + 2]));
        double tol = 0.01 * m + 1e-6;
        for (int c = 0; c < 3; c++) {
            double d = fabs((double)pa[3 * i + (size_t)c] - (double)pb[3 * i + (size_t)c]);
            if (!(d <= tol))
                bad++;
            if (d / tol > worst)
                worst = d / tol;
        }
    }
    GPT_CHECK_MSG(bad == 0, "%s: %zu samples differ by more than 1%% (worst %.2fx)", what, bad,
                  worst);
}

/* Writes `src` as an OpenEXR file in the given primaries, reads it back. */
static gp_image *
round_trip(gp_ctx *ctx, const gp_image *src, const float chroma[8], const char *name)
{
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.exr_chromaticities = chroma;
    const char *path = gpt_tmp(name);
    GPT_OK(gp_image_write(ctx, src, path, &o));
    gp_image *back = NULL;
    GPT_OK(gp_image_read(ctx, path, &back));
    const gp_image_info *info = gp_image_get_info(back);
    GPT_CHECK(info->has_chromaticities);
    for (int k = 0; k < 8; k++)
        GPT_NEAR(info->chromaticities[k], chroma[k], 1e-6);
    return back;
}

/* A real photograph, and the Chromaticities folder's picture, written by our EXR writer in XYZ
 * and AP0 encodings, decode to their Rec.709 values within 1%. */
GP_TEST(xyz_and_ap0_encodings_decode_alike)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *photos[2] = {gpt_real_image(ctx, "city", 512, 256), NULL};
    GPT_OK(gp_image_read(ctx, gpt_data("openexr-images/Chromaticities/Rec709.exr"), &photos[1]));
    for (int k = 0; k < 2; k++) {
        gp_image *x = round_trip(ctx, photos[k], xyz_chroma, "xyz.exr");
        check_alike(photos[k], x, k ? "Rec709.exr as XYZ" : "city as XYZ");
        gp_image *a = round_trip(ctx, photos[k], ap0_chroma, "ap0.exr");
        check_alike(photos[k], a, k ? "Rec709.exr as AP0" : "city as AP0");
        gp_image_destroy(x);
        gp_image_destroy(a);
        gp_image_destroy(photos[k]);
    }
    gpt_ctx_destroy(ctx);
}

/* The command writes them too (convert --primaries) and reads them back alike. */
GP_TEST(convert_writes_other_primaries)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *src = gpt_real_image(ctx, "courtyard", 128, 64);
    GPT_OK(gp_image_write(ctx, src, gpt_tmp("in.pfm"), NULL));
    char args[4096];
    snprintf(args, sizeof args, "convert '%s' '%s' --primaries ap0", gpt_tmp("in.pfm"),
             gpt_tmp("ap0.exr"));
    GPT_CHECK_MSG(gpt_cli(args) == 0, "%s", gpt_cli_stderr());
    gp_image *back = NULL;
    GPT_OK(gp_image_read(ctx, gpt_tmp("ap0.exr"), &back));
    check_alike(src, back, "convert --primaries ap0");
    snprintf(args, sizeof args, "convert '%s' '%s' --primaries p3", gpt_tmp("in.pfm"),
             gpt_tmp("p3.exr"));
    GPT_CHECK(gpt_cli(args) == 1);
    gp_image_destroy(back);
    gp_image_destroy(src);
    gpt_ctx_destroy(ctx);
}

/* The folder's two encodings of one picture (RGB and luminance/chroma) decode alike: their
 * mean colours agree within 1% (chroma is subsampled, so pixels differ at edges). */
GP_TEST(chromaticities_folder_decodes_alike)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *rgb = NULL, *yc = NULL;
    GPT_OK(gp_image_read(ctx, gpt_data("openexr-images/Chromaticities/Rec709.exr"), &rgb));
    GPT_OK(gp_image_read(ctx, gpt_data("openexr-images/Chromaticities/Rec709_YC.exr"), &yc));
    gp_image_stats a = GP_IMAGE_STATS_INIT, b = GP_IMAGE_STATS_INIT;
    GPT_OK(gp_image_compute_stats(rgb, &a));
    GPT_OK(gp_image_compute_stats(yc, &b));
    for (int c = 0; c < 3; c++)
        GPT_NEAR(b.mean_rgb[c], a.mean_rgb[c], 0.01 * a.mean_rgb[c]);
    gp_image_destroy(rgb);
    gp_image_destroy(yc);
    gpt_ctx_destroy(ctx);
}

/* A white that is not D65 stays itself (OpenEXR's reading): RGB (1, 1, 1) under a D50 white
 * decodes to D50's XYZ in Rec.709, not to (1, 1, 1); Bradford, when asked, makes it white. */
GP_TEST(no_white_adaptation_unless_asked)
{
    static const float d50[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3457f, 0.3585f};
    /* XYZ of D50 (Y = 1), then the XYZ-to-Rec.709 matrix of IEC 61966-2-1 */
    const double X = 0.3457 / 0.3585, Z = (1 - 0.3457 - 0.3585) / 0.3585;
    const double want[3] = {3.2406 * X - 1.5372 - 0.4986 * Z, -0.9689 * X + 1.8758 + 0.0415 * Z,
                            0.0557 * X - 0.2040 + 1.0570 * Z};
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = NULL;
    GPT_OK(gp_image_create(ctx, 1, 1, &img));
    float *p = gp_image_pixels(img);
    for (int c = 0; c < 3; c++)
        p[c] = (float)want[c];
    /* through the D50 space's matrix, the file holds RGB (1, 1, 1): D50's own white */
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.exr_chromaticities = d50;
    GPT_OK(gp_image_write(ctx, img, gpt_tmp("d50.exr"), &o));
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
    for (int adapt = 0; adapt < 2; adapt++) {
        gp_ctx_config config = GP_CTX_CONFIG_INIT;
        config.adaptation = adapt ? GP_ADAPT_BRADFORD : GP_ADAPT_NONE;
        ctx = gpt_ctx_from(&config);
        gp_image *back = NULL;
        GPT_OK(gp_image_read(ctx, gpt_tmp("d50.exr"), &back));
        const float *q = gp_image_pixels_const(back);
        for (int c = 0; c < 3; c++)
            GPT_NEAR(q[c], adapt ? 1.0 : want[c], 2e-3);
        gp_image_destroy(back);
        gpt_ctx_destroy(ctx);
    }
    GPT_CHECK(fabs(want[2] - 1.0) > 0.2); /* D50 in Rec.709 is far from white: a real test */
}

GP_TEST_MAIN(GPT_CASE(xyz_and_ap0_encodings_decode_alike), GPT_CASE(convert_writes_other_primaries),
             GPT_CASE(chromaticities_folder_decodes_alike),
             GPT_CASE(no_white_adaptation_unless_asked))
