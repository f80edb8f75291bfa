/* SPDX-License-Identifier: MIT */
/* The context, status codes, allocation limits and messages. */
#include "gptest.h"
#include "internal.h"
#include "core/json_file.h"
#include "image/color.h"
#include "image/image.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

GP_TEST(status_names)
{
    GPT_CHECK(strcmp(gp_status_name(GP_OK), "GP_OK") == 0);
    GPT_CHECK(strcmp(gp_status_name(GP_ERR_BAD_INPUT), "GP_ERR_BAD_INPUT") == 0);
    GPT_CHECK(strcmp(gp_status_name(GP_ERR_CANCELLED), "GP_ERR_CANCELLED") == 0);
    GPT_CHECK(strcmp(gp_status_name(-1), "GP_ERR_UNKNOWN") == 0);
    GPT_CHECK(strcmp(gp_status_name(GP_STATUS_COUNT), "GP_ERR_UNKNOWN") == 0);
    GPT_CHECK(strcmp(gp_status_message(GP_ERR_NOMEM), "out of memory") == 0);
}

GP_TEST(version)
{
    GPT_CHECK(gp_version() == GP_VERSION_NUMBER);
    GPT_CHECK(strcmp(gp_version_string(), GP_VERSION_STRING) == 0);
}

GP_TEST(ctx_config)
{
    gp_ctx *ctx = (gp_ctx *)1;
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.size = 4;
    GPT_CHECK(gp_ctx_create(&config, &ctx) == GP_ERR_INVALID_ARG);
    GPT_CHECK(ctx == NULL);
    config = (gp_ctx_config)GP_CTX_CONFIG_INIT;
    config.threads = -1;
    GPT_CHECK(gp_ctx_create(&config, &ctx) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_ctx_create(NULL, NULL) == GP_ERR_INVALID_ARG);
    GPT_OK(gp_ctx_create(NULL, &ctx));
    GPT_CHECK(strcmp(gp_ctx_last_error(ctx), "") == 0);
    gp_ctx_destroy(ctx);
    gp_ctx_destroy(NULL);
}

GP_TEST(fail_message)
{
    gp_ctx *ctx = gpt_ctx();
    gp_status st = gp__fail(ctx, GP_ERR_BAD_INPUT, "a.hdr", "scanline %d: bad\nrun", 3);
    GPT_CHECK(st == GP_ERR_BAD_INPUT);
    GPT_CHECK_MSG(strcmp(gp_ctx_last_error(ctx), "a.hdr: scanline 3: bad run") == 0, "%s",
                  gp_ctx_last_error(ctx));
    GPT_CHECK(gp_ctx_last_status(ctx) == GP_ERR_BAD_INPUT);
    GPT_CHECK(strcmp(gpt_last_message(), "a.hdr: scanline 3: bad run") == 0);
    gp_ctx_clear_error(ctx);
    GPT_CHECK(gp_ctx_last_status(ctx) == GP_OK);
    gpt_ctx_destroy(ctx);
}

GP_TEST(alloc_limits)
{
    gp_ctx *ctx = gpt_ctx();
    GPT_CHECK(gp__alloc(ctx, 0) == NULL);
    GPT_CHECK(gp__alloc_array(ctx, SIZE_MAX / 2, 4) == NULL);
    GPT_CHECK(gp_ctx_last_status(ctx) == GP_ERR_LIMIT);
    GPT_CHECK(gp__alloc(ctx, (size_t)1 << 40) == NULL);
    GPT_CHECK(gp_ctx_last_status(ctx) == GP_ERR_LIMIT);
    gpt_fail_allocation(1);
    GPT_CHECK(gp__alloc(ctx, 16) == NULL);
    GPT_CHECK(gp_ctx_last_status(ctx) == GP_ERR_NOMEM);
    gpt_ctx_destroy(ctx);
}

GP_TEST(image_limits)
{
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.max_pixels = 100;
    gp_ctx *ctx;
    GPT_OK(gp_ctx_create(&config, &ctx));
    gp_image *img = (gp_image *)1;
    GPT_CHECK(gp_image_create(ctx, 11, 10, &img) == GP_ERR_LIMIT);
    GPT_CHECK(img == NULL);
    GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), "limit of 100") != NULL, "%s",
                  gp_ctx_last_error(ctx));
    GPT_CHECK(gp_image_create(ctx, 0, 10, &img) == GP_ERR_INVALID_ARG);
    GPT_OK(gp_image_create(ctx, 10, 10, &img));
    GPT_CHECK(gp_image_width(img) == 10 && gp_image_height(img) == 10);
    gp_image_destroy(img);
    gp_ctx_destroy(ctx);
}

