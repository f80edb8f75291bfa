/* SPDX-License-Identifier: MIT */
/*
 * Strip by strip (image_writer.c, the row writers of fmt_*.c, inkmap.c's writer and reader,
 * gp_render_frame_rows and the streamed `glossprint render --frame`): a file written in strips of
 * any heights is the file written whole, byte for byte; an uncommitted or failed writer leaves
 * nothing; a held one waits for the commit; a damaged ink map fails naming the file.
 */
#include "gptest.h"
#include "internal.h"
#include "formats/tiff_open.h"
#include "formats/fmt_tiff.h"
#include "image/image.h"

#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* Strip heights for the writers and readers: odd, one row, and more than a chunk. */
static const int32_t heights[] = {3, 1, 17, 5, 16, 2, 33};
#define NHEIGHTS ((int)(sizeof heights / sizeof heights[0]))

/* An image with every kind of value a writer meets: smooth ramps, flat runs (RGBE's run-length
 * code), values above 1 (clipped by PNG and TIFF), zero and tiny values. */
static gp_image *
test_image(gp_ctx *ctx, int32_t w, int32_t h)
{
    gp_image *img;
    GPT_OK(gp_image_create(ctx, w, h, &img));
    float *p = gp_image_pixels(img);
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++) {
            float *q = p + ((size_t)y * (size_t)w + (size_t)x) * 3;
            bool flat = x > w / 2 && y % 3 == 0;
            q[0] = flat ? 0.25f : (float)x / (float)w * 3.0f;
            q[1] = flat ? 0.25f : (float)((x * 7 + y * 13) % 97) / 50.0f;
            q[2] = (x + y) % 11 == 0 ? 0.0f : 1e-4f * (float)(y + 1);
        }
    return img;
}

static uint8_t *
slurp(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp != NULL);
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    uint8_t *d = malloc(n > 0 ? (size_t)n : 1);
    GPT_REQUIRE(d && fread(d, 1, (size_t)n, fp) == (size_t)n);
    fclose(fp);
    *size = (size_t)n;
    return d;
}

/* Writes `img` through a writer in strips of the heights above, starting at heights[first]. */
static void
write_in_strips(gp_ctx *ctx, const gp_image *img, const char *path, const gp_write_options *o,
                int first)
{
    const int32_t w = gp_image_width(img), h = gp_image_height(img);
    gp_image_writer *wr;
    GPT_OK(gp_image_writer_open(ctx, path, w, h, o, &wr));
    const float *p = gp_image_pixels_const(img);
    for (int32_t y = 0, k = first; y < h; k++) {
        int32_t n = heights[k % NHEIGHTS];
        n = n > h - y ? h - y : n;
        GPT_OK(gp_image_writer_write(wr, n, p + (size_t)y * (size_t)w * 3));
        y += n;
    }
    GPT_OK(gp_image_writer_close(wr, 1));
}

/* Every format and option: whole (gp_image_write) and in strips give the same file. */
static void
check_format(const char *name, gp_format format, int bits, int half, const float *chroma,
             double stops)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = test_image(ctx, 203, 77);
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.format = format;
    o.bits = bits;
    o.exr_half = half;
    o.exr_chromaticities = chroma;
    o.exposure_stops = stops;
    char whole[64], strips[64];
    snprintf(whole, sizeof whole, "whole-%s", name);
    snprintf(strips, sizeof strips, "strips-%s", name);
    int before = gpt_dir_count(gpt_tmpdir());
    const char *pw = gpt_tmp(whole);
    GPT_OK(gp_image_write(ctx, img, pw, &o));
    for (int first = 0; first < 3; first++) {
        const char *ps = gpt_tmp(strips);
        write_in_strips(ctx, img, ps, &o, first);
        GPT_CHECK_MSG(gpt_same_file(pw, ps), "%s, strips from height %d", name,
                      (int)heights[first]);
    }
    /* nothing but the two files: no temporary stayed */
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == before + 2);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(tiff_strips_equal_whole)
{
    check_format("a.tif", GP_FORMAT_TIFF, 8, 0, NULL, 0);
    check_format("b.tif", GP_FORMAT_TIFF, 16, 0, NULL, -0.5);
}

GP_TEST(png_strips_equal_whole)
{
    check_format("a.png", GP_FORMAT_PNG, 8, 0, NULL, 0);
    check_format("b.png", GP_FORMAT_PNG, 16, 0, NULL, 1.0);
}

GP_TEST(exr_strips_equal_whole)
{
    static const float xyz[8] = {1, 0, 0, 1, 0, 0, 1.0f / 3, 1.0f / 3};
    check_format("a.exr", GP_FORMAT_OPENEXR, 0, 0, NULL, 0);
    check_format("b.exr", GP_FORMAT_OPENEXR, 0, 1, NULL, 2.0);
    check_format("c.exr", GP_FORMAT_OPENEXR, 0, 0, xyz, 0);
}

GP_TEST(rgbe_strips_equal_whole)
{
    check_format("a.hdr", GP_FORMAT_RGBE, 0, 0, NULL, 0);
    check_format("b.hdr", GP_FORMAT_RGBE, 0, 0, NULL, 3.0);
}

