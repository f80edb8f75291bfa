/* SPDX-License-Identifier: MIT */
/* glossprint print and eval end to end: outputs, the report, eval reproducing print, errors. */
#include "gptest.h"
#include "image/image.h"

#include <json-c/json.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* A real photograph shrunk to w x h, written as PFM in the case's folder. */
static const char *
small_hdr(const char *name, int w, int h)
{
    gp_ctx *ctx = gpt_ctx();
    char rel[64];
    snprintf(rel, sizeof rel, "hdri/%s.exr", name);
    gp_image *full, *small;
    GPT_OK(gp_image_read(ctx, gpt_data(rel), &full));
    GPT_OK(gp_image_resize(ctx, full, w, h, &small));
    static char path[1024];
    snprintf(path, sizeof path, "%s", gpt_tmp("in.pfm"));
    GPT_OK(gp_image_write(ctx, small, path, NULL));
    gp_image_destroy(full);
    gp_image_destroy(small);
    gpt_ctx_destroy(ctx);
    return path;
}

static json_object *
load_json(const char *path)
{
    json_object *o = json_object_from_file(path);
    GPT_REQUIRE(o != NULL);
    return o;
}

static double
get_number(json_object *root, const char *section, const char *key)
{
    json_object *s, *v;
    GPT_REQUIRE(json_object_object_get_ex(root, section, &s));
    GPT_REQUIRE(json_object_object_get_ex(s, key, &v));
    return json_object_get_double(v);
}

GP_TEST(print_and_eval)
{
    const char *in = small_hdr("courtyard", 48, 24);
    char cmd[4096];
    const char *inks = gpt_tmp("inks.tif");
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --iterations 4 --frames 8 --quiet", in, inks);
    GPT_CHECK_MSG(gpt_cli(cmd) == 0, "%s", gpt_cli_stderr());
    GPT_CHECK(strcmp(gpt_cli_stderr(), "") == 0);
    GPT_REQUIRE(gpt_file_exists(inks));
    const char *report = gpt_tmp("inks.json");
    GPT_REQUIRE(gpt_file_exists(report));
    json_object *r = load_json(report);
    /* the eight sections and the ink map it describes, with the map's digest */
    GPT_CHECK(json_object_object_length(r) == 9);
    json_object *im, *sha;
    GPT_REQUIRE(json_object_object_get_ex(r, "inkmap", &im));
    GPT_REQUIRE(json_object_object_get_ex(im, "sha256", &sha));
    {
        gp_ctx *c = gpt_ctx();
        char hex[GP_SHA256_HEX_SIZE];
        GPT_OK(gp_file_sha256(c, inks, hex));
        GPT_CHECK(strcmp(json_object_get_string(sha), hex) == 0);
        gpt_ctx_destroy(c);
    }
    double rmse = get_number(r, "metrics", "rmse");
    double inv = get_number(r, "metrics", "inversion_rate");
    GPT_CHECK(rmse > 0 && rmse < 1);
    GPT_CHECK(get_number(r, "input", "width") == 48);
    /* eval with print's exposures reproduces print's measures */
    const char *ev = gpt_tmp("eval.json");
    snprintf(cmd, sizeof cmd, "eval '%s' --hdr '%s' --frames 8 --exposures '%s' --report '%s'",
             inks, in, report, ev);
    GPT_CHECK_MSG(gpt_cli(cmd) == 0, "%s", gpt_cli_stderr());
    json_object *e = load_json(ev);
    GPT_NEAR(get_number(e, "metrics", "rmse"), rmse, 1e-12);
    GPT_NEAR(get_number(e, "metrics", "inversion_rate"), inv, 1e-12);
    json_object_put(e);
    /* with fitted exposures, to standard output: no worse */
    snprintf(cmd, sizeof cmd, "eval '%s' --hdr '%s' --frames 8", inks, in);
    GPT_CHECK(gpt_cli(cmd) == 0);
    e = json_tokener_parse(gpt_cli_stdout());
    GPT_REQUIRE(e != NULL);
    GPT_CHECK(get_number(e, "metrics", "rmse") <= rmse + 1e-12);
    json_object_put(e);
    json_object_put(r);
    /* the paper's method, its own report name */
    const char *inks2 = gpt_tmp("paper.tif"), *rep2 = gpt_tmp("paper-report.json");
    snprintf(cmd, sizeof cmd,
             "print '%s' -o '%s' --method paper --iterations 3 --frames 8 --exact --report '%s'",
             in, inks2, rep2);
    GPT_CHECK_MSG(gpt_cli(cmd) == 0, "%s", gpt_cli_stderr());
    r = load_json(rep2);
    json_object *m, *name;
    GPT_REQUIRE(json_object_object_get_ex(r, "method", &m));
    GPT_REQUIRE(json_object_object_get_ex(m, "name", &name));
    GPT_CHECK(strcmp(json_object_get_string(name), "paper") == 0);
    json_object_put(r);
}