GP_TEST(repair_and_stats)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 2, 2, &img));
    float *p = gp_image_pixels(img);
    const float v[12] = {1, 2, 3, NAN, INFINITY, -1, 0.5f, 4, 0, 0, 0, 0};
    memcpy(p, v, sizeof v);
    gp__image_repair(img, "x.exr");
    const gp_image_info *info = gp_image_get_info(img);
    GPT_CHECK(info->repaired_nan == 1 && info->repaired_posinf == 1 &&
              info->repaired_negative == 1);
    GPT_CHECK(p[3] == 0 && p[4] == 4 && p[5] == 0);
    GPT_CHECK_MSG(strstr(gpt_last_warning(), "x.exr: repaired 1 NaN") != NULL, "%s",
                  gpt_last_warning());
    gp_image_stats s = GP_IMAGE_STATS_INIT;
    GPT_OK(gp_image_compute_stats(img, &s));
    GPT_NEAR(s.y_max, 0.2126 * 0.5 + 0.7152 * 4, 1e-6);
    GPT_NEAR(s.y_min_nonzero, 0.2126 * 1 + 0.7152 * 2 + 0.0722 * 3, 1e-6);
    GPT_NEAR(s.mean_rgb[0], 1.5 / 4, 1e-7);
    GPT_CHECK(s.key > 0 && s.key < s.y_max);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(srgb_curve)
{
    GPT_NEAR(gp_srgb_encode(0.0031308f), 0.04045, 1e-5);
    GPT_NEAR(gp_srgb_encode(0.5f), 0.735357, 1e-5);
    GPT_NEAR(gp_srgb_decode(gp_srgb_encode(0.2f)), 0.2, 1e-6);
    GPT_CHECK(gp_srgb_encode(NAN) == 0.0f && gp_srgb_encode(7.0f) == 1.0f);
}

GP_TEST(primaries_identity)
{
    double m[3][3];
    const float rec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    GPT_CHECK(gp__rgb_to_xyz_matrix(rec709, m));
    /* The known Rec.709 to XYZ matrix (IEC 61966-2-1). */
    GPT_NEAR(m[0][0], 0.4124, 2e-4);
    GPT_NEAR(m[1][1], 0.7152, 2e-4);
    GPT_NEAR(m[2][2], 0.9505, 2e-4);
    const float degenerate[8] = {0.3f, 0.3f, 0.3f, 0.3f, 0.3f, 0.3f, 0.3127f, 0.3290f};
    GPT_CHECK(!gp__rgb_to_xyz_matrix(degenerate, m));
}

GP_TEST(resize)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img, *small, *big;
    GPT_OK(gp_image_create(ctx, 4, 2, &img));
    float *p = gp_image_pixels(img);
    for (int i = 0; i < 24; i++)
        p[i] = (float)(i / 3);
    GPT_OK(gp_image_resize(ctx, img, 2, 1, &small));
    GPT_NEAR(gp_image_pixels(small)[0], (0 + 1 + 4 + 5) / 4.0, 1e-6);
    GPT_OK(gp_image_resize(ctx, img, 8, 4, &big));
    GPT_CHECK(gp_image_width(big) == 8);
    GPT_NEAR(gp_image_pixels(big)[0], 0.0, 1e-6);
    gp_image_destroy(img);
    gp_image_destroy(small);
    gp_image_destroy(big);
    gpt_ctx_destroy(ctx);
}

/* Output structs grow by their size: the library fills only the fields the caller's struct has,
 * and refuses a struct whose size was never set. */
GP_TEST(output_struct_sizes)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 2, 1, &img));
    float *p = gp_image_pixels(img);
    const float v[6] = {1, 2, 3, 4, 5, 6};
    memcpy(p, v, sizeof v);
    gp_image_stats full = GP_IMAGE_STATS_INIT;
    GPT_OK(gp_image_compute_stats(img, &full));
    gp_image_stats older = GP_IMAGE_STATS_INIT;
    older.size = offsetof(gp_image_stats, range_stops);
    older.range_stops = -7;
    GPT_OK(gp_image_compute_stats(img, &older));
    GPT_CHECK(older.size == offsetof(gp_image_stats, range_stops));
    GPT_CHECK(older.key == full.key && older.y_min_nonzero == full.y_min_nonzero);
    GPT_CHECK(older.range_stops == -7); /* past the caller's size: untouched */
    gp_image_stats unset;
    memset(&unset, 0, sizeof unset);
    GPT_CHECK(gp_image_compute_stats(img, &unset) == GP_ERR_INVALID_ARG);
    unset.size = sizeof unset + 8; /* a newer header than this library */
    GPT_CHECK(gp_image_compute_stats(img, &unset) == GP_ERR_INVALID_ARG);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* The versioned initializers give the macros' defaults for the size the program passes. */