GP_TEST(pfm_strips_equal_whole)
{
    check_format("a.pfm", GP_FORMAT_PFM, 0, 0, NULL, 0);
    check_format("b.pfm", GP_FORMAT_PFM, 0, 0, NULL, -1.0);
}

/* The linear formats read back as written (PFM and float OpenEXR exactly). */
GP_TEST(strips_read_back)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = test_image(ctx, 64, 41);
    const char *names[2] = {"back.pfm", "back.exr"};
    for (int i = 0; i < 2; i++) {
        const char *p = gpt_tmp(names[i]);
        write_in_strips(ctx, img, p, NULL, i);
        gp_image *back;
        GPT_OK(gp_image_read(ctx, p, &back));
        GPT_CHECK(gp_image_width(back) == 64 && gp_image_height(back) == 41);
        GPT_CHECK_MSG(memcmp(gp_image_pixels_const(back), gp_image_pixels_const(img),
                             64 * 41 * 3 * sizeof(float)) == 0,
                      "%s", names[i]);
        gp_image_destroy(back);
    }
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

static gp_inkmap *
test_inkmap(gp_ctx *ctx, int32_t w, int32_t h)
{
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, w, h, &m));
    uint8_t *d = gp_inkmap_data(m);
    for (size_t i = 0; i < (size_t)w * (size_t)h * 4; i++)
        d[i] = (uint8_t)((i * 37) % 251 + (i / 4 % 9 == 0 ? 3 : 0));
    return m;
}

/* Ink maps: written whole and in strips, the same file; read in strips, in and out of order,
 * the same inks as gp_inkmap_read. */
GP_TEST(inkmap_strips_equal_whole)
{
    gp_ctx *ctx = gpt_ctx();
    /* wide enough for several rows a strip in the file and more than one strip */
    const int32_t w = 300, h = 97;
    gp_inkmap *m = test_inkmap(ctx, w, h);
    const char *pw = gpt_tmp("whole.tif"), *ps = gpt_tmp("strips.tif");
    GPT_OK(gp_inkmap_write(ctx, m, pw));
    gp_inkmap_writer *wr;
    GPT_OK(gp_inkmap_writer_open(ctx, ps, w, h, &wr));
    const uint8_t *d = gp_inkmap_data_const(m);
    for (int32_t y = 0, k = 0; y < h; k++) {
        int32_t n = heights[k % NHEIGHTS] > h - y ? h - y : heights[k % NHEIGHTS];
        GPT_OK(gp_inkmap_writer_write(wr, n, d + (size_t)y * (size_t)w * 4));
        y += n;
    }
    GPT_OK(gp_inkmap_writer_close(wr, 1));
    GPT_CHECK(gpt_same_file(pw, ps));
    gp_inkmap_reader *r;
    GPT_OK(gp_inkmap_reader_open(ctx, ps, &r));
    GPT_CHECK(gp_inkmap_reader_width(r) == w && gp_inkmap_reader_height(r) == h);
    uint8_t *got = calloc((size_t)w * (size_t)h, 4);
    GPT_REQUIRE(got);
    for (int32_t y = 0, k = 2; y < h; k++) {
        int32_t n = heights[k % NHEIGHTS] > h - y ? h - y : heights[k % NHEIGHTS];
        GPT_OK(gp_inkmap_reader_read(r, y, n, got + (size_t)y * (size_t)w * 4));
        y += n;
    }
    GPT_CHECK(memcmp(got, d, (size_t)w * (size_t)h * 4) == 0);
    /* going back re-reads the strip */
    uint8_t back[300 * 4 * 2];
    GPT_OK(gp_inkmap_reader_read(r, 5, 2, back));
    GPT_CHECK(memcmp(back, d + (size_t)5 * (size_t)w * 4, sizeof back) == 0);
    /* rows outside the map */
    GPT_CHECK(gp_inkmap_reader_read(r, h - 1, 2, back) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_inkmap_reader_read(r, -1, 1, back) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "strips.tif") != NULL);
    gp_inkmap_reader_close(r);
    gp_inkmap *whole;
    GPT_OK(gp_inkmap_read(ctx, ps, &whole));
    GPT_CHECK(memcmp(gp_inkmap_data_const(whole), d, (size_t)w * (size_t)h * 4) == 0);
    gp_inkmap_destroy(whole);
    free(got);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