GP_TEST(refuses_to_overwrite_input)
{
    const char *in = small_hdr("night", 16, 8);
    struct stat before, after;
    GPT_REQUIRE(stat(in, &before) == 0);
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s'", in, in);
    GPT_CHECK(gpt_cli(cmd) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "overwrite") != NULL);
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --report '%s'", in, gpt_tmp("x.tif"), in);
    GPT_CHECK(gpt_cli(cmd) == 1);
    GPT_REQUIRE(stat(in, &after) == 0);
    GPT_CHECK(before.st_size == after.st_size && before.st_mtime == after.st_mtime);
    GPT_CHECK(!gpt_file_exists(gpt_tmp("x.tif")));
}

GP_TEST(errors)
{
    char cmd[2048];
    GPT_CHECK(gpt_cli("print") == 1);
    GPT_CHECK(gpt_cli("print --help") == 0);
    GPT_CHECK(strstr(gpt_cli_stdout(), "--method") != NULL);
    GPT_CHECK(gpt_cli("eval --help") == 0);
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s'", gpt_tmp("missing.exr"), gpt_tmp("o.tif"));
    GPT_CHECK(gpt_cli(cmd) == 3);
    GPT_CHECK(strstr(gpt_cli_stderr(), "missing.exr") != NULL);
    GPT_CHECK(!gpt_file_exists(gpt_tmp("o.tif")));
    const char *in = small_hdr("sunset", 16, 8);
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --method best", in, gpt_tmp("o.tif"));
    GPT_CHECK(gpt_cli(cmd) == 1);
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --iterations 0", in, gpt_tmp("o.tif"));
    GPT_CHECK(gpt_cli(cmd) == 1);
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --frames 0", in, gpt_tmp("o.tif"));
    GPT_CHECK(gpt_cli(cmd) == 1);
    /* eval: sizes differ without --resize, then with it */
    const char *inks = gpt_tmp("inks.tif");
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --iterations 2 --frames 4 -q", in, inks);
    GPT_REQUIRE(gpt_cli(cmd) == 0);
    const char *big = gpt_tmp("big.pfm");
    gp_ctx *ctx = gpt_ctx();
    gp_image *a, *b;
    GPT_OK(gp_image_read(ctx, in, &a));
    GPT_OK(gp_image_resize(ctx, a, 32, 16, &b));
    GPT_OK(gp_image_write(ctx, b, big, NULL));
    gp_image_destroy(a);
    gp_image_destroy(b);
    gpt_ctx_destroy(ctx);
    snprintf(cmd, sizeof cmd, "eval '%s' --hdr '%s' --frames 4", inks, big);
    GPT_CHECK(gpt_cli(cmd) == 2);
    GPT_CHECK(strstr(gpt_cli_stderr(), "sizes differ") != NULL);
    snprintf(cmd, sizeof cmd, "eval '%s' --hdr '%s' --frames 4 --resize", inks, big);
    GPT_CHECK(gpt_cli(cmd) == 0);
    /* exposures for another number of frames */
    snprintf(cmd, sizeof cmd, "eval '%s' --hdr '%s' --frames 5 --exposures '%s'", inks, in,
             gpt_tmp("inks.json"));
    GPT_CHECK(gpt_cli(cmd) == 2);
    GPT_CHECK(strstr(gpt_cli_stderr(), "4 exposures for 5 frames") != NULL);
    snprintf(cmd, sizeof cmd, "eval '%s' --hdr '%s'", gpt_tmp("nope.tif"), in);
    GPT_CHECK(gpt_cli(cmd) == 3);
    GPT_CHECK(strstr(gpt_cli_stderr(), "nope.tif") != NULL);
}

/* The report's element `key` of array `name` in section `section`. */
static double
get_element(json_object *root, const char *section, const char *name, size_t i)
{
    json_object *s, *a;
    GPT_REQUIRE(json_object_object_get_ex(root, section, &s));
    GPT_REQUIRE(json_object_object_get_ex(s, name, &a));
    GPT_REQUIRE(json_object_is_type(a, json_type_array) && i < json_object_array_length(a));
    return json_object_get_double(json_object_array_get_idx(a, i));
}

static const char *
get_text(json_object *root, const char *section, const char *key)
{
    json_object *s, *v;
    GPT_REQUIRE(json_object_object_get_ex(root, section, &s));
    GPT_REQUIRE(json_object_object_get_ex(s, key, &v));
    return json_object_get_string(v);
}

/* Runs the command, which must succeed. */
static void
run_ok(const char *cmd)
{
    int rc = gpt_cli(cmd);
    GPT_CHECK_MSG(rc == 0, "%s: %d %s", cmd, rc, gpt_cli_stderr());
    GPT_REQUIRE(rc == 0);
}