GP_TEST(versioned_initializers)
{
    gp_optimize_config macro = GP_OPTIMIZE_INIT, fn;
    memset(&fn, 0x5a, sizeof fn);
    GPT_OK(gp_optimize_config_init(&fn, sizeof fn));
    GPT_CHECK(fn.size == macro.size && fn.method == macro.method &&
              fn.iterations == macro.iterations && fn.exact == macro.exact &&
              fn.init == macro.init && fn.percentile == macro.percentile &&
              fn.neighbours == macro.neighbours && fn.bin_stops == macro.bin_stops);
    gp_viewing_config vm = GP_VIEWING_INIT, vf;
    GPT_OK(gp_viewing_config_init(&vf, sizeof vf));
    GPT_CHECK(vf.frames == vm.frames && vf.half_angle_max_deg == vm.half_angle_max_deg &&
              vf.light_rgb[2] == vm.light_rgb[2] && vf.normalize == vm.normalize &&
              vf.half_angles_auto == vm.half_angles_auto && vf.probe_path == NULL);
    /* an older program's shorter struct: its prefix, and nothing past it */
    gp_separate_config sc;
    memset(&sc, 0x5a, sizeof sc);
    GPT_OK(gp_separate_config_init(&sc, offsetof(gp_separate_config, bits)));
    GPT_CHECK(sc.size == offsetof(gp_separate_config, bits) && sc.intent == 1);
    GPT_CHECK(sc.bits == 0x5a5a5a5a);
    gp_press_params pp, pd;
    gp_press_params_default(&pd);
    GPT_OK(gp_press_params_init(&pp, sizeof pp));
    GPT_CHECK(pp.white_alpha == pd.white_alpha && pp.size == sizeof pp);
    GPT_CHECK(gp_metrics_init(NULL, sizeof(gp_metrics)) == GP_ERR_INVALID_ARG);
    gp_metrics m;
    GPT_CHECK(gp_metrics_init(&m, sizeof(size_t)) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_metrics_init(&m, sizeof m + 1) == GP_ERR_INVALID_ARG);
    GPT_OK(gp_metrics_init(&m, sizeof m));
    GPT_CHECK(m.size == sizeof m && m.frames == 0);
}

/* The one JSON reader (src/core/json_file.c): an object comes back; each failure is one line
 * naming the file and what it is not; allocation failures are clean. */
GP_TEST(json_object_read)
{
    gp_ctx *ctx = gpt_ctx();
    json_object *o;
    static const char good[] = "{\"a\": [1, 2]}\n \t\r\n";
    gpt_write_file(gpt_tmp("good.json"), good, sizeof good - 1);
    GPT_OK(gp__json_read_file(ctx, gpt_tmp("good.json"), "a layout", false, &o));
    GPT_CHECK(json_object_is_type(o, json_type_object));
    json_object_put(o);
    static const struct {
        const char *text, *why;
        bool any;
    } bad[] = {
        {"{\"a\": 1} {\"b\": 2}", "text after the JSON value at byte 9", false},
        {"[1, 2]", "not a layout (not a JSON object)", false},
        {"{\"a\": ", "not a layout (", false},
        {"[1, 2] x", "text after the JSON value at byte 7", true},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        GPT_CHECK(gp__json_parse(ctx, "x/bad.json", "a layout", (const uint8_t *)bad[i].text,
                                 strlen(bad[i].text), bad[i].any, &o) == GP_ERR_BAD_INPUT);
        GPT_CHECK(o == NULL);
        GPT_CHECK_MSG(strstr(gpt_last_message(), "x/bad.json") != NULL &&
                          strstr(gpt_last_message(), bad[i].why) != NULL,
                      "%s -> %s", bad[i].text, gpt_last_message());
    }
    GPT_OK(gp__json_parse(ctx, "v.json", "JSON", (const uint8_t *)"[1]", 3, true, &o));
    GPT_CHECK(json_object_is_type(o, json_type_array));
    json_object_put(o);
    GPT_CHECK(gp__json_read_file(ctx, gpt_tmp("missing.json"), "a layout", false, &o) == GP_ERR_IO);
    GPT_CHECK(strstr(gpt_last_message(), "missing.json") != NULL);
    for (long n = 1; n < 10; n++) {
        gpt_fail_allocation(n);
        gp_status st = gp__json_read_file(ctx, gpt_tmp("good.json"), "a layout", false, &o);
        gpt_fail_allocation(0);
        GPT_CHECK(st == GP_OK || st == GP_ERR_NOMEM);
        json_object_put(o);
        if (st == GP_OK)
            break;
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(status_names), GPT_CASE(version), GPT_CASE(ctx_config),
             GPT_CASE(fail_message), GPT_CASE(alloc_limits), GPT_CASE(image_limits),
             GPT_CASE(repair_and_stats), GPT_CASE(srgb_curve), GPT_CASE(primaries_identity),
             GPT_CASE(resize), GPT_CASE(output_struct_sizes), GPT_CASE(versioned_initializers),
             GPT_CASE(json_object_read))