/* 16-bit and 3-sample files read through the reader as gp_inkmap_read reads them. */
GP_TEST(inkmap_reader_deep_and_rgb)
{
    gp_ctx *ctx = gpt_ctx();
    uint16_t deep[7 * 5 * 4];
    for (int i = 0; i < 7 * 5 * 4; i++)
        deep[i] = (uint16_t)(i * 467 + 11);
    uint8_t rgb[7 * 5 * 3];
    for (int i = 0; i < 7 * 5 * 3; i++)
        rgb[i] = (uint8_t)(i * 5);
    const char *p16 = gpt_tmp("deep.tif"), *p3 = gpt_tmp("rgb.tif");
    gp__tiff_layout l16 = {7, 5, 4, 16, 0}, l3 = {7, 5, 3, 8, 0};
    GPT_OK(gp__tiff_write(ctx, p16, p16, &l16, deep));
    GPT_OK(gp__tiff_write(ctx, p3, p3, &l3, rgb));
    const char *paths[2] = {p16, p3};
    for (int f = 0; f < 2; f++) {
        gp_inkmap *m;
        GPT_OK(gp_inkmap_read(ctx, paths[f], &m));
        gp_inkmap_reader *r;
        GPT_OK(gp_inkmap_reader_open(ctx, paths[f], &r));
        uint8_t got[7 * 5 * 4];
        GPT_OK(gp_inkmap_reader_read(r, 0, 2, got));
        GPT_OK(gp_inkmap_reader_read(r, 2, 3, got + 2 * 7 * 4));
        GPT_CHECK(memcmp(got, gp_inkmap_data_const(m), sizeof got) == 0);
        gp_inkmap_reader_close(r);
        gp_inkmap_destroy(m);
    }
    /* the values themselves: 16 bits rounded, no white in an RGB file */
    gp_inkmap *m;
    GPT_OK(gp_inkmap_read(ctx, p16, &m));
    GPT_CHECK(gp_inkmap_data_const(m)[9] == (uint8_t)((deep[9] + 128) / 257));
    gp_inkmap_destroy(m);
    GPT_OK(gp_inkmap_read(ctx, p3, &m));
    GPT_CHECK(gp_inkmap_data_const(m)[4] == rgb[3] && gp_inkmap_data_const(m)[7] == 0);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

static off_t
file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? sb.st_size : -1;
}

/* A writer closed without commit, with rows missing or after a failed write leaves no file and
 * the target as it was, in every format. */
GP_TEST(uncommitted_writer_leaves_nothing)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = test_image(ctx, 40, 30);
    const char *names[] = {"t.tif", "t.png", "t.exr", "t.hdr", "t.pfm"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        const char *p = gpt_tmp(names[i]);
        gpt_write_file(p, "old", 3);
        int before = gpt_dir_count(gpt_tmpdir());
        gp_image_writer *wr;
        /* closed without commit after some rows */
        GPT_OK(gp_image_writer_open(ctx, p, 40, 30, NULL, &wr));
        GPT_OK(gp_image_writer_write(wr, 7, gp_image_pixels_const(img)));
        GPT_CHECK(gp_image_writer_close(wr, 0) == GP_OK);
        GPT_CHECK(file_size(p) == 3 && gpt_dir_count(gpt_tmpdir()) == before);
        /* a commit with rows missing is refused */
        GPT_OK(gp_image_writer_open(ctx, p, 40, 30, NULL, &wr));
        GPT_OK(gp_image_writer_write(wr, 29, gp_image_pixels_const(img)));
        GPT_CHECK(gp_image_writer_close(wr, 1) == GP_ERR_INVALID_ARG);
        GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), "29 of 30 rows") != NULL &&
                          strstr(gp_ctx_last_error(ctx), names[i]) != NULL,
                      "%s", gp_ctx_last_error(ctx));
        GPT_CHECK(file_size(p) == 3 && gpt_dir_count(gpt_tmpdir()) == before);
        /* too many rows: refused, nothing written, the writer goes on */
        GPT_OK(gp_image_writer_open(ctx, p, 40, 30, NULL, &wr));
        GPT_OK(gp_image_writer_write(wr, 20, gp_image_pixels_const(img)));
        GPT_CHECK(gp_image_writer_write(wr, 11, gp_image_pixels_const(img)) == GP_ERR_INVALID_ARG);
        GPT_OK(gp_image_writer_write(wr, 10, gp_image_pixels_const(img) + 20 * 40 * 3));
        GPT_OK(gp_image_writer_close(wr, 1));
        GPT_CHECK(file_size(p) > 3 && gpt_dir_count(gpt_tmpdir()) == before);
    }
    /* the ink map writer likewise */
    gp_inkmap *m = test_inkmap(ctx, 40, 30);
    const char *p = gpt_tmp("inks.tif");
    gpt_write_file(p, "old", 3);
    int before = gpt_dir_count(gpt_tmpdir());
    gp_inkmap_writer *iw;
    GPT_OK(gp_inkmap_writer_open(ctx, p, 40, 30, &iw));
    GPT_OK(gp_inkmap_writer_write(iw, 9, gp_inkmap_data_const(m)));
    GPT_CHECK(gp_inkmap_writer_close(iw, 0) == GP_OK);
    GPT_CHECK(file_size(p) == 3 && gpt_dir_count(gpt_tmpdir()) == before);
    GPT_OK(gp_inkmap_writer_open(ctx, p, 40, 30, &iw));
    GPT_OK(gp_inkmap_writer_write(iw, 9, gp_inkmap_data_const(m)));
    GPT_CHECK(gp_inkmap_writer_close(iw, 1) == GP_ERR_INVALID_ARG);
    GPT_CHECK(file_size(p) == 3 && gpt_dir_count(gpt_tmpdir()) == before);
    /* an ink map named as another format is refused before anything is made */
    GPT_CHECK(gp_inkmap_writer_open(ctx, gpt_tmp("inks.png"), 4, 4, &iw) == GP_ERR_INVALID_ARG);
    GPT_CHECK(iw == NULL);
    GPT_CHECK(gp_image_writer_close(NULL, 0) == GP_OK);
    GPT_CHECK(gp_inkmap_writer_close(NULL, 1) == GP_ERR_INVALID_ARG);
    gp_inkmap_destroy(m);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* A failing disk: the write fails, every write after it too, and close leaves nothing. */
