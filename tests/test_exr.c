/* SPDX-License-Identifier: MIT */
/*
 * The OpenEXR reader and writer: real files of every kind in the shared data, files written
 * here through the OpenEXR core (every compression, tiled mip/rip-maps, uint, subsampled
 * luminance/chroma, data windows, multi-part and multi-view), round trips, damaged files.
 */
#include "gptest.h"
#include "internal.h"
#include "core/input.h"
#include "image/image.h"

#include <openexr.h>

#include <dirent.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- helpers ---- */

static gp_image *
read_ok(gp_ctx *ctx, const char *path)
{
    gp_image *img = NULL;
    gp_status st = gp_image_read(ctx, path, &img);
    GPT_CHECK_MSG(st == GP_OK, "%s: %s", path, gp_ctx_last_error(ctx));
    if (st != GP_OK)
        gpt_abort();
    return img;
}

/* Every sample finite and >= 0 (the reader repairs the rest), and the statistics sane. */
static void
check_plausible(const gp_image *img, const char *path, gp_image_stats *stats)
{
    const float *p = gp_image_pixels_const(img);
    size_t n = (size_t)gp_image_width(img) * (size_t)gp_image_height(img) * 3, bad = 0;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(p[i]) || p[i] < 0)
            bad++;
    GPT_CHECK_MSG(bad == 0, "%s: %zu samples not finite or negative", path, bad);
    GPT_OK(gp_image_compute_stats(img, stats));
    GPT_CHECK_MSG(stats->y_max > 0 && isfinite(stats->key) && stats->key > 0, "%s: key %g max %g",
                  path, stats->key, stats->y_max);
    GPT_CHECK(gp_image_get_info(img)->format == GP_FORMAT_OPENEXR);
}

/* How a test file is laid out. */
typedef struct exr_spec {
    exr_compression_t compression;
    exr_pixel_type_t type;
    exr_storage_t storage;
    exr_tile_level_mode_t levels;
    int yc;     /* Y, RY, BY with RY/BY sampled 2x2 */
    int dx, dy; /* data window origin */
    int width, height;
    int first_part_z; /* a first part holding only Z, the RGB part second */
    int multiview;    /* multiView left,right with right.R etc. beside R,G,B */
} exr_spec;

/* The value written at (x, y) of channel c: distinct, positive, exact in half. */
static float
pattern(int x, int y, int c)
{
    return (float)(1 + x + 3 * y + 7 * c) / 16.0f;
}

static void
write_part(exr_context_t e, int part, const exr_spec *s, float scale)
{
    int lx = 1, ly = 1;
    if (s->storage == EXR_STORAGE_TILED)
        GPT_REQUIRE(exr_get_tile_levels(e, part, &lx, &ly) == EXR_ERR_SUCCESS);
    for (int ly_i = 0; ly_i < ly; ly_i++) {
        for (int lx_i = 0; lx_i < lx; lx_i++) {
            if (s->levels == EXR_TILE_MIPMAP_LEVELS && lx_i != ly_i)
                continue;
            int lw = s->width, lh = s->height, tw = 1, th = 1, lpc = 1;
            if (s->storage == EXR_STORAGE_TILED) {
                GPT_REQUIRE(exr_get_level_sizes(e, part, lx_i, ly_i, &lw, &lh) == 0);
                GPT_REQUIRE(exr_get_tile_sizes(e, part, lx_i, ly_i, &tw, &th) == 0);
            } else {
                GPT_REQUIRE(exr_get_scanlines_per_chunk(e, part, &lpc) == 0);
                tw = lw;
                th = lpc;
            }
            /* Lower levels hold a flat value: the reader must never show them. */
            float level_value = (lx_i || ly_i) ? 1000.0f : 0.0f;
            int ntx = (lw + tw - 1) / tw, nty = (lh + th - 1) / th;
            float *buf = calloc((size_t)lw * (size_t)lh * 8, sizeof(float));
            GPT_REQUIRE(buf);
            for (int ty = 0; ty < nty; ty++) {
                for (int tx = 0; tx < ntx; tx++) {
                    exr_chunk_info_t ci;
                    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
                    exr_result_t rv =
                        s->storage == EXR_STORAGE_TILED
                            ? exr_write_tile_chunk_info(e, part, tx, ty, lx_i, ly_i, &ci)
                            : exr_write_scanline_chunk_info(e, part, s->dy + ty * lpc, &ci);
                    GPT_REQUIRE(rv == EXR_ERR_SUCCESS);
                    GPT_REQUIRE(exr_encoding_initialize(e, part, &ci, &enc) == 0);
                    int x0 = tx * tw, y0 = ty * th;
                    for (int c = 0; c < enc.channel_count; c++) {
                        exr_coding_channel_info_t *ch = &enc.channels[c];
                        int xs = ch->x_samples, ys = ch->y_samples;
                        float *plane = buf + (size_t)c * (size_t)lw * (size_t)lh;
                        /* Per channel: k from its name, so every channel is recognizable. */
                        const char *name = ch->channel_name;
                        const char *base = strrchr(name, '.') ? strrchr(name, '.') + 1 : name;
                        int k = strcmp(base, "R") == 0 || strcmp(base, "Y") == 0    ? 0
                                : strcmp(base, "G") == 0 || strcmp(base, "RY") == 0 ? 1
                                                                                    : 2;
                        float chan_scale = strchr(name, '.') ? 2.0f : 1.0f;
                        int cw = ch->width, chh = ch->height;
                        for (int y = 0; y < chh; y++)
                            for (int x = 0; x < cw; x++) {
                                float v = pattern(x0 + x * xs, y0 + y * ys, k) * scale * chan_scale;
                                if (s->yc && k > 0)
                                    v = k == 1 ? 0.25f : -0.125f;
                                if (level_value > 0)
                                    v = level_value;
                                if (strcmp(name, "Z") == 0)
                                    v = 5.0f;
                                plane[(size_t)y * (size_t)cw + (size_t)x] = v;
                            }
                        ch->user_bytes_per_element = 4;
                        ch->user_data_type = EXR_PIXEL_FLOAT;
                        ch->user_pixel_stride = 4;
                        ch->user_line_stride = 4 * cw;
                        ch->encode_from_ptr = (const uint8_t *)plane;
                    }
                    GPT_REQUIRE(exr_encoding_choose_default_routines(e, part, &enc) == 0);
                    rv = exr_encoding_run(e, part, &enc);
                    GPT_CHECK_MSG(rv == EXR_ERR_SUCCESS, "encoding: %s",
                                  exr_get_error_code_as_string(rv));
                    exr_encoding_destroy(e, &enc);
                }
            }
            free(buf);
        }
    }
}