/* The frames where the press changes: print places them, moves them to where the print shows
 * them and says so, the report lists them, render and eval take them from it, and a listed
 * placement is the user's. */
GP_TEST(frames_where_the_press_changes)
{
    const char *in = small_hdr("courtyard", 64, 32);
    char cmd[4096], inks[1024], report[1024];
    /* copies: gpt_tmp's buffers rotate */
    snprintf(inks, sizeof inks, "%s", gpt_tmp("inks.tif"));
    snprintf(report, sizeof report, "%s", gpt_tmp("inks.json"));
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s'", in, inks);
    run_ok(cmd);
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "frames at their own exposure") != NULL, "%s",
                  gpt_cli_stderr());
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "this press changes between half angles of 4.50") !=
                      NULL,
                  "%s", gpt_cli_stderr());
    json_object *r = load_json(report);
    /* placed from the gamut, then moved to where the print shows each exposure: within the
     * sweep, 1 degree before the placed frames (4.5 to 7) to 3 after */
    GPT_CHECK(strcmp(get_text(r, "viewing", "half_angles"), "where shown") == 0);
    GPT_CHECK(strcmp(get_text(r, "method", "init"), "sweep") == 0);
    const double h0 = get_element(r, "viewing", "half_angles_deg", 0);
    const double h5 = get_element(r, "viewing", "half_angles_deg", 5);
    const double h19 = get_element(r, "viewing", "half_angles_deg", 19);
    GPT_CHECK_MSG(h0 >= 3.5 && h0 < 5.5, "%g", h0);
    GPT_CHECK_MSG(h19 <= 10 && h19 > h5 && h5 > h0, "%g %g", h5, h19);
    GPT_CHECK(get_element(r, "viewing", "press_changes_deg", 1) > h19);
    GPT_CHECK(get_element(r, "viewing", "shown_reach_stops", 0) >
              get_element(r, "viewing", "shown_reach_stops", 1));
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "this print shows exposures from") != NULL, "%s",
                  gpt_cli_stderr());
    /* --keep-frames: the placed frames, and the very same inks */
    char kept[1024];
    snprintf(kept, sizeof kept, "%s", gpt_tmp("kept.tif"));
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --keep-frames --quiet", in, kept);
    run_ok(cmd);
    GPT_CHECK(gpt_same_file(kept, inks));
    json_object *kj = load_json(gpt_tmp("kept.json"));
    GPT_CHECK(strcmp(get_text(kj, "viewing", "half_angles"), "auto") == 0);
    GPT_NEAR(get_element(kj, "viewing", "half_angles_deg", 0), 4.5, 1e-9);
    GPT_NEAR(get_element(kj, "viewing", "half_angles_deg", 19), 7, 1e-9);
    json_object_put(kj);
    /* render finds frame 5 where the report put it */
    snprintf(cmd, sizeof cmd, "render '%s' --frame 5 -o '%s'", inks, gpt_tmp("f5.pfm"));
    run_ok(cmd);
    snprintf(cmd, sizeof cmd, "render '%s' --half-angle %.17g -o '%s'", inks, h5,
             gpt_tmp("h5.pfm"));
    run_ok(cmd);
    GPT_CHECK(gpt_same_file(gpt_tmp("f5.pfm"), gpt_tmp("h5.pfm")));
    /* eval with the report's exposures measures the same frames */
    snprintf(cmd, sizeof cmd, "eval '%s' --hdr '%s' --exposures '%s' --report '%s' --quiet", inks,
             in, report, gpt_tmp("e.json"));
    run_ok(cmd);
    json_object *e = load_json(gpt_tmp("e.json"));
    for (size_t t = 0; t < 20; t++)
        GPT_NEAR(get_element(e, "viewing", "half_angles_deg", t),
                 get_element(r, "viewing", "half_angles_deg", t), 1e-12);
    json_object_put(e);
    json_object_put(r);
    /* a list of the user's */
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --half-angles 5,6,8.5 --quiet", in, inks);
    run_ok(cmd);
    r = load_json(report);
    GPT_CHECK(get_number(r, "viewing", "frames") == 3);
    GPT_CHECK(strcmp(get_text(r, "viewing", "half_angles"), "listed") == 0);
    GPT_NEAR(get_element(r, "viewing", "half_angles_deg", 1), 6, 1e-12);
    GPT_NEAR(get_element(r, "viewing", "half_angles_deg", 2), 8.5, 1e-12);
    json_object_put(r);
    /* even frames, as before */
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --half-angles even --frames 4 --quiet", in, inks);
    run_ok(cmd);
    r = load_json(report);
    GPT_CHECK(strcmp(get_text(r, "viewing", "half_angles"), "even") == 0);
    GPT_NEAR(get_element(r, "viewing", "half_angles_deg", 1), 4.5 + 40.5 / 3, 1e-9);
    json_object_put(r);
    /* a probe on standard input, a pipe, is read once, however many viewings the fit makes
     * (it was read twice: "-: file is empty") */
    const char *fifo = gpt_tmp("probe.fifo");
    GPT_REQUIRE(mkfifo(fifo, 0600) == 0);
    snprintf(cmd, sizeof cmd, "cat '%s' > '%s' &", gpt_data("hdri/courtyard.exr"), fifo);
    GPT_REQUIRE(system(cmd) == 0);
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --probe - --quiet < '%s'", in, inks, fifo);
    run_ok(cmd);
    r = load_json(report);
    GPT_CHECK(strcmp(get_text(r, "viewing", "half_angles"), "where shown") == 0);
    json_object_put(r);
    /* a black image shows no exposure at any angle: its print keeps the placed frames */
    {
        gp_ctx *c = gpt_ctx();
        gp_image *black;
        GPT_OK(gp_image_create(c, 32, 16, &black));
        memset(gp_image_pixels(black), 0, 32 * 16 * 3 * sizeof(float));
        GPT_OK(gp_image_write(c, black, gpt_tmp("black.pfm"), NULL));
        gp_image_destroy(black);
        gpt_ctx_destroy(c);
    }
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --quiet", gpt_tmp("black.pfm"),
             gpt_tmp("black.tif"));
    run_ok(cmd);
    r = load_json(gpt_tmp("black.json"));
    GPT_CHECK(strcmp(get_text(r, "viewing", "half_angles"), "auto") == 0);
    GPT_NEAR(get_element(r, "viewing", "half_angles_deg", 0), 4.5, 1e-9);
    json_object_put(r);
    /* lists that are not one */
    static const char *const bad[] = {"5,4", "5,,6", "5,x", "90", "", "auto,5"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --half-angles '%s' --quiet", in,
                 gpt_tmp("bad.tif"), bad[k]);
        GPT_CHECK_MSG(gpt_cli(cmd) == 1, "--half-angles '%s'", bad[k]);
        GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "--half-angles") != NULL, "%s", gpt_cli_stderr());
        GPT_CHECK(!gpt_file_exists(gpt_tmp("bad.tif")));
    }
}