GP_TEST(failed_write_leaves_nothing)
{
    const char *disk = gpt_small_disk(64);
    if (!disk)
        gpt_skip("no small disk to fill");
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = test_image(ctx, 512, 16);
    char p[512];
    snprintf(p, sizeof p, "%s/big.pfm", disk);
    gp_image_writer *wr;
    GPT_OK(gp_image_writer_open(ctx, p, 512, 16 * 8, NULL, &wr));
    gp_status st = GP_OK;
    for (int k = 0; k < 8 && st == GP_OK; k++)
        st = gp_image_writer_write(wr, 16, gp_image_pixels_const(img));
    if (st == GP_OK) /* stdio may keep the last bytes until the file is closed */
        st = gp_image_writer_close(wr, 1);
    else {
        GPT_CHECK(gp_image_writer_write(wr, 1, gp_image_pixels_const(img)) == st);
        GPT_CHECK(gp_image_writer_close(wr, 1) == st);
    }
    GPT_CHECK(st == GP_ERR_IO);
    GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), "big.pfm") != NULL, "%s", gp_ctx_last_error(ctx));
    GPT_CHECK(gpt_dir_count(disk) == 0);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* While the context holds outputs, a committed writer's file waits for gp_ctx_commit_outputs
 * (or goes with gp_ctx_discard_outputs). */