static void
add_part(exr_context_t e, const exr_spec *s, const char *name, int only_z, int *part)
{
    GPT_REQUIRE(exr_add_part(e, name, only_z ? EXR_STORAGE_SCANLINE : s->storage, part) == 0);
    exr_attr_box2i_t data, disp;
    data.min.x = s->dx;
    data.min.y = s->dy;
    data.max.x = s->dx + s->width - 1;
    data.max.y = s->dy + s->height - 1;
    disp = data;
    if (s->dx != 0 || s->dy != 0) {
        disp.min.x = s->dx - 5;
        disp.max.y = s->dy + s->height + 2;
    }
    exr_attr_v2f_t swc;
    swc.x = swc.y = 0;
    GPT_REQUIRE(exr_initialize_required_attr(e, *part, &disp, &data, 1.0f, &swc, 1.0f,
                                             EXR_LINEORDER_INCREASING_Y, s->compression) == 0);
    if (only_z) {
        GPT_REQUIRE(
            exr_add_channel(e, *part, "Z", EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LINEAR, 1, 1) == 0);
        return;
    }
    const char *rgb[3] = {"R", "G", "B"}, *yc[3] = {"Y", "RY", "BY"};
    for (int c = 0; c < 3; c++) {
        int sub = s->yc && c > 0 ? 2 : 1;
        GPT_REQUIRE(exr_add_channel(e, *part, s->yc ? yc[c] : rgb[c], s->type,
                                    EXR_PERCEPTUALLY_LOGARITHMIC, sub, sub) == 0);
        if (s->multiview) {
            char n[16];
            snprintf(n, sizeof n, "right.%s", rgb[c]);
            GPT_REQUIRE(exr_add_channel(e, *part, n, s->type, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1) ==
                        0);
        }
    }
    GPT_REQUIRE(exr_add_channel(e, *part, "A", EXR_PIXEL_HALF, EXR_PERCEPTUALLY_LINEAR, 1, 1) == 0);
    if (s->multiview) {
        const char *views[2] = {"left", "right"};
        GPT_REQUIRE(exr_attr_set_string_vector(e, *part, "multiView", 2, views) == 0);
    }
    if (s->storage == EXR_STORAGE_TILED)
        GPT_REQUIRE(exr_set_tile_descriptor(e, *part, 4, 3, s->levels, EXR_TILE_ROUND_DOWN) == 0);
}

/* Writes a test file through the OpenEXR core directly (not through our writer). */
static void
write_exr(const char *path, const exr_spec *s)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t e;
    GPT_REQUIRE(exr_start_write(&e, path, EXR_WRITE_FILE_DIRECTLY, &init) == 0);
    int zpart = -1, part;
    if (s->first_part_z)
        add_part(e, s, "depth", 1, &zpart);
    add_part(e, s, s->first_part_z ? "beauty" : NULL, 0, &part);
    GPT_REQUIRE(exr_write_header(e) == 0);
    if (zpart >= 0)
        write_part(e, zpart, s, 1.0f);
    write_part(e, part, s, 1.0f);
    GPT_REQUIRE(exr_finish(&e) == 0);
}

