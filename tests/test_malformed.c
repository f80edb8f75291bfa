/* SPDX-License-Identifier: MIT */
/*
 * Malformed Radiance RGBE and PFM files, generated here: truncated after every header line and
 * inside the pixels, lying and huge dimensions, bad resolution strings, bad RLE runs, bad
 * header values, bad PFM headers and missing data. Each is read with gp_image_read and must
 * fail with its exact status, a message that starts with the file's path and contains the
 * expected reason, and no image; the huge and lying ones must fail before allocating more than
 * the buffer the file was read into.
 */
#include "gptest.h"
#include "internal.h"
#include "image/image.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static gpt_buf file;

static void
put_bytes(gpt_buf *b, int n, ...)
{
    va_list ap;
    va_start(ap, n);
    for (int i = 0; i < n; i++) {
        uint8_t c = (uint8_t)va_arg(ap, int);
        gpt_put(b, &c, 1);
    }
    va_end(ap);
}

static int cases_run;

/* Writes `size` bytes of `data` as `name`, reads it, and checks the status, that the message
 * is one line "path: ..." containing `reason`, and, if max_allocs >= 0, that no more than that
 * many allocations were made. */
static void
expect(gp_ctx *ctx, const char *name, const void *data, size_t size, gp_status status,
       const char *reason, long max_allocs)
{
    const char *path = gpt_tmp(name);
    gpt_write_file(path, data, size);
    long before = gpt_allocation_count();
    gp_image *const sentinel = (gp_image *)&file;
    gp_image *img = sentinel;
    gp_status st = gp_image_read(ctx, path, &img);
    long allocs = gpt_allocation_count() - before;
    const char *msg = gp_ctx_last_error(ctx);
    cases_run++;
    GPT_CHECK_MSG(st == status, "%s: %s, expected %s (%s)", name, gp_status_name(st),
                  gp_status_name(status), msg);
    GPT_CHECK_MSG(img == NULL, "%s: an image came back", name);
    if (img && img != sentinel)
        gp_image_destroy(img);
    size_t plen = strlen(path);
    GPT_CHECK_MSG(strncmp(msg, path, plen) == 0 && strncmp(msg + plen, ": ", 2) == 0,
                  "%s: the message does not start with the path: %s", name, msg);
    GPT_CHECK_MSG(strstr(msg, reason) != NULL, "%s: '%s' not in: %s", name, reason, msg);
    GPT_CHECK_MSG(strchr(msg, '\n') == NULL, "%s: message has a newline", name);
    if (max_allocs >= 0)
        GPT_CHECK_MSG(allocs <= max_allocs, "%s: %ld allocations before failing, at most %ld", name,
                      allocs, max_allocs);
}

static void
expect_buf(gp_ctx *ctx, const char *name, const gpt_buf *b, gp_status status, const char *reason,
           long max_allocs)
{
    expect(ctx, name, b->data, b->len, status, reason, max_allocs);
}

/* ---- Radiance ---- */

#define HEADER "#?RADIANCE\n# made by hand\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n"
/* Byte lengths of the first 1, 2, 3, 4 header lines. */
static const size_t header_line_end[4] = {11, 26, 49, 62};

/* A new-style RLE scanline of 10 pixels, each component one literal: 4 + 4 * 11 bytes. */
#define SCAN_BYTES 48
static void
put_scanline(gpt_buf *b, int seed)
{
    put_bytes(b, 4, 2, 2, 0, 10);
    for (int c = 0; c < 4; c++) {
        put_bytes(b, 1, 10);
        for (int x = 0; x < 10; x++)
            put_bytes(b, 1, c == 3 ? 130 : 128 + (x * 7 + seed * 13 + c * 5) % 128);
    }
}

/* The good file: HEADER, "-Y 3 +X 10", three scanlines. */
static void
good_rgbe(gpt_buf *b)
{
    b->len = 0;
    gpt_put_str(b, HEADER "-Y 3 +X 10\n");
    for (int s = 0; s < 3; s++)
        put_scanline(b, s);
}