GP_TEST(held_writer_waits_for_commit)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = test_image(ctx, 33, 21);
    gp_inkmap *m = test_inkmap(ctx, 33, 21);
    const char *ref = gpt_tmp("ref.png"), *ref_inks = gpt_tmp("ref.tif");
    GPT_OK(gp_image_write(ctx, img, ref, NULL));
    GPT_OK(gp_inkmap_write(ctx, m, ref_inks));
    for (int commit = 1; commit >= 0; commit--) {
        const char *p = gpt_tmp("held.png"), *pi = gpt_tmp("held.tif");
        gp_ctx_hold_outputs(ctx);
        write_in_strips(ctx, img, p, NULL, 1);
        gp_inkmap_writer *iw;
        GPT_OK(gp_inkmap_writer_open(ctx, pi, 33, 21, &iw));
        GPT_OK(gp_inkmap_writer_write(iw, 10, gp_inkmap_data_const(m)));
        GPT_OK(gp_inkmap_writer_write(iw, 11, gp_inkmap_data_const(m) + 10 * 33 * 4));
        GPT_OK(gp_inkmap_writer_close(iw, 1));
        GPT_CHECK(!gpt_file_exists(p) && !gpt_file_exists(pi));
        /* two temporaries wait beside the targets */
        GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 2);
        if (commit) {
            GPT_OK(gp_ctx_commit_outputs(ctx));
            GPT_CHECK(gpt_same_file(ref, p) && gpt_same_file(ref_inks, pi));
            unlink(p);
            unlink(pi);
        } else {
            gp_ctx_discard_outputs(ctx);
            GPT_CHECK(!gpt_file_exists(p) && !gpt_file_exists(pi));
        }
        GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
    }
    /* two writers of one path side by side: the second is refused when it commits */
    gp_ctx_hold_outputs(ctx);
    const char *twice = gpt_tmp("twice.pfm");
    gp_image_writer *a, *b;
    GPT_OK(gp_image_writer_open(ctx, twice, 33, 21, NULL, &a));
    GPT_OK(gp_image_writer_open(ctx, twice, 33, 21, NULL, &b));
    GPT_OK(gp_image_writer_write(a, 21, gp_image_pixels_const(img)));
    GPT_OK(gp_image_writer_write(b, 21, gp_image_pixels_const(img)));
    GPT_OK(gp_image_writer_close(a, 1));
    GPT_CHECK(gp_image_writer_close(b, 1) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "written twice") != NULL);
    gp_ctx_discard_outputs(ctx);
    GPT_CHECK(!gpt_file_exists(twice) && gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
    gp_inkmap_destroy(m);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* A truncated ink map fails at open, naming the file: ours (the directory at the end is cut off)
 * and one whose directory comes first (a strip runs past the end). */
GP_TEST(truncated_inkmap_fails)
{
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = test_inkmap(ctx, 300, 60);
    const char *p = gpt_tmp("cut.tif");
    GPT_OK(gp_inkmap_write(ctx, m, p));
    GPT_REQUIRE(truncate(p, file_size(p) / 2) == 0);
    gp_inkmap_reader *r = (gp_inkmap_reader *)1;
    gp_status st = gp_inkmap_reader_open(ctx, p, &r);
    GPT_CHECK(st == GP_ERR_BAD_INPUT);
    GPT_CHECK(r == NULL);
    GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), "cut.tif: truncated: the TIFF directory") != NULL,
                  "%s", gp_ctx_last_error(ctx));
    GPT_CHECK(strchr(gp_ctx_last_error(ctx), '\n') == NULL);
    /* An uncompressed 2 x 2 map, 4 samples, with its directory right after the header and its
     * 16 bytes of strip after that: cut 5 bytes short. */
    static gpt_buf b;
    b.len = 0;
    const uint16_t n_entries = 9;
    const uint32_t strip_at = 8 + 2 + 9 * 12 + 4 + 8;
    gpt_put(&b, "II*\0", 4);
    uint32_t ifd = 8;
    gpt_put(&b, &ifd, 4);
    gpt_put(&b, &n_entries, 2);
    struct {
        uint16_t tag, type;
        uint32_t count, value;
    } entries[9] = {{256, 3, 1, 2}, {257, 3, 1, 2}, {258, 3, 4, strip_at - 8},
                    {259, 3, 1, 1}, {262, 3, 1, 2}, {273, 4, 1, strip_at},
                    {277, 3, 1, 4}, {278, 3, 1, 2}, {279, 4, 1, 16}};
    for (int i = 0; i < 9; i++) {
        gpt_put(&b, &entries[i].tag, 2);
        gpt_put(&b, &entries[i].type, 2);
        gpt_put(&b, &entries[i].count, 4);
        gpt_put(&b, &entries[i].value, 4);
    }
    uint32_t next = 0;
    gpt_put(&b, &next, 4);
    const uint16_t bps[4] = {8, 8, 8, 8};
    gpt_put(&b, bps, 8);
    GPT_REQUIRE(b.len == strip_at);
    uint8_t px[16];
    for (int i = 0; i < 16; i++)
        px[i] = (uint8_t)(i * 16);
    gpt_put(&b, px, 16);
    const char *whole = gpt_tmp("front.tif"), *cut = gpt_tmp("front-cut.tif");
    gpt_write_file(whole, b.data, b.len);
    gpt_write_file(cut, b.data, b.len - 5);
    GPT_OK(gp_inkmap_reader_open(ctx, whole, &r));
    uint8_t got[16];
    GPT_OK(gp_inkmap_reader_read(r, 0, 2, got));
    GPT_CHECK(memcmp(got, px, 16) == 0);
    gp_inkmap_reader_close(r);
    GPT_CHECK(gp_inkmap_reader_open(ctx, cut, &r) == GP_ERR_BAD_INPUT);
    GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), "front-cut.tif: truncated") != NULL, "%s",
                  gp_ctx_last_error(ctx));
    /* gp_inkmap_read says the same */
    gp_inkmap *back;
    GPT_CHECK(gp_inkmap_read(ctx, cut, &back) == GP_ERR_BAD_INPUT);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "front-cut.tif: truncated") != NULL);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

/* A strip that does not decode fails when its rows are read, naming the file and the row. */
GP_TEST(damaged_strip_fails_on_read)
{
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = test_inkmap(ctx, 300, 200);
    const char *p = gpt_tmp("bad.tif");
    GPT_OK(gp_inkmap_write(ctx, m, p));
    gp__tiff_messages msg;
    TIFF *tif = gp__tiff_open(&msg, p, "r");
    GPT_REQUIRE(tif != NULL);
    GPT_REQUIRE(TIFFNumberOfStrips(tif) > 2);
    uint64_t at = TIFFGetStrileOffset(tif, 1);
    uint32_t rows_per_strip = 0;
    TIFFGetField(tif, TIFFTAG_ROWSPERSTRIP, &rows_per_strip);
    TIFFClose(tif);
    /* a zlib stream must open with a valid header: 0xff 0xff is none */
    FILE *fp = fopen(p, "r+b");
    GPT_REQUIRE(fp && fseek(fp, (long)at, SEEK_SET) == 0 && fwrite("\xff\xff", 1, 2, fp) == 2);
    fclose(fp);
    gp_inkmap_reader *r;
    GPT_OK(gp_inkmap_reader_open(ctx, p, &r));
    uint8_t *rows = malloc((size_t)300 * 4 * 200);
    GPT_REQUIRE(rows);
    GPT_OK(gp_inkmap_reader_read(r, 0, (int32_t)rows_per_strip, rows));
    GPT_CHECK(gp_inkmap_reader_read(r, (int32_t)rows_per_strip, 1, rows) == GP_ERR_BAD_INPUT);
    /* the strips after it still read */
    GPT_OK(gp_inkmap_reader_read(r, 2 * (int32_t)rows_per_strip, 3, rows));
    GPT_CHECK(memcmp(rows, gp_inkmap_data_const(m) + (size_t)2 * rows_per_strip * 300 * 4,
                     3 * 300 * 4) == 0);
    char want[64];
    snprintf(want, sizeof want, "bad.tif: TIFF: cannot read row %u", rows_per_strip);
    GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), want) != NULL, "%s", gp_ctx_last_error(ctx));
    gp_inkmap_reader_close(r);
    free(rows);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

