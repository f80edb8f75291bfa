/* SPDX-License-Identifier: MIT */
/* PNG and TIFF output, the sRGB encoding, and atomic writes that leave nothing on failure. */
#include "gptest.h"
#include "internal.h"

#include <png.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static gp_image *
gradient(gp_ctx *ctx, int32_t w, int32_t h)
{
    gp_image *img;
    GPT_OK(gp_image_create(ctx, w, h, &img));
    float *p = gp_image_pixels(img);
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++)
            for (int c = 0; c < 3; c++)
                p[((size_t)y * (size_t)w + (size_t)x) * 3 + (size_t)c] =
                    (float)(x + 1) / (float)w * (float)(c + 1) / 3.0f * (float)(y + 1);
    return img;
}

/* Reads a PNG back with libpng itself, as 16-bit samples. */
static uint16_t *
read_png(const char *path, png_uint_32 *w, png_uint_32 *h, int *bits)
{
    png_image image;
    memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    GPT_REQUIRE(png_image_begin_read_from_file(&image, path));
    *w = image.width;
    *h = image.height;
    *bits = (image.format & PNG_FORMAT_FLAG_LINEAR) ? 16 : 8;
    image.format = PNG_FORMAT_RGB;
    uint8_t *buf8 = malloc(PNG_IMAGE_SIZE(image));
    GPT_REQUIRE(png_image_finish_read(&image, NULL, buf8, 0, NULL));
    uint16_t *out = malloc(sizeof(uint16_t) * image.width * image.height * 3);
    for (size_t i = 0; i < (size_t)image.width * image.height * 3; i++)
        out[i] = (uint16_t)(buf8[i] * 257);
    free(buf8);
    return out;
}

GP_TEST(png_8bit)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 17, 5);
    const char *path = gpt_tmp("g.png");
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.exposure_stops = -1;
    GPT_OK(gp_image_write(ctx, img, path, &o));
    png_uint_32 w, h;
    int bits;
    uint16_t *px = read_png(path, &w, &h, &bits);
    GPT_CHECK(w == 17 && h == 5 && bits == 8);
    const float *src = gp_image_pixels_const(img);
    for (size_t i = 0; i < (size_t)w * h * 3; i++) {
        double want = gp_srgb_encode(src[i] * 0.5f) * 255.0;
        GPT_NEAR(px[i] / 257.0, want, 0.51);
    }
    free(px);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(png_16bit_has_srgb_chunk)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 8, 8);
    const char *path = gpt_tmp("g16.png");
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.bits = 16;
    GPT_OK(gp_image_write(ctx, img, path, &o));
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp);
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png)))
        gpt_abort();
    png_init_io(png, fp);
    png_read_info(png, info);
    int intent = -1;
    GPT_CHECK(png_get_sRGB(png, info, &intent) != 0);
    GPT_CHECK(png_get_bit_depth(png, info) == 16);
    png_set_swap(png);
    uint16_t row[8 * 3];
    png_read_row(png, (png_bytep)row, NULL);
    /* Pixel (0,0), green: (1/8) * (2/3) * 1 in linear light. */
    GPT_NEAR(row[1] / 65535.0, gp_srgb_encode(1.0f / 8 * 2.0f / 3), 1.0 / 65535);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(fp);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(tiff_roundtrip)
{
    gp_ctx *ctx = gpt_ctx();
    const int32_t w = 33, h = 7;
    for (int bits = 8; bits <= 16; bits += 8) {
        for (int spp = 3; spp <= 4; spp++) {
            for (int lzw = 0; lzw <= 1; lzw++) {
                size_t n = (size_t)w * (size_t)h * (size_t)spp;
                uint16_t *src16 = malloc(n * 2);
                uint8_t *src8 = malloc(n);
                for (size_t i = 0; i < n; i++) {
                    src16[i] = (uint16_t)(i * 2654435761u >> 16);
                    src8[i] = (uint8_t)(i * 31u);
                }
                const char *path = gpt_tmp("t.tif");
                gp__tiff_layout layout = {w, h, spp, bits, lzw};
                GPT_OK(gp__tiff_write(ctx, path, path, &layout,
                                      bits == 8 ? (void *)src8 : (void *)src16));
                gp__tiff_layout got;
                uint16_t *px;
                GPT_OK(gp__tiff_read(ctx, path, &got, &px));
                GPT_CHECK(got.width == w && got.height == h && got.samples == spp &&
                          got.bits == bits);
                size_t bad = 0;
                for (size_t i = 0; i < n; i++)
                    if (px[i] != (bits == 8 ? (uint16_t)(src8[i] * 257) : src16[i]))
                        bad++;
                GPT_CHECK_MSG(bad == 0, "%zu samples differ (bits %d spp %d lzw %d)", bad, bits,
                              spp, lzw);
                gp__free(ctx, px);
                free(src16);
                free(src8);
            }
        }
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST(tiff_read_rejects_non_tiff)
{
    gp_ctx *ctx = gpt_ctx();
    const char *path = gpt_tmp("not.tif");
    gpt_write_file(path, "hello, not a tiff", 17);
    gp__tiff_layout layout;
    uint16_t *px;
    gp_status st = gp__tiff_read(ctx, path, &layout, &px);
    GPT_CHECK(st == GP_ERR_BAD_INPUT);
    GPT_CHECK(px == NULL);
    GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), path) != NULL, "%s", gp_ctx_last_error(ctx));
    st = gp__tiff_read(ctx, gpt_tmp("missing.tif"), &layout, &px);
    GPT_CHECK(st == GP_ERR_IO || st == GP_ERR_BAD_INPUT);
    gpt_ctx_destroy(ctx);
}