static exr_spec
spec_default(void)
{
    exr_spec s;
    memset(&s, 0, sizeof s);
    s.compression = EXR_COMPRESSION_ZIP;
    s.type = EXR_PIXEL_HALF;
    s.storage = EXR_STORAGE_SCANLINE;
    s.levels = EXR_TILE_ONE_LEVEL;
    s.width = 37;
    s.height = 21;
    return s;
}

/* Checks that the image holds the pattern exactly (tol 0) or within a relative tolerance. */
static void
check_pattern(const gp_image *img, const exr_spec *s, double rel_tol, const char *what)
{
    GPT_REQUIRE(gp_image_width(img) == s->width && gp_image_height(img) == s->height);
    const float *p = gp_image_pixels_const(img);
    int bad = 0;
    for (int y = 0; y < s->height; y++)
        for (int x = 0; x < s->width; x++)
            for (int c = 0; c < 3; c++) {
                float want = pattern(x, y, c);
                float got = p[((size_t)y * (size_t)s->width + (size_t)x) * 3 + (size_t)c];
                if (!(fabs(got - want) <= rel_tol * want) && bad++ < 3)
                    gpt_fail_at(__FILE__, __LINE__, "%s: (%d,%d,%d) = %g, want %g", what, x, y, c,
                                (double)got, (double)want);
            }
}

/* ---- real files ---- */

GP_TEST(read_hdri)
{
    static const char *names[] = {"city",  "courtyard", "forest",  "interior",
                                  "night", "studio",    "sunrise", "sunset"};
    gp_ctx *ctx = gpt_ctx();
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        char rel[64], path[1024];
        snprintf(rel, sizeof rel, "hdri/%s.exr", names[i]);
        snprintf(path, sizeof path, "%s", gpt_data(rel));
        gp_image *img = read_ok(ctx, path);
        GPT_CHECK(gp_image_width(img) == 1024 && gp_image_height(img) == 512);
        const gp_image_info *info = gp_image_get_info(img);
        GPT_CHECK_MSG(strcmp(info->compression, "dwab") == 0, "%s", info->compression);
        GPT_CHECK(strcmp(info->channels, "R,G,B") == 0);
        gp_image_stats st = GP_IMAGE_STATS_INIT;
        check_plausible(img, path, &st);
        /* Real HDR photographs: bright sources far above 1, keys of ordinary scenes. */
        GPT_CHECK_MSG(st.y_max > 20 && st.key > 1e-3 && st.key < 2 && st.range_stops > 10,
                      "%s: max %g key %g range %g", path, st.y_max, st.key, st.range_stops);
        gp_image_destroy(img);
    }
    gpt_ctx_destroy(ctx);
}

static void
read_folder(const char *folder, int expect)
{
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", gpt_data(folder));
    DIR *d = opendir(dir);
    GPT_REQUIRE(d);
    gp_ctx *ctx = gpt_ctx();
    int count = 0;
    struct dirent *ent;
    while ((ent = readdir(d)) != NULL) {
        size_t len = strlen(ent->d_name);
        if (len < 4 || strcmp(ent->d_name + len - 4, ".exr") != 0)
            continue;
        char path[2048];
        snprintf(path, sizeof path, "%s/%s", dir, ent->d_name);
        gp_image *img = read_ok(ctx, path);
        gp_image_stats st = GP_IMAGE_STATS_INIT;
        check_plausible(img, path, &st);
        GPT_CHECK(gp_image_width(img) >= 100 && gp_image_height(img) >= 50);
        gp_image_destroy(img);
        count++;
    }
    closedir(d);
    GPT_CHECK_MSG(count == expect, "%s: %d files, expected %d", folder, count, expect);
    gpt_ctx_destroy(ctx);
}

GP_TEST(read_scanlines)
{
    read_folder("openexr-images/ScanLines", 5);
}

GP_TEST(read_testimages)
{
    read_folder("openexr-images/TestImages", 11);
}

GP_TEST(read_chromaticities)
{
    read_folder("openexr-images/Chromaticities", 2);
}