/* Element i of the array `name` of the report's metrics.seen. */
static double
seen_element(json_object *root, const char *name, size_t i)
{
    json_object *metrics, *seen, *a;
    GPT_REQUIRE(json_object_object_get_ex(root, "metrics", &metrics));
    GPT_REQUIRE(json_object_object_get_ex(metrics, "seen", &seen));
    GPT_REQUIRE(json_object_object_get_ex(seen, name, &a));
    GPT_REQUIRE(json_object_is_type(a, json_type_array) && i < json_object_array_length(a));
    return json_object_get_double(json_object_array_get_idx(a, i));
}

/* What print's report says each frame shows is what eval measures of its ink map: print makes
 * the moved frames' small copies from the sweep's groups of pixels where its samples are every
 * pixel (blocks of 3 x 3 here), eval from the pixels of its pass, in another order. */
GP_TEST(print_shows_what_eval_measures)
{
    const char *in = small_hdr("courtyard", 384, 192);
    const char *inks = gpt_tmp("inks.tif"), *report = gpt_tmp("inks.json");
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --quiet", in, inks);
    run_ok(cmd);
    snprintf(cmd, sizeof cmd, "eval '%s' --hdr '%s' --exposures '%s' --report '%s'", inks, in,
             report, gpt_tmp("e.json"));
    run_ok(cmd);
    json_object *r = load_json(report), *e = load_json(gpt_tmp("e.json"));
    GPT_CHECK(strcmp(get_text(r, "viewing", "half_angles"), "where shown") == 0);
    int shown = 0;
    for (size_t t = 0; t < 20; t++) {
        const double want = seen_element(e, "shown_exposure_per_frame", t);
        GPT_CHECK_MSG(seen_element(r, "shown_exposure_per_frame", t) == want,
                      "frame %zu: print says %g, eval %g", t,
                      seen_element(r, "shown_exposure_per_frame", t), want);
        const double ssim = seen_element(e, "shown_ssim_per_frame", t);
        GPT_NEAR(seen_element(r, "shown_ssim_per_frame", t), ssim, 1e-5);
        shown += ssim > 0.5;
    }
    GPT_CHECK(shown == 20);
    json_object_put(e);
    json_object_put(r);
}

GP_TEST_MAIN(GPT_CASE(print_and_eval), GPT_CASE(refuses_to_overwrite_input), GPT_CASE(errors),
             GPT_CASE(frames_where_the_press_changes), GPT_CASE(print_shows_what_eval_measures))