/* The good file reads (so that the failures below are the cuts' and edits' doing). */
GP_TEST(rgbe_baseline)
{
    gp_ctx *ctx = gpt_ctx();
    good_rgbe(&file);
    const char *path = gpt_tmp("good.hdr");
    gpt_write_file(path, file.data, file.len);
    gp_image *img;
    GPT_OK(gp_image_read(ctx, path, &img));
    GPT_CHECK(gp_image_width(img) == 10 && gp_image_height(img) == 3);
    GPT_CHECK(strlen(HEADER) == header_line_end[3] + 1);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(rgbe_truncated)
{
    gp_ctx *ctx = gpt_ctx();
    good_rgbe(&file);
    char name[64], reason[128];
    /* After each header line, and inside the first. */
    for (int k = 0; k < 4; k++) {
        snprintf(name, sizeof name, "cut_after_line%d.hdr", k + 1);
        snprintf(reason, sizeof reason,
                 "truncated in the header at line %d: no blank line after the header", k + 2);
        expect(ctx, name, file.data, header_line_end[k], GP_ERR_BAD_INPUT, reason, 1);
    }
    expect(ctx, "cut_in_magic.hdr", file.data, 6, GP_ERR_BAD_INPUT,
           "truncated in the header at line 1", 1);
    size_t res_at = strlen(HEADER), pix_at = res_at + strlen("-Y 3 +X 10\n");
    expect(ctx, "cut_after_blank.hdr", file.data, res_at, GP_ERR_BAD_INPUT,
           "truncated after the header: no resolution string", 1);
    expect(ctx, "cut_in_resolution.hdr", file.data, res_at + 7, GP_ERR_BAD_INPUT,
           "truncated in the resolution string '-Y 3 +X'", 1);
    /* Inside the pixels: too short for three scanlines at all, then inside each. */
    static const size_t cuts[] = {0, 10, 30, 48, 60, 100, 143};
    for (size_t k = 0; k < sizeof cuts / sizeof cuts[0]; k++) {
        snprintf(name, sizeof name, "cut_pixels_%zu.hdr", cuts[k]);
        if (cuts[k] < 24)
            snprintf(reason, sizeof reason,
                     "truncated: 3 scanlines of 10 pixels need at least 24 bytes, %zu remain",
                     cuts[k]);
        else
            snprintf(reason, sizeof reason, "truncated in scanline %zu of 3", cuts[k] / SCAN_BYTES);
        expect(ctx, name, file.data, pix_at + cuts[k], GP_ERR_BAD_INPUT, reason,
               cuts[k] < 24 ? 1 : -1);
    }
    GPT_CHECK(cases_run == 14);
    gpt_ctx_destroy(ctx);
}

/* A file with HEADER, the resolution string `res` and the three good scanlines. */
static void
with_resolution(gpt_buf *b, const char *res)
{
    b->len = 0;
    gpt_put_str(b, HEADER);
    gpt_put_str(b, res);
    gpt_put_str(b, "\n");
    for (int s = 0; s < 3; s++)
        put_scanline(b, s);
}

GP_TEST(rgbe_dimensions)
{
    gp_ctx *ctx = gpt_ctx();
    static const struct {
        const char *name, *res;
        gp_status status;
        const char *reason;
        long max_allocs;
    } cases[] = {
        {"huge.hdr", "-Y 1000000 +X 1000000", GP_ERR_LIMIT,
         "1000000x1000000 is 1000000000000 pixels, more than the limit of 2147483648", 1},
        {"wide.hdr", "-Y 10 +X 20000000", GP_ERR_LIMIT,
         "width 20000000 exceeds the limit of 16777216", 1},
        {"tall.hdr", "+X 10 -Y 20000000", GP_ERR_LIMIT,
         "height 20000000 exceeds the limit of 16777216", 1},
        {"lying_big.hdr", "-Y 5000 +X 5000", GP_ERR_BAD_INPUT,
         "truncated: 5000 scanlines of 5000 pixels need at least 40000 bytes, 144 remain", 1},
        {"lying_one_more.hdr", "-Y 4 +X 10", GP_ERR_BAD_INPUT, "truncated in scanline 3 of 4", -1},
        {"lying_width.hdr", "-Y 3 +X 11", GP_ERR_BAD_INPUT,
         "scanline 0: run-length scanline of 10 pixels, expected 11", -1},
        {"zero_width.hdr", "-Y 3 +X 0", GP_ERR_BAD_INPUT,
         "bad resolution string '-Y 3 +X 0': zero width", 1},
        {"zero_height.hdr", "-Y 0 +X 10", GP_ERR_BAD_INPUT,
         "bad resolution string '-Y 0 +X 10': zero height", 1},
        {"negative.hdr", "-Y -3 +X 10", GP_ERR_BAD_INPUT, "bad resolution string '-Y -3 +X 10'", 1},
        {"no_sign.hdr", "-Y 3 X 10", GP_ERR_BAD_INPUT, "bad resolution string '-Y 3 X 10'", 1},
        {"bad_axis.hdr", "-Z 3 +X 10", GP_ERR_BAD_INPUT, "bad resolution string '-Z 3 +X 10'", 1},
        {"same_axis.hdr", "-Y 3 +Y 10", GP_ERR_BAD_INPUT, "bad resolution string '-Y 3 +Y 10'", 1},
        {"junk_after.hdr", "-Y 3 +X 10 junk", GP_ERR_BAD_INPUT,
         "bad resolution string '-Y 3 +X 10 junk'", 1},
        {"no_spaces.hdr", "-Y3 +X10", GP_ERR_BAD_INPUT, "bad resolution string '-Y3 +X10'", 1},
        {"empty_res.hdr", "", GP_ERR_BAD_INPUT, "bad resolution string ''", 1},
        {"float_res.hdr", "-Y 3 +X 1e3", GP_ERR_BAD_INPUT, "bad resolution string '-Y 3 +X 1e3'",
         1},
        {"digits_res.hdr", "-Y 3 +X 9999999999999", GP_ERR_BAD_INPUT,
         "bad resolution string '-Y 3 +X 9999999999999'", 1},
        {"one_axis.hdr", "+X 10", GP_ERR_BAD_INPUT, "bad resolution string '+X 10'", 1},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        with_resolution(&file, cases[k].res);
        expect_buf(ctx, cases[k].name, &file, cases[k].status, cases[k].reason,
                   cases[k].max_allocs);
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST(rgbe_header)
{
    gp_ctx *ctx = gpt_ctx();
    static const struct {
        const char *name, *line;
        gp_status status;
        const char *reason;
    } cases[] = {
        {"format_ciexyz.hdr", "FORMAT=32-bit_rle_ciexyz", GP_ERR_UNSUPPORTED,
         "header line 2: unsupported FORMAT '32-bit_rle_ciexyz' (supported: 32-bit_rle_rgbe, "
         "32-bit_rle_xyze)"},
        {"format_ascii.hdr", "FORMAT=ascii", GP_ERR_UNSUPPORTED, "unsupported FORMAT 'ascii'"},
        {"exposure_text.hdr", "EXPOSURE=bright", GP_ERR_BAD_INPUT,
         "header line 2: bad EXPOSURE 'EXPOSURE=bright'"},
        {"exposure_zero.hdr", "EXPOSURE=0", GP_ERR_BAD_INPUT, "bad EXPOSURE 'EXPOSURE=0'"},
        {"exposure_negative.hdr", "EXPOSURE=-2", GP_ERR_BAD_INPUT, "bad EXPOSURE 'EXPOSURE=-2'"},
        {"exposure_nan.hdr", "EXPOSURE=nan", GP_ERR_BAD_INPUT, "bad EXPOSURE 'EXPOSURE=nan'"},
        {"colorcorr_two.hdr", "COLORCORR=1 2", GP_ERR_BAD_INPUT, "bad COLORCORR 'COLORCORR=1 2'"},
        {"primaries_three.hdr", "PRIMARIES=1 2 3", GP_ERR_BAD_INPUT,
         "bad PRIMARIES 'PRIMARIES=1 2 3' (eight numbers are needed)"},
        {"primaries_degenerate.hdr", "PRIMARIES=0.3 0.3 0.3 0.3 0.3 0.3 0.3127 0.329",
         GP_ERR_BAD_INPUT, "degenerate chromaticities"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        file.len = 0;
        gpt_put_str(&file, "#?RADIANCE\n");
        gpt_put_str(&file, cases[k].line);
        gpt_put_str(&file, "\n\n-Y 3 +X 10\n");
        for (int s = 0; s < 3; s++)
            put_scanline(&file, s);
        expect_buf(ctx, cases[k].name, &file, cases[k].status, cases[k].reason, -1);
    }
    /* No blank line: the resolution string, or the pixels, straight after the header. */
    file.len = 0;
    gpt_put_str(&file, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n-Y 3 +X 10\n");
    for (int s = 0; s < 3; s++)
        put_scanline(&file, s);
    expect_buf(ctx, "no_blank_res.hdr", &file, GP_ERR_BAD_INPUT,
               "no blank line after the header (line 3 is the resolution string '-Y 3 +X 10')", 1);
    file.len = 0;
    gpt_put_str(&file, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n");
    for (int s = 0; s < 3; s++)
        put_scanline(&file, s);
    expect_buf(ctx, "no_blank_binary.hdr", &file, GP_ERR_BAD_INPUT,
               "no blank line after the header (binary data in line 3)", 1);
    /* Not Radiance at all, and nothing. */
    static const char not_radiance[] = "#!RADIANCE\n\n-Y 1 +X 1\n\1\1\1\1";
    expect(ctx, "not_radiance.hdr", not_radiance, sizeof not_radiance - 1, GP_ERR_UNSUPPORTED,
           "unknown image format (supported: OpenEXR", 1);
    expect(ctx, "empty.hdr", "", 0, GP_ERR_BAD_INPUT, "file is empty", 1);
    gpt_ctx_destroy(ctx);
}

/* The header of a file of `scanlines` scanlines of `width`; the caller adds the pixels. */
static void
rle_file(gpt_buf *b, int width, int scanlines)
{
    char res[64];
    b->len = 0;
    snprintf(res, sizeof res, "#?RADIANCE\n\n-Y %d +X %d\n", scanlines, width);
    gpt_put_str(b, res);
}

/* Pads the file with bytes the decoder never reaches, so that it passes the up-front size
 * check (8 bytes a scanline) and fails where it should, then checks it. */
static void
expect_run(gp_ctx *ctx, const char *name, const char *reason)
{
    static const uint8_t pad[8] = {0};
    gpt_put(&file, pad, sizeof pad);
    expect_buf(ctx, name, &file, GP_ERR_BAD_INPUT, reason, -1);
}

GP_TEST(rgbe_runs)
{
    gp_ctx *ctx = gpt_ctx();
    /* New-style runs. */
    rle_file(&file, 10, 1);
    put_bytes(&file, 5, 2, 2, 0, 10, 0);
    expect_run(ctx, "rle_zero_run.hdr", "scanline 0: zero-length run in component 0 at pixel 0");
    rle_file(&file, 10, 1);
    put_bytes(&file, 6, 2, 2, 0, 10, 128 + 11, 200);
    expect_run(ctx, "rle_long_run.hdr",
               "scanline 0: run of 11 at pixel 0 exceeds scanline length 10");
    rle_file(&file, 10, 1);
    put_bytes(&file, 12, 2, 2, 0, 10, 5, 1, 2, 3, 4, 5, 128 + 6, 9);
    expect_run(ctx, "rle_long_run_later.hdr",
               "scanline 0: run of 6 at pixel 5 exceeds scanline length 10");
    rle_file(&file, 10, 1);
    put_bytes(&file, 5, 2, 2, 0, 10, 12);
    for (int i = 0; i < 12; i++)
        put_bytes(&file, 1, 150);
    expect_run(ctx, "rle_long_literal.hdr",
               "scanline 0: literal of 12 at pixel 0 exceeds scanline length 10");
    rle_file(&file, 10, 1);
    put_bytes(&file, 5, 2, 2, 0, 10, 128);
    expect_run(ctx, "rle_literal_128.hdr",
               "scanline 0: literal of 128 at pixel 0 exceeds scanline length 10");
    rle_file(&file, 10, 1);
    put_bytes(&file, 4, 2, 2, 0, 11);
    expect_run(ctx, "rle_bad_length.hdr",
               "scanline 0: run-length scanline of 11 pixels, expected 10");
    rle_file(&file, 10, 1);
    put_bytes(&file, 9, 2, 2, 0, 10, 128 + 10, 200, 128 + 10, 100, 0);
    expect_run(ctx, "rle_zero_run_blue.hdr",
               "scanline 0: zero-length run in component 2 at pixel 0");
    rle_file(&file, 10, 2);
    put_bytes(&file, 12, 2, 2, 0, 10, 138, 200, 138, 100, 138, 50, 138, 130);
    put_bytes(&file, 5, 2, 2, 0, 10, 0);
    expect_run(ctx, "rle_second_scanline.hdr",
               "scanline 1: zero-length run in component 0 at pixel 0");
    rle_file(&file, 10, 1);
    put_bytes(&file, 9, 2, 2, 0, 10, 138, 200, 138, 100, 138);
    expect_buf(ctx, "rle_truncated_component.hdr", &file, GP_ERR_BAD_INPUT,
               "truncated in scanline 0 of 1", -1);
    /* Old-style repeats. */
    rle_file(&file, 10, 1);
    put_bytes(&file, 8, 1, 1, 1, 5, 200, 100, 50, 130);
    expect_run(ctx, "old_repeat_first.hdr", "scanline 0: repeat with no pixel before it");
    rle_file(&file, 10, 1);
    put_bytes(&file, 8, 200, 100, 50, 130, 1, 1, 1, 20);
    expect_run(ctx, "old_long_repeat.hdr",
               "scanline 0: run of 20 at pixel 1 exceeds scanline length 10");
    rle_file(&file, 10, 1);
    put_bytes(&file, 8, 200, 100, 50, 130, 1, 1, 1, 0);
    expect_run(ctx, "old_zero_repeat.hdr", "scanline 0: zero-length repeat at pixel 1");
    rle_file(&file, 10, 1);
    put_bytes(&file, 12, 200, 100, 50, 130, 1, 1, 1, 2, 1, 1, 1, 1);
    expect_run(ctx, "old_long_second_byte.hdr",
               "scanline 0: run of 256 at pixel 3 exceeds scanline length 10");
    /* Four repeat bytes would shift the count by 24 (Radiance's own limit). */
    rle_file(&file, 70000, 1);
    put_bytes(&file, 4, 200, 100, 50, 130);
    for (int k = 0; k < 4; k++)
        put_bytes(&file, 4, 1, 1, 1, 1);
    expect_run(ctx, "old_four_repeats.hdr",
               "scanline 0: more than three repeat bytes at pixel 65794");
    gpt_ctx_destroy(ctx);
}

/* ---- PFM ---- */

static void
pfm_file(gpt_buf *b, const char *header, size_t data_bytes)
{
    b->len = 0;
    gpt_put_str(b, header);
    for (size_t i = 0; i < data_bytes; i++)
        put_bytes(b, 1, (int)(i % 7) * 9);
}

GP_TEST(pfm_header)
{
    gp_ctx *ctx = gpt_ctx();
    static const struct {
        const char *name, *header;
        gp_status status;
        const char *reason;
    } cases[] = {
        {"magic_only.pfm", "PF", GP_ERR_UNSUPPORTED, "unknown image format"},
        {"no_width.pfm", "PF\n", GP_ERR_BAD_INPUT, "truncated in the header: no width"},
        {"no_height.pfm", "PF\n4", GP_ERR_BAD_INPUT, "truncated in the header: no height"},
        {"no_scale.pfm", "PF\n4 3 ", GP_ERR_BAD_INPUT, "truncated in the header: no scale"},
        {"no_separator.pfm", "PF\n4 3\n-1.0", GP_ERR_BAD_INPUT,
         "truncated after the header: no pixel data"},
        {"scale_zero.pfm", "PF\n4 3\n0\n", GP_ERR_BAD_INPUT,
         "bad scale '0' (a finite non-zero number is needed)"},
        {"scale_minus_zero.pfm", "PF\n4 3\n-0.0\n", GP_ERR_BAD_INPUT, "bad scale '-0.0'"},
        {"scale_nan.pfm", "PF\n4 3\nnan\n", GP_ERR_BAD_INPUT, "bad scale 'nan'"},
        {"scale_inf.pfm", "PF\n4 3\n-inf\n", GP_ERR_BAD_INPUT, "bad scale '-inf'"},
        {"scale_text.pfm", "PF\n4 3\nlittle\n", GP_ERR_BAD_INPUT, "bad scale 'little'"},
        {"scale_junk.pfm", "PF\n4 3\n-1.0x\n", GP_ERR_BAD_INPUT, "bad scale '-1.0x'"},
        {"width_negative.pfm", "PF\n-4 3\n-1\n", GP_ERR_BAD_INPUT,
         "bad width '-4' (a positive decimal number is needed)"},
        {"height_negative.pfm", "PF\n4 -3\n-1\n", GP_ERR_BAD_INPUT, "bad height '-3'"},
        {"width_float.pfm", "PF\n4.5 3\n-1\n", GP_ERR_BAD_INPUT, "bad width '4.5'"},
        {"width_hex.pfm", "PF\n0x10 3\n-1\n", GP_ERR_BAD_INPUT, "bad width '0x10'"},
        {"width_long.pfm", "PF\n1234567890123456789012345678901234567890 3\n-1\n", GP_ERR_BAD_INPUT,
         "bad width '12345678901234567890123456789012...'"},
        {"width_zero.pfm", "PF\n0 3\n-1\n", GP_ERR_BAD_INPUT, "invalid image size 0x3"},
        {"height_zero.pfm", "Pf\n4 0\n-1\n", GP_ERR_BAD_INPUT, "invalid image size 4x0"},
        {"huge.pfm", "PF\n1000000 1000000\n-1\n", GP_ERR_LIMIT,
         "more than the limit of 2147483648"},
        {"wide.pfm", "PF\n30000000 1\n-1\n", GP_ERR_LIMIT,
         "width 30000000 exceeds the limit of 16777216"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        pfm_file(&file, cases[k].header, 0);
        expect_buf(ctx, cases[k].name, &file, cases[k].status, cases[k].reason, 1);
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST(pfm_data)
{
    gp_ctx *ctx = gpt_ctx();
    static const struct {
        const char *name, *header;
        size_t bytes;
        const char *reason;
    } cases[] = {
        {"no_data.pfm", "PF\n4 3\n-1.0\n", 0,
         "truncated: 4x3 pixels need 144 bytes of data, 0 present"},
        {"half_data.pfm", "PF\n4 3\n-1.0\n", 72, "need 144 bytes of data, 72 present"},
        {"one_short.pfm", "PF\n4 3\n1.0\n", 143, "need 144 bytes of data, 143 present"},
        {"grey_one_short.pfm", "Pf\n4 3\n-1\n", 47, "need 48 bytes of data, 47 present"},
        {"lying_size.pfm", "PF\n100 100\n-1\n", 144,
         "truncated: 100x100 pixels need 120000 bytes of data, 144 present"},
        /* "\r\n" is taken as one separator only when the size says so: here it is not. */
        {"crlf_short.pfm", "PF\n4 3\n-1\r\n", 142, "need 144 bytes of data, 143 present"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        pfm_file(&file, cases[k].header, cases[k].bytes);
        expect_buf(ctx, cases[k].name, &file, GP_ERR_BAD_INPUT, cases[k].reason, 1);
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(rgbe_baseline), GPT_CASE(rgbe_truncated), GPT_CASE(rgbe_dimensions),
             GPT_CASE(rgbe_header), GPT_CASE(rgbe_runs), GPT_CASE(pfm_header), GPT_CASE(pfm_data))