GP_TEST(chromaticities_yc_agree)
{
    char rgb_path[1024], yc_path[1024];
    snprintf(rgb_path, sizeof rgb_path, "%s", gpt_data("openexr-images/Chromaticities/Rec709.exr"));
    snprintf(yc_path, sizeof yc_path, "%s",
             gpt_data("openexr-images/Chromaticities/Rec709_YC.exr"));
    gp_ctx *ctx = gpt_ctx();
    gp_image *a = read_ok(ctx, rgb_path), *b = read_ok(ctx, yc_path);
    GPT_CHECK(strcmp(gp_image_get_info(a)->channels, "R,G,B") == 0);
    GPT_CHECK(strcmp(gp_image_get_info(b)->channels, "Y,RY,BY") == 0);
    GPT_REQUIRE(gp_image_width(a) == gp_image_width(b) && gp_image_height(a) == gp_image_height(b));
    gp_image_stats sa = GP_IMAGE_STATS_INIT, sb = GP_IMAGE_STATS_INIT;
    GPT_OK(gp_image_compute_stats(a, &sa));
    GPT_OK(gp_image_compute_stats(b, &sb));
    GPT_NEAR(sb.key / sa.key, 1.0, 0.01);
    for (int c = 0; c < 3; c++)
        GPT_NEAR(sb.mean_rgb[c] / sa.mean_rgb[c], 1.0, 0.01);
    gp_image_destroy(a);
    gp_image_destroy(b);
    gpt_ctx_destroy(ctx);
}