GP_TEST(write_failure_leaves_nothing)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 4, 4);
    /* A directory that does not exist: nothing can be created. */
    gp_status st = gp_image_write(ctx, img, gpt_tmp("nodir/x.png"), NULL);
    GPT_CHECK(st == GP_ERR_IO);
    GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), "nodir/x.png") != NULL, "%s",
                  gp_ctx_last_error(ctx));
    /* An allocation failing half-way: the target keeps its old content, no temporary stays. */
    const char *path = gpt_tmp("keep.png");
    gpt_write_file(path, "old", 3);
    int before = gpt_dir_count(gpt_tmpdir());
    for (long n = 1; n <= 4; n++) {
        gpt_fail_allocation(n);
        st = gp_image_write(ctx, img, path, NULL);
        gpt_fail_allocation(0);
        if (st == GP_OK)
            break;
        GPT_CHECK(st == GP_ERR_NOMEM);
        struct stat sb;
        GPT_CHECK(stat(path, &sb) == 0 && sb.st_size == 3);
        GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == before);
    }
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(written_file_mode)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 2, 2);
    const char *path = gpt_tmp("mode.pfm");
    mode_t old = umask(022);
    GPT_OK(gp_image_write(ctx, img, path, NULL));
    struct stat sb;
    GPT_CHECK(stat(path, &sb) == 0 && (sb.st_mode & 0777) == 0644);
    /* A file that is replaced keeps its mode. */
    chmod(path, 0640);
    GPT_OK(gp_image_write(ctx, img, path, NULL));
    GPT_CHECK(stat(path, &sb) == 0 && (sb.st_mode & 0777) == 0640);
    umask(old);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(write_options_checked)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 2, 2);
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.bits = 12;
    GPT_CHECK(gp_image_write(ctx, img, gpt_tmp("a.png"), &o) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_image_write(ctx, img, gpt_tmp("a.xyz"), NULL) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "a.xyz") != NULL);
    o = (gp_write_options)GP_WRITE_OPTIONS_INIT;
    o.exposure_stops = NAN;
    GPT_CHECK(gp_image_write(ctx, img, gpt_tmp("a.png"), &o) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 0);
    GPT_CHECK(gp_format_from_path("x.EXR") == GP_FORMAT_OPENEXR);
    GPT_CHECK(gp_format_from_path("dir.png/x") == GP_FORMAT_UNKNOWN);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(png_8bit), GPT_CASE(png_16bit_has_srgb_chunk), GPT_CASE(tiff_roundtrip),
             GPT_CASE(tiff_read_rejects_non_tiff), GPT_CASE(write_failure_leaves_nothing),
             GPT_CASE(write_options_checked), GPT_CASE(written_file_mode))