/* Allocation failures anywhere in a writer or a reader: the error, no leak, no file left. */
GP_TEST(allocation_failures)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = test_image(ctx, 20, 40);
    gp_inkmap *m = test_inkmap(ctx, 20, 40);
    const char *inks = gpt_tmp("src.tif");
    GPT_OK(gp_inkmap_write(ctx, m, inks));
    const char *names[] = {"f.tif", "f.png", "f.exr", "f.hdr", "f.pfm", "f-inks.tif"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        const char *p = gpt_tmp(names[i]);
        bool done = false;
        for (long n = 1; n < 40 && !done; n++) {
            gpt_fail_allocation(n);
            gp_status st;
            if (i == 5) {
                gp_inkmap_writer *w;
                st = gp_inkmap_writer_open(ctx, p, 20, 40, &w);
                if (st == GP_OK)
                    st = gp_inkmap_writer_write(w, 40, gp_inkmap_data_const(m));
                gp_status c = gp_inkmap_writer_close(w, st == GP_OK);
                st = st == GP_OK ? c : st;
            } else {
                gp_image_writer *w = NULL;
                st = gp_image_writer_open(ctx, p, 20, 40, NULL, &w);
                if (st == GP_OK)
                    st = gp_image_writer_write(w, 40, gp_image_pixels_const(img));
                gp_status c = gp_image_writer_close(w, st == GP_OK);
                st = st == GP_OK ? c : st;
            }
            gpt_fail_allocation(0);
            done = st == GP_OK;
            if (!done) {
                GPT_CHECK_MSG(st == GP_ERR_NOMEM, "%s, allocation %ld: %s", names[i], n,
                              gp_status_name(st));
                GPT_CHECK(!gpt_file_exists(p));
                GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
            }
        }
        GPT_CHECK_MSG(done, "%s", names[i]);
    }
    bool done = false;
    for (long n = 1; n < 40 && !done; n++) {
        gpt_fail_allocation(n);
        gp_inkmap_reader *r;
        gp_status st = gp_inkmap_reader_open(ctx, inks, &r);
        uint8_t row[20 * 4];
        if (st == GP_OK)
            st = gp_inkmap_reader_read(r, 39, 1, row);
        gp_inkmap_reader_close(r);
        gpt_fail_allocation(0);
        done = st == GP_OK;
        GPT_CHECK_MSG(done || st == GP_ERR_NOMEM, "allocation %ld: %s: %s", n, gp_status_name(st),
                      gpt_last_message());
    }
    GPT_CHECK(done);
    gp_inkmap_destroy(m);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* gp_render_frame_rows over strips gives gp_render_frame's pixels exactly. */
GP_TEST(render_rows_equal_render_frame)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    GPT_OK(gp_gamut_virtual(ctx, NULL, 6, &g));
    gp_viewing_config vc = GP_VIEWING_INIT;
    gp_viewing *v;
    GPT_OK(gp_viewing_create(ctx, &vc, &v));
    gp_appearance *ap;
    GPT_OK(gp_appearance_compute(ctx, g, v, &ap));
    const int32_t w = 61, h = 29;
    gp_inkmap *m = test_inkmap(ctx, w, h);
    float *rgb = malloc((size_t)w * (size_t)h * 3 * sizeof(float));
    GPT_REQUIRE(rgb);
    const int frames[3] = {0, 7, gp_appearance_frames(ap) - 1};
    for (int f = 0; f < 3; f++) {
        gp_image *ref;
        GPT_OK(gp_render_frame(ctx, g, ap, m, frames[f], 0.8, &ref));
        for (int32_t y = 0, k = f; y < h; k++) {
            int32_t n = heights[k % NHEIGHTS] > h - y ? h - y : heights[k % NHEIGHTS];
            GPT_OK(gp_render_frame_rows(ctx, g, ap, w, n,
                                        gp_inkmap_data_const(m) + (size_t)y * (size_t)w * 4,
                                        frames[f], 0.8, rgb + (size_t)y * (size_t)w * 3));
            y += n;
        }
        GPT_CHECK(memcmp(rgb, gp_image_pixels_const(ref), (size_t)w * (size_t)h * 12) == 0);
        gp_image_destroy(ref);
    }
    const uint8_t *d = gp_inkmap_data_const(m);
    GPT_CHECK(gp_render_frame_rows(ctx, g, ap, w, 1, d, gp_appearance_frames(ap), 1.0, rgb) ==
              GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_render_frame_rows(ctx, g, ap, w, 1, d, 0, -1.0, rgb) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_render_frame_rows(ctx, g, ap, 0, 1, d, 0, 1.0, rgb) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_render_frame_rows(ctx, g, ap, w, 1, NULL, 0, 1.0, rgb) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_render_frame_rows(ctx, g, ap, w, 1, d, 0, 1.0, NULL) == GP_ERR_INVALID_ARG);
    free(rgb);
    gp_inkmap_destroy(m);
    gp_appearance_destroy(ap);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