GP_TEST(wide_float_range)
{
    char path[1024];
    snprintf(path, sizeof path, "%s", gpt_data("openexr-images/TestImages/WideFloatRange.exr"));
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = read_ok(ctx, path);
    const gp_image_info *info = gp_image_get_info(img);
    GPT_CHECK(strcmp(info->channels, "G") == 0 && strcmp(info->pixel_type, "float") == 0);
    GPT_CHECK(strstr(info->note, "R,B") != NULL);
    /* The file spans roughly -1e38..1e38 (its README): far above half's 65504. */
    const float *p = gp_image_pixels_const(img);
    size_t n = (size_t)gp_image_width(img) * (size_t)gp_image_height(img);
    float gmax = 0, rbmax = 0;
    for (size_t i = 0; i < n; i++) {
        gmax = fmaxf(gmax, p[3 * i + 1]);
        rbmax = fmaxf(rbmax, fmaxf(p[3 * i], p[3 * i + 2]));
    }
    GPT_CHECK_MSG(gmax > 1e37f, "largest G %g", (double)gmax);
    GPT_CHECK(rbmax == 0);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(all_half_values)
{
    char path[1024];
    snprintf(path, sizeof path, "%s", gpt_data("openexr-images/TestImages/AllHalfValues.exr"));
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = read_ok(ctx, path);
    const gp_image_info *info = gp_image_get_info(img);
    /* Each of R, G, B holds every half once: 2 x 1023 NaNs, one +Inf, and 31743 negative
     * finite values (exponents 0..30, minus -0) plus -Inf. */
    GPT_CHECK(info->repaired_nan == 3 * 2046);
    GPT_CHECK(info->repaired_posinf == 3);
    GPT_CHECK(info->repaired_negative == 3 * 31744);
    GPT_CHECK(strstr(gpt_last_warning(), "AllHalfValues.exr") != NULL);
    const float *p = gp_image_pixels_const(img);
    float top = 0;
    for (size_t i = 0; i < (size_t)gp_image_width(img) * (size_t)gp_image_height(img) * 3; i++)
        top = fmaxf(top, p[i]);
    GPT_CHECK(top == 65504.0f); /* the largest finite half; +Inf became it too */
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* Reads one channel of a scanline file through the OpenEXR core, independently of our reader. */
static float *
core_read_channel(const char *path, const char *name, int *w, int *h)
{
    exr_context_t e;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    GPT_REQUIRE(exr_start_read(&e, path, &init) == 0);
    exr_attr_box2i_t dw;
    GPT_REQUIRE(exr_get_data_window(e, 0, &dw) == 0);
    *w = dw.max.x - dw.min.x + 1;
    *h = dw.max.y - dw.min.y + 1;
    int lpc;
    GPT_REQUIRE(exr_get_scanlines_per_chunk(e, 0, &lpc) == 0);
    float *out = calloc((size_t)*w * (size_t)*h, sizeof(float));
    float *scratch = calloc((size_t)*w * (size_t)lpc, sizeof(float));
    GPT_REQUIRE(out && scratch);
    exr_decode_pipeline_t d = EXR_DECODE_PIPELINE_INITIALIZER;
    for (int y = dw.min.y; y <= dw.max.y; y += lpc) {
        exr_chunk_info_t ci;
        GPT_REQUIRE(exr_read_scanline_chunk_info(e, 0, y, &ci) == 0);
        GPT_REQUIRE((y == dw.min.y ? exr_decoding_initialize(e, 0, &ci, &d)
                                   : exr_decoding_update(e, 0, &ci, &d)) == 0);
        for (int c = 0; c < d.channel_count; c++) {
            exr_coding_channel_info_t *ch = &d.channels[c];
            ch->user_bytes_per_element = 4;
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_pixel_stride = 4;
            ch->user_line_stride = 4 * *w;
            ch->decode_to_ptr =
                strcmp(ch->channel_name, name) == 0
                    ? (uint8_t *)(out + (size_t)(ci.start_y - dw.min.y) * (size_t)*w)
                    : (uint8_t *)scratch;
        }
        GPT_REQUIRE(exr_decoding_choose_default_routines(e, 0, &d) == 0);
        GPT_REQUIRE(exr_decoding_run(e, 0, &d) == 0);
    }
    exr_decoding_destroy(e, &d);
    exr_finish(&e);
    free(scratch);
    return out;
}

GP_TEST(candle_glass_alpha)
{
    char path[1024];
    snprintf(path, sizeof path, "%s", gpt_data("openexr-images/ScanLines/CandleGlass.exr"));
    int w, h;
    float *alpha = core_read_channel(path, "A", &w, &h);
    float *red = core_read_channel(path, "R", &w, &h);
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = read_ok(ctx, path);
    GPT_REQUIRE(gp_image_width(img) == w && gp_image_height(img) == h);
    const float *p = gp_image_pixels_const(img);
    size_t transparent_lit = 0, kept = 0;
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        if (alpha[i] == 0 && red[i] > 0) {
            transparent_lit++;
            kept += p[3 * i] == red[i];
        }
    }
    /* The README: premultiplied, with A=0 and RGB!=0 (a flame emits light but hides nothing). */
    GPT_CHECK_MSG(transparent_lit > 1000, "%zu pixels with A=0 and R>0", transparent_lit);
    GPT_CHECK_MSG(kept == transparent_lit, "%zu of %zu kept", kept, transparent_lit);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
    free(alpha);
    free(red);
}

/* ---- files written here ---- */

GP_TEST(every_compression)
{
    gp_ctx *ctx = gpt_ctx();
    static const char *names[] = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a"};
    for (int c = EXR_COMPRESSION_NONE; c <= EXR_COMPRESSION_B44A; c++) {
        for (int t = 0; t < 3; t++) {
            exr_spec s = spec_default();
            s.compression = (exr_compression_t)c;
            s.type = t == 0 ? EXR_PIXEL_HALF : t == 1 ? EXR_PIXEL_FLOAT : EXR_PIXEL_UINT;
            if (s.type == EXR_PIXEL_UINT && (c == EXR_COMPRESSION_B44 || c == EXR_COMPRESSION_B44A))
                continue; /* B44 only applies to half; others are stored as ZIP would be */
            char name[64];
            snprintf(name, sizeof name, "c%d_t%d.exr", c, t);
            const char *path = gpt_tmp(name);
            if (s.type == EXR_PIXEL_UINT)
                s.width = 9; /* pattern values are multiples of 1/16: uint keeps the integers */
            write_exr(path, &s);
            gp_image *img = read_ok(ctx, path);
            const gp_image_info *info = gp_image_get_info(img);
            GPT_CHECK(strcmp(info->compression, names[c]) == 0);
            GPT_CHECK(strcmp(info->pixel_type, t == 0 ? "half" : t == 1 ? "float" : "uint") == 0);
            if (s.type == EXR_PIXEL_UINT) {
                /* uint stores the integer part (OpenEXR converts float to uint by truncation). */
                const float *p = gp_image_pixels_const(img);
                GPT_CHECK(p[3 * (20 * 9 + 8)] == floorf(pattern(8, 20, 0)));
            } else {
                /* B44 is lossy (3 exponent-relative bits); PXR24 keeps 24 bits of floats. */
                double tol = c >= EXR_COMPRESSION_B44     ? 0.02
                             : c == EXR_COMPRESSION_PXR24 ? 1e-4
                                                          : 0;
                check_pattern(img, &s, tol, name);
            }
            gp_image_destroy(img);
        }
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST(tiled_levels)
{
    gp_ctx *ctx = gpt_ctx();
    /* No rip-map: OpenEXR 3.1.5's core numbers rip-map chunks wrongly when writing
     * ("Attempt to write chunk 0, but last output chunk is 146"), so none can be made here. */
    exr_tile_level_mode_t modes[3] = {EXR_TILE_ONE_LEVEL, EXR_TILE_MIPMAP_LEVELS,
                                      EXR_TILE_MIPMAP_LEVELS};
    exr_compression_t comps[3] = {EXR_COMPRESSION_NONE, EXR_COMPRESSION_ZIP, EXR_COMPRESSION_PIZ};
    for (int m = 0; m < 3; m++) {
        exr_spec s = spec_default();
        s.storage = EXR_STORAGE_TILED;
        s.levels = modes[m];
        s.compression = comps[m];
        s.type = EXR_PIXEL_FLOAT;
        /* OpenEXR 3.1.5's core writes compressed partial tiles wrong (its C++ reader sees the
         * same garbage), so compressed cases use whole tiles at the top level. */
        if (m > 0)
            s.width = 36;
        char name[32];
        snprintf(name, sizeof name, "tiled%d.exr", m);
        const char *path = gpt_tmp(name);
        write_exr(path, &s);
        gp_image *img = read_ok(ctx, path);
        check_pattern(img, &s, 0, name);
        const char *note = gp_image_get_info(img)->note;
        GPT_CHECK(m == 0 ? note[0] == '\0' : strstr(note, "top level") != NULL);
        gp_image_destroy(img);
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST(luminance_chroma)
{
    gp_ctx *ctx = gpt_ctx();
    exr_spec s = spec_default();
    s.yc = 1;
    s.width = 16;
    s.height = 12;
    const char *path = gpt_tmp("yc.exr");
    write_exr(path, &s);
    gp_image *img = read_ok(ctx, path);
    GPT_CHECK(strcmp(gp_image_get_info(img)->channels, "Y,RY,BY") == 0);
    /* RY = 0.25, BY = -0.125 everywhere: R = 1.25 Y, B = 0.875 Y, and G follows from
     * Y = 0.2126 R + 0.7152 G + 0.0722 B (Rec.709, no chromaticities attribute). */
    const float *p = gp_image_pixels_const(img);
    for (int y = 0; y < s.height; y += 5)
        for (int x = 0; x < s.width; x += 3) {
            double lum = pattern(x, y, 0);
            const float *q = p + ((size_t)y * (size_t)s.width + (size_t)x) * 3;
            double r = 1.25 * lum, b = 0.875 * lum;
            GPT_NEAR(q[0], r, 1e-3 * lum);
            GPT_NEAR(q[2], b, 1e-3 * lum);
            GPT_NEAR(q[1], (lum - 0.2126 * r - 0.0722 * b) / 0.7152, 1e-3 * lum);
        }
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(data_window)
{
    gp_ctx *ctx = gpt_ctx();
    int origins[2][2] = {{13, 7}, {-40, -3}};
    for (int i = 0; i < 2; i++) {
        exr_spec s = spec_default();
        s.dx = origins[i][0];
        s.dy = origins[i][1];
        s.compression = i ? EXR_COMPRESSION_PIZ : EXR_COMPRESSION_RLE;
        const char *path = gpt_tmp("dw.exr");
        write_exr(path, &s);
        gp_image *img = read_ok(ctx, path);
        /* The image is the data window, pixel (0,0) its corner. */
        check_pattern(img, &s, 0, "data window");
        GPT_CHECK_MSG(strstr(gp_image_get_info(img)->note, "data window") != NULL, "%s",
                      gp_image_get_info(img)->note);
        gp_image_destroy(img);
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST(multi_part)
{
    gp_ctx *ctx = gpt_ctx();
    exr_spec s = spec_default();
    s.first_part_z = 1;
    const char *path = gpt_tmp("parts.exr");
    write_exr(path, &s);
    gp_image *img = read_ok(ctx, path);
    check_pattern(img, &s, 0, "multi-part");
    const char *note = gp_image_get_info(img)->note;
    GPT_CHECK_MSG(strstr(note, "part 1") && strstr(note, "beauty") && strstr(note, "of 2"), "%s",
                  note);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(multi_view)
{
    gp_ctx *ctx = gpt_ctx();
    exr_spec s = spec_default();
    s.multiview = 1;
    const char *path = gpt_tmp("views.exr");
    write_exr(path, &s);
    gp_image *img = read_ok(ctx, path);
    /* right.* holds twice the pattern: reading it would fail the check. */
    check_pattern(img, &s, 0, "multi-view");
    GPT_CHECK_MSG(strstr(gp_image_get_info(img)->note, "default view 'left'") != NULL, "%s",
                  gp_image_get_info(img)->note);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* ---- our writer ---- */

static gp_image *
test_image(gp_ctx *ctx, int32_t w, int32_t h, int wide)
{
    gp_image *img;
    GPT_OK(gp_image_create(ctx, w, h, &img));
    float *p = gp_image_pixels(img);
    for (size_t i = 0; i < (size_t)w * (size_t)h * 3; i++) {
        /* Spread over many octaves; with `wide`, far beyond half's range at both ends. */
        double e = wide ? (double)(i % 97) - 60.0 : (double)(i % 29) - 14.0;
        p[i] = (float)(exp2(e) * (1.0 + (double)(i % 13) / 17.0));
    }
    return img;
}

GP_TEST(roundtrip_float)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = test_image(ctx, 53, 37, 1);
    const char *path = gpt_tmp("float.exr");
    GPT_OK(gp_image_write(ctx, img, path, NULL));
    gp_image *back = read_ok(ctx, path);
    GPT_REQUIRE(gp_image_width(back) == 53 && gp_image_height(back) == 37);
    GPT_CHECK(memcmp(gp_image_pixels_const(back), gp_image_pixels_const(img),
                     53 * 37 * 3 * sizeof(float)) == 0);
    const gp_image_info *info = gp_image_get_info(back);
    GPT_CHECK(strcmp(info->compression, "zip") == 0 && strcmp(info->pixel_type, "float") == 0);
    GPT_CHECK(info->has_chromaticities && info->chromaticities[0] == 0.64f &&
              info->chromaticities[7] == 0.3290f);
    /* An exposure multiplies exactly by a power of two. */
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.exposure_stops = -3;
    GPT_OK(gp_image_write(ctx, img, path, &o));
    gp_image *dark = read_ok(ctx, path);
    GPT_CHECK(gp_image_pixels_const(dark)[100] == gp_image_pixels_const(img)[100] / 8);
    gp_image_destroy(dark);
    gp_image_destroy(back);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(roundtrip_half)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = test_image(ctx, 41, 29, 0);
    const char *a = gpt_tmp("half1.exr"), *b = gpt_tmp("half2.exr");
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.exr_half = 1;
    GPT_OK(gp_image_write(ctx, img, a, &o));
    gp_image *once = read_ok(ctx, a);
    GPT_CHECK(strcmp(gp_image_get_info(once)->pixel_type, "half") == 0);
    /* Within half's rounding (2^-11 relative for normal values, all of these are normal)... */
    const float *p = gp_image_pixels_const(img), *q = gp_image_pixels_const(once);
    int bad = 0;
    for (size_t i = 0; i < 41 * 29 * 3; i++)
        if (!(fabsf(q[i] - p[i]) <= p[i] * 0x1p-11f) && bad++ < 3)
            gpt_fail_at(__FILE__, __LINE__, "sample %zu: %g became %g", i, (double)p[i],
                        (double)q[i]);
    /* ...and exactly representable: writing what was read gives it back bit for bit. */
    GPT_OK(gp_image_write(ctx, once, b, &o));
    gp_image *twice = read_ok(ctx, b);
    GPT_CHECK(memcmp(gp_image_pixels_const(twice), q, 41 * 29 * 3 * sizeof(float)) == 0);
    gp_image_destroy(twice);
    gp_image_destroy(once);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* ---- bad input ---- */

GP_TEST(truncated)
{
    exr_spec s = spec_default();
    const char *path = gpt_tmp("whole.exr");
    write_exr(path, &s);
    gp_ctx *ctx = gpt_ctx();
    uint8_t *data;
    size_t size;
    GPT_OK(gp__file_read_all(ctx, path, &data, &size));
    /* Every cut shorter than the header and a few inside the pixels: a clean error. */
    int cuts = 0;
    for (size_t n = 4; n < size; n += n < 400 ? 7 : 97) {
        gp_image *img = (gp_image *)1;
        gp_status st = gp_image_read_memory(ctx, "cut.exr", data, n, &img);
        GPT_CHECK_MSG(st == GP_ERR_BAD_INPUT, "cut at %zu: %s", n, gp_status_name(st));
        GPT_CHECK(img == NULL);
        GPT_CHECK_MSG(strncmp(gp_ctx_last_error(ctx), "cut.exr: ", 9) == 0, "%s",
                      gp_ctx_last_error(ctx));
        cuts++;
    }
    GPT_CHECK(cuts > 50);
    gp__free(ctx, data);
    gpt_ctx_destroy(ctx);
}

GP_TEST(limits)
{
    char path[1024];
    snprintf(path, sizeof path, "%s", gpt_data("openexr-images/TestImages/stripes.exr"));
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.max_pixels = 1000; /* stripes.exr is 100x50 */
    gp_ctx *ctx;
    GPT_OK(gp_ctx_create(&config, &ctx));
    gp_image *img;
    GPT_CHECK(gp_image_read(ctx, path, &img) == GP_ERR_LIMIT);
    GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), "limit of 1000") &&
                      strstr(gp_ctx_last_error(ctx), "stripes.exr"),
                  "%s", gp_ctx_last_error(ctx));
    gp_ctx_destroy(ctx);
}

GP_TEST(allocation_failures)
{
    exr_spec s = spec_default();
    s.yc = 1;
    s.width = 16;
    s.height = 12;
    const char *path = gpt_tmp("yc.exr");
    write_exr(path, &s);
    gp_ctx *ctx = gpt_ctx();
    /* Fail each of our allocations in turn: NOMEM, no leak, then success. */
    int n;
    for (n = 1; n < 50; n++) {
        gpt_fail_allocation(n);
        gp_image *img = NULL;
        gp_status st = gp_image_read(ctx, path, &img);
        gpt_fail_allocation(0);
        if (st == GP_OK) {
            gp_image_destroy(img);
            break;
        }
        GPT_CHECK_MSG(st == GP_ERR_NOMEM, "allocation %d: %s", n, gp_status_name(st));
    }
    GPT_CHECK(n > 3 && n < 50);
    gpt_ctx_destroy(ctx);
}

GP_TEST(damaged_files)
{
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", gpt_data("openexr-images/Damaged"));
    DIR *d = opendir(dir);
    GPT_REQUIRE(d);
    gp_ctx *ctx = gpt_ctx();
    int read = 0, rejected = 0;
    struct dirent *ent;
    while ((ent = readdir(d)) != NULL) {
        size_t len = strlen(ent->d_name);
        if (ent->d_name[0] == '.' || (len > 4 && strcmp(ent->d_name + len - 4, ".rst") == 0))
            continue;
        char path[2048];
        snprintf(path, sizeof path, "%s/%s", dir, ent->d_name);
        gp_image *img = NULL;
        gp_ctx_clear_error(ctx);
        gp_status st = gp_image_read(ctx, path, &img);
        if (st == GP_OK) {
            /* Sane: finite and non-negative (a damaged file may well decode to black). */
            const float *p = gp_image_pixels_const(img);
            size_t n = (size_t)gp_image_width(img) * (size_t)gp_image_height(img) * 3, bad = 0;
            for (size_t i = 0; i < n; i++)
                bad += !isfinite(p[i]) || p[i] < 0;
            GPT_CHECK_MSG(bad == 0 && n > 0, "%s: %zu bad samples", ent->d_name, bad);
            gp_image_destroy(img);
            read++;
            continue;
        }
        rejected++;
        const char *msg = gp_ctx_last_error(ctx);
        GPT_CHECK_MSG(st == GP_ERR_BAD_INPUT || st == GP_ERR_UNSUPPORTED || st == GP_ERR_LIMIT,
                      "%s: %s: %s", ent->d_name, gp_status_name(st), msg);
        GPT_CHECK_MSG(strncmp(msg, path, strlen(path)) == 0 && strchr(msg, '\n') == NULL &&
                          strlen(msg) > strlen(path) + 4,
                      "%s: bad message '%s'", ent->d_name, msg);
        GPT_CHECK(img == NULL);
    }
    closedir(d);
    printf("damaged OpenEXR files: read %d, rejected %d\n", read, rejected);
    GPT_CHECK(read + rejected == 185);
    gpt_ctx_destroy(ctx);
}

/* OpenEXR 3.1 calls much damaged PIZ data "out of memory"; bytes overwritten
 * all over the pixels of a PIZ file are bad input (or read), never NOMEM, while memory is
 * plentiful, and the message names the file. */
GP_TEST(damaged_piz_is_bad_input_not_memory)
{
    gp_ctx *ctx = gpt_ctx();
    uint8_t *data;
    size_t size;
    GPT_OK(gp__file_read_all(ctx, gpt_data("openexr-images/TestImages/stripes.exr"), &data, &size));
    static const uint8_t patterns[3][4] = {
        {0xff, 0xff, 0xff, 0x7f}, {0, 0, 0, 0}, {0xff, 0, 0x7f, 0}};
    int read = 0, rejected = 0;
    for (size_t at = 300; at + 4 <= size; at += 37)
        for (int k = 0; k < 3; k++) {
            uint8_t saved[4];
            memcpy(saved, data + at, 4);
            memcpy(data + at, patterns[k], 4);
            gp_image *img = NULL;
            gp_ctx_clear_error(ctx);
            gp_status st = gp_image_read_memory(ctx, "piz.exr", data, size, &img);
            memcpy(data + at, saved, 4);
            if (st == GP_OK) {
                gp_image_destroy(img);
                read++;
                continue;
            }
            rejected++;
            GPT_CHECK_MSG(st == GP_ERR_BAD_INPUT || st == GP_ERR_UNSUPPORTED, "at %zu: %s: %s", at,
                          gp_status_name(st), gp_ctx_last_error(ctx));
            GPT_CHECK_MSG(strncmp(gp_ctx_last_error(ctx), "piz.exr: ", 9) == 0, "%s",
                          gp_ctx_last_error(ctx));
        }
    printf("overwritten PIZ data: read %d, rejected %d\n", read, rejected);
    GPT_CHECK(rejected > 20);
    gp__free(ctx, data);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(read_hdri), GPT_CASE(read_scanlines), GPT_CASE(read_testimages),
             GPT_CASE(read_chromaticities), GPT_CASE(chromaticities_yc_agree),
             GPT_CASE(wide_float_range), GPT_CASE(all_half_values), GPT_CASE(candle_glass_alpha),
             GPT_CASE(every_compression), GPT_CASE(tiled_levels), GPT_CASE(luminance_chroma),
             GPT_CASE(data_window), GPT_CASE(multi_part), GPT_CASE(multi_view),
             GPT_CASE(roundtrip_float), GPT_CASE(roundtrip_half), GPT_CASE(truncated),
             GPT_CASE(limits), GPT_CASE(allocation_failures), GPT_CASE(damaged_files),
             GPT_CASE(damaged_piz_is_bad_input_not_memory))