/* `glossprint render INKS --frame N` streams: its files are those of gp_render_frame and
 * gp_image_write, byte for byte, for every format; so is --half-angle's. */
GP_TEST(cli_render_frame_streams)
{
    gp_ctx *ctx = gpt_ctx();
    /* wide enough that a strip is a few rows, tall enough for many strips */
    const int32_t w = 1500, h = 2100;
    gp_inkmap *m = test_inkmap(ctx, w, h);
    char inks[1024]; /* gpt_tmp's buffers are reused */
    snprintf(inks, sizeof inks, "%s", gpt_tmp("inks.tif"));
    GPT_OK(gp_inkmap_write(ctx, m, inks));
    /* what render uses without a report: the virtual press of 16 levels, the default viewing */
    gp_gamut *g;
    GPT_OK(gp_gamut_virtual(ctx, NULL, 16, &g));
    gp_viewing_config vc = GP_VIEWING_INIT;
    gp_viewing *v;
    GPT_OK(gp_viewing_create(ctx, &vc, &v));
    gp_appearance *ap;
    GPT_OK(gp_appearance_compute(ctx, g, v, &ap));
    gp_image *ref;
    GPT_OK(gp_render_frame(ctx, g, ap, m, 4, 1.0, &ref));
    const char *exts[] = {"png", "tif", "exr", "hdr", "pfm"};
    char args[2048];
    int len = snprintf(args, sizeof args, "render '%s' --frame 4 --quiet", inks);
    for (int i = 0; i < 5; i++) {
        char name[32];
        snprintf(name, sizeof name, "cli.%s", exts[i]);
        len += snprintf(args + len, sizeof args - (size_t)len, " -o '%s'", gpt_tmp(name));
    }
    GPT_CHECK_MSG(gpt_cli(args) == 0, "%s", gpt_cli_stderr());
    for (int i = 0; i < 5; i++) {
        char name[32], lib[32];
        snprintf(name, sizeof name, "cli.%s", exts[i]);
        snprintf(lib, sizeof lib, "lib.%s", exts[i]);
        const char *pl = gpt_tmp(lib);
        GPT_OK(gp_image_write(ctx, ref, pl, NULL));
        GPT_CHECK_MSG(gpt_same_file(gpt_tmp(name), pl), "%s", exts[i]);
    }
    /* the PFM read back is the render itself, pixel for pixel */
    gp_image *back;
    GPT_OK(gp_image_read(ctx, gpt_tmp("cli.pfm"), &back));
    GPT_CHECK(memcmp(gp_image_pixels_const(back), gp_image_pixels_const(ref),
                     (size_t)w * (size_t)h * 12) == 0);
    gp_image_destroy(back);
    /* one half angle, on the print's scale */
    gp_viewing_config one = vc;
    one.frames = 1;
    one.half_angle_min_deg = one.half_angle_max_deg = 4.5;
    gp_viewing *v1;
    GPT_OK(gp_viewing_create(ctx, &one, &v1));
    gp_appearance *ap1;
    GPT_OK(gp_appearance_compute(ctx, g, v1, &ap1));
    gp_image *half;
    GPT_OK(gp_render_frame(ctx, g, ap1, m, 0, gp_render_gain(ap1, 0, ap, one.normalize), &half));
    GPT_OK(gp_image_write(ctx, half, gpt_tmp("lib-half.pfm"), NULL));
    snprintf(args, sizeof args, "render '%s' --half-angle 4.5 -o '%s'", inks,
             gpt_tmp("cli-half.pfm"));
    GPT_CHECK_MSG(gpt_cli(args) == 0, "%s", gpt_cli_stderr());
    GPT_CHECK(gpt_same_file(gpt_tmp("cli-half.pfm"), gpt_tmp("lib-half.pfm")));
    /* a damaged ink map: exit 2, one line naming it, no output */
    char cut[1024];
    snprintf(cut, sizeof cut, "%s", gpt_tmp("cut.tif"));
    size_t n;
    uint8_t *bytes = slurp(inks, &n);
    gpt_write_file(cut, bytes, n / 3);
    free(bytes);
    snprintf(args, sizeof args, "render '%s' --frame 4 -o '%s'", cut, gpt_tmp("none.png"));
    GPT_CHECK(gpt_cli(args) == 2);
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "cut.tif") != NULL, "%s", gpt_cli_stderr());
    GPT_CHECK(!gpt_file_exists(gpt_tmp("none.png")));
    gp_image_destroy(half);
    gp_appearance_destroy(ap1);
    gp_viewing_destroy(v1);
    gp_image_destroy(ref);
    gp_appearance_destroy(ap);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

/* A stream's header alone does not allocate the image it declares. A pipe
 * says PF 30000 x 30000 (10.8 GB of floats) and sends 1 MiB: under a 64 MiB allocation cap the
 * read takes what came and finds it short (bad input), where it used to ask for it all. */
GP_TEST(stream_header_allocates_only_what_arrives)
{
    int fds[2];
    GPT_REQUIRE(pipe(fds) == 0);
    fflush(NULL);
    pid_t pid = fork();
    GPT_REQUIRE(pid >= 0);
    if (pid == 0) {
        close(fds[0]);
        static const char header[] = "PF\n30000 30000\n-1\n";
        static char zeros[65536];
        bool ok = write(fds[1], header, sizeof header - 1) == (ssize_t)(sizeof header - 1);
        for (int i = 0; ok && i < 16; i++)
            ok = write(fds[1], zeros, sizeof zeros) == (ssize_t)sizeof zeros;
        _exit(ok ? 0 : 1);
    }
    close(fds[1]);
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.max_alloc_bytes = (uint64_t)64 << 20;
    gp_ctx *ctx = gpt_ctx_from(&config);
    char path[64];
    snprintf(path, sizeof path, "/dev/fd/%d", fds[0]);
    gp_image *img = NULL;
    gp_status st = gp_image_read(ctx, path, &img);
    GPT_CHECK_MSG(st == GP_ERR_BAD_INPUT, "%s: %s", gp_status_name(st), gpt_last_message());
    GPT_CHECK(img == NULL);
    close(fds[0]);
    int status = 0;
    GPT_REQUIRE(waitpid(pid, &status, 0) == pid);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* A stream's header meets the context's image limits (width, height,
 * pixels) before any pixel is read, as a regular file's does. A pipe declares 20000 x 20000
 * (within the default limits, 4.8 GB of floats) and goes on sending zeros; under a limit of
 * 10^6 pixels the read stops at the header with the limit's message and the writer is told
 * (EPIPE) after a few MiB at most, where the read used to take the stream up to the
 * allocation cap. */
GP_TEST(stream_header_meets_the_image_limits)
{
    static const char *const headers[] = {
        "PF\n20000 20000\n-1\n", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 20000 +X 20000\n"};
    for (int k = 0; k < 2; k++) {
        int fds[2];
        GPT_REQUIRE(pipe(fds) == 0);
        fflush(NULL);
        pid_t pid = fork();
        GPT_REQUIRE(pid >= 0);
        if (pid == 0) {
            signal(SIGPIPE, SIG_IGN);
            close(fds[0]);
            static char zeros[65536];
            size_t n = strlen(headers[k]);
            bool ok = write(fds[1], headers[k], n) == (ssize_t)n;
            long sent = 0;
            while (ok && sent < 4096) /* 256 MiB at most */
                ok = write(fds[1], zeros, sizeof zeros) == (ssize_t)sizeof zeros && ++sent;
            _exit(sent < 64 ? 0 : 1); /* stopped within 4 MiB */
        }
        close(fds[1]);
        gp_ctx_config config = GP_CTX_CONFIG_INIT;
        config.max_alloc_bytes = (uint64_t)64 << 20;
        config.max_pixels = 1000000;
        gp_ctx *ctx = gpt_ctx_from(&config);
        char path[64];
        snprintf(path, sizeof path, "/dev/fd/%d", fds[0]);
        gp_image *img = NULL;
        gp_status st = gp_image_read(ctx, path, &img);
        GPT_CHECK_MSG(st == GP_ERR_LIMIT, "%s: %s", gp_status_name(st), gpt_last_message());
        GPT_CHECK_MSG(strstr(gpt_last_message(), "20000x20000 is 400000000 pixels, more than the "
                                                 "limit of 1000000") != NULL,
                      "%s", gpt_last_message());
        GPT_CHECK(img == NULL);
        close(fds[0]);
        int status = 0;
        GPT_REQUIRE(waitpid(pid, &status, 0) == pid);
        GPT_CHECK_MSG(WIFEXITED(status) && WEXITSTATUS(status) == 0,
                      "header %d: the writer sent more than 4 MiB", k);
        gpt_ctx_destroy(ctx);
    }
}

GP_TEST_MAIN(GPT_CASE(stream_header_allocates_only_what_arrives), GPT_CASE(tiff_strips_equal_whole),
             GPT_CASE(png_strips_equal_whole), GPT_CASE(exr_strips_equal_whole),
             GPT_CASE(rgbe_strips_equal_whole), GPT_CASE(pfm_strips_equal_whole),
             GPT_CASE(strips_read_back), GPT_CASE(inkmap_strips_equal_whole),
             GPT_CASE(inkmap_reader_deep_and_rgb), GPT_CASE(uncommitted_writer_leaves_nothing),
             GPT_CASE(failed_write_leaves_nothing), GPT_CASE(held_writer_waits_for_commit),
             GPT_CASE(truncated_inkmap_fails), GPT_CASE(damaged_strip_fails_on_read),
             GPT_CASE(allocation_failures), GPT_CASE(render_rows_equal_render_frame),
             GPT_CASE(cli_render_frame_streams), GPT_CASE(stream_header_meets_the_image_limits))
