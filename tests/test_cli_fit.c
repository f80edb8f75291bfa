/* SPDX-License-Identifier: MIT */
/* glossprint fit: the round trip (a true press's chart photographed synthetically, fitted back
 * within the accuracy), the report, and each bad input's one line and exit code 2. */
#include "gptest.h"
#include "calibration/fit_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The error output is exactly one line. */
static bool
one_line(const char *s)
{
    const char *nl = strchr(s, '\n');
    return nl && nl[1] == '\0';
}

/* The true press: not the default (a rougher metal, a rougher and greyer white). */
static const char true_params[] = "substrate_alpha = 0.06\n"
                                  "substrate_rho_s = 0.85, 0.86, 0.88\n"
                                  "white_alpha = 0.28\n"
                                  "white_rho_d = 0.64\n"
                                  "white_rho_s = 0.06\n";

/* The half angles of the photographs: dense near the mirror, as docs/calibration.md says. */
static const double halves[] = {0, 0.6, 1.3, 2.1, 3, 4.2, 5.6, 7.5, 10, 14, 20, 28, 38};
#define NPHOTOS ((int)(sizeof halves / sizeof halves[0]))

/* What a case photographs. */
typedef struct shoot {
    bool default_press; /* the default press's gamut, else true_params's */
    bool clean;         /* next to no noise, no clipping */
    double sheet_mm;    /* the square sheet (64: one page; 45: two) */
    const double *half; /* the photos' half angles, per page */
    int photos;
    double distance; /* a close camera at this many page diagonals (0: a distant one) */
} shoot;

/* Seven photos a page, the fewest the cases that need many runs get by with. */
static const double seven[] = {0, 0.8, 2, 4, 8, 16, 30};

static const shoot NOISY = {false, false, 64, halves, NPHOTOS, 0};
static const shoot SEVEN = {false, false, 64, seven, 7, 0};
static const shoot TWO_PAGES = {false, false, 45, seven, 7, 0};
/* An A4 chart shot from 50 cm is 1.37 of its diagonals away. */
static const shoot CLOSE = {false, false, 64, halves, NPHOTOS, 1.3};

/* A small chart (4 levels, 12 px patches at 254 dpi), its layout, the true gamut and its
 * photographs in the case's folder; returns the folder. */
static const char *
make_shoot(gp_ctx *ctx, gp_gamut **truth_out, gp_chart **chart_out, const shoot *sh)
{
    const char *dir = gpt_tmpdir();
    gp_chart_config cc = GP_CHART_INIT;
    cc.levels = 4;
    cc.patch_px = 12;
    cc.dpi = 254;
    cc.sheet_w_mm = cc.sheet_h_mm = sh->sheet_mm;
    gp_chart *chart;
    GPT_OK(gp_chart_create(ctx, &cc, &chart));
    GPT_OK(gp_chart_layout_write(ctx, chart, NULL, NULL, gpt_tmp("chart.json")));
    gpt_write_file(gpt_tmp("true.params"), true_params, sizeof true_params - 1);
    gp_press_params pp;
    gp_press_params_default(&pp);
    if (!sh->default_press)
        GPT_OK(gp_press_params_load(ctx, gpt_tmp("true.params"), &pp));
    gp_gamut *truth;
    GPT_OK(gp_gamut_virtual(ctx, &pp, 4, &truth));
    gp__synth_set set;
    gp__synth_set_default(&set, sh->half, sh->photos);
    set.distance = sh->distance;
    if (sh->clean) {
        /* A uniform patch at the photo's largest value counts as clipped, as a saturated one
         * does: a trace of noise keeps the bare metal's pixels apart. */
        set.photons = 1e8;
        set.read_noise = 1e-9;
        set.clip_fraction = 0;
        set.supersample = 1;
    }
    GPT_OK(gp__synth_chart_photos(ctx, chart, truth, &set, dir));
    *truth_out = truth;
    *chart_out = chart;
    return dir;
}

/* The photos' arguments: "DIR/photo-1-00.exr DIR/photo-1-01.exr ..." for pages `first` to
 * `last`. Borrowed: valid until the next call. */
static const char *
photo_args(const char *dir, int first, int last, int photos)
{
    static char buf[8192];
    size_t len = 0;
    for (int p = first; p <= last; p++)
        for (int i = 0; i < photos; i++)
            len += (size_t)snprintf(buf + len, sizeof buf - len, "%s'%s/photo-%d-%02d.exr'",
                                    len ? " " : "", dir, p, i);
    return buf;
}

GP_TEST(round_trip)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *truth;
    gp_chart *chart;
    const char *dir = make_shoot(ctx, &truth, &chart, &NOISY);
    int rc = gpt_clif("fit %s --geometry '%s' --layout '%s' -o '%s' --report '%s'",
                      photo_args(dir, 1, 1, NPHOTOS), gpt_tmp("geometry.json"),
                      gpt_tmp("chart.json"), gpt_tmp("fit.csv"), gpt_tmp("fit.json"));
    GPT_REQUIRE(rc == 0 || (fprintf(stderr, "%s", gpt_cli_stderr()), false));
    gp_gamut *fit;
    GPT_OK(gp_gamut_load(ctx, gpt_tmp("fit.csv"), &fit));
    double median, p95, worst;
    GPT_OK(gp__fit_compare(ctx, truth, fit, &median, &p95, &worst));
    printf("round trip: median relative %.2f%%, 95th percentile %.2f%%, worst %.2f%%\n",
           100 * median, 100 * p95, 100 * worst);
    /* The targets: 3% median, 10% at the 95th percentile. */
    GPT_CHECK_MSG(median < 0.03, "median %.4f", median);
    GPT_CHECK_MSG(p95 < 0.10, "95th percentile %.4f", p95);
    /* The report: every photo used, the clipped pixels counted, the residuals near the noise. */
    char *json;
    size_t size;
    GPT_OK(gp_file_read(ctx, gpt_tmp("fit.json"), 0, &json, &size));
    GPT_CHECK(strstr(json, "\"photos_used\": 13") != NULL);
    GPT_CHECK(strstr(json, "\"samples_clipped\": 0,") == NULL);
    GPT_CHECK(strstr(json, "\"half_angles_deg\": [0.000, 0.600") != NULL);
    GPT_CHECK(strstr(json, "\"separation\": null") != NULL);
    gp_file_free(ctx, json);
    gp_gamut_destroy(fit);
    gp_gamut_destroy(truth);
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

static void check_refused(const char *args, const char *file, const char *reason);

/* Fits the photos of `dir` with the geometry file `geo`; the appearance error against the
 * truth out. */
static void
fit_and_compare(gp_ctx *ctx, const gp_gamut *truth, const char *dir, const char *geo,
                const char *label, double *median, double *p95)
{
    int rc = gpt_clif("fit %s --geometry '%s' --layout '%s' -o '%s' --report '%s'",
                      photo_args(dir, 1, 1, NPHOTOS), geo, gpt_tmp("chart.json"),
                      gpt_tmp("fit.csv"), gpt_tmp("fit.json"));
    GPT_REQUIRE(rc == 0 || (fprintf(stderr, "%s", gpt_cli_stderr()), false));
    gp_gamut *fit;
    GPT_OK(gp_gamut_load(ctx, gpt_tmp("fit.csv"), &fit));
    double worst;
    GPT_OK(gp__fit_compare(ctx, truth, fit, median, p95, &worst));
    printf("%s: median relative %.2f%%, 95th percentile %.2f%%, worst %.2f%%\n", label,
           100 * *median, 100 * *p95, 100 * worst);
    gp_gamut_destroy(fit);
}

GP_TEST(close_camera)
{
    /* A camera at 1.3 page diagonals sees the view direction change by about 20 degrees across
     * the page: with the focal length the pose gives each patch its own, and the fit meets the
     * issue's targets; the same photos taken for a distant rig's are measurably worse. */
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *truth;
    gp_chart *chart;
    const char *dir = make_shoot(ctx, &truth, &chart, &CLOSE);
    double median, p95, far_median, far_p95;
    fit_and_compare(ctx, truth, dir, gpt_tmp("geometry.json"), "close camera, its pose", &median,
                    &p95);
    GPT_CHECK_MSG(median < 0.03, "median %.4f", median);
    GPT_CHECK_MSG(p95 < 0.10, "95th percentile %.4f", p95);
    char *json;
    size_t size;
    GPT_OK(gp_file_read(ctx, gpt_tmp("fit.json"), 0, &json, &size));
    GPT_CHECK(strstr(json, "\"view_model\": \"pose\"") != NULL);
    GPT_CHECK(strstr(json, "\"view_model\": \"distant\"") == NULL);
    GPT_CHECK(strstr(json, "\"half_angle_range_deg\": [") != NULL);
    gp_file_free(ctx, json);
    /* A camera direction that the pose contradicts (the first photo's set 25 degrees off) is
     * refused, naming the photo. */
    char *geo;
    GPT_OK(gp_file_read(ctx, gpt_tmp("geometry.json"), 0, &geo, &size));
    char *cam = strstr(geo, "\"camera\": [");
    GPT_REQUIRE(cam != NULL);
    char *end = strchr(cam, ']');
    GPT_REQUIRE(end != NULL);
    char wrong[16384];
    snprintf(wrong, sizeof wrong, "%.*s\"camera\": [0.34202, 0, 0.93969%s", (int)(cam - geo), geo,
             end);
    gp_file_free(ctx, geo);
    gpt_write_file(gpt_tmp("geometry-wrong.json"), wrong, strlen(wrong));
    char args[16384];
    snprintf(args, sizeof args, "fit %s --geometry '%s' --layout '%s' -o '%s'",
             photo_args(dir, 1, 1, NPHOTOS), gpt_tmp("geometry-wrong.json"), gpt_tmp("chart.json"),
             gpt_tmp("fit.csv"));
    remove(gpt_tmp("fit.csv"));
    check_refused(args, "photo-1-00.exr", "degrees from the geometry file's camera direction");
    /* As a distant rig, the metal's patch and its blocks, seen from directions apart, look
     * unlike: the command refuses the layout, and says why it may be. */
    snprintf(args, sizeof args, "fit %s --geometry '%s' --layout '%s' -o '%s'",
             photo_args(dir, 1, 1, NPHOTOS), gpt_tmp("geometry-distant.json"),
             gpt_tmp("chart.json"), gpt_tmp("fit.csv"));
    remove(gpt_tmp("fit.csv"));
    check_refused(args, "chart.json", "do the photos need their focal length");
    /* Fitted anyway, without that check: measurably worse. */
    const char *paths[NPHOTOS];
    char names[NPHOTOS][64];
    for (int i = 0; i < NPHOTOS; i++) {
        snprintf(names[i], sizeof names[i], "%s/photo-1-%02d.exr", dir, i);
        paths[i] = names[i];
    }
    gp_fit_photo photos[NPHOTOS];
    GPT_OK(gp_fit_geometry_read(ctx, gpt_tmp("geometry-distant.json"), paths, NPHOTOS, photos));
    gp_fit_config config = GP_FIT_INIT;
    gp_fit_result *result;
    /* With the pose, the mirror is a spot on the chart: asked for 2 photos within 1 degree of
     * it, the patches at the chart's ends have fewer, and the page's are named. */
    gp_fit_photo posed[NPHOTOS];
    GPT_OK(gp_fit_geometry_read(ctx, gpt_tmp("geometry.json"), paths, NPHOTOS, posed));
    config.mirror_deg = 1.0;
    GPT_CHECK(gp_fit_run(ctx, chart, posed, NPHOTOS, &config, &result) == GP_ERR_BAD_INPUT);
    GPT_CHECK_MSG(strstr(gpt_last_message(), "patches (the first at") != NULL &&
                      strstr(gpt_last_message(), "within 1 degrees of the mirror in fewer than 2 "
                                                 "photographs") != NULL,
                  "%s", gpt_last_message());
    config.mirror_deg = 5.0;
    GPT_OK(gp__fit_run(ctx, chart, photos, NPHOTOS, &config, false, &result));
    double worst;
    GPT_OK(gp__fit_compare(ctx, truth, gp_fit_result_gamut(result), &far_median, &far_p95, &worst));
    printf("close camera, fitted as a distant rig: median relative %.2f%%, 95th percentile "
           "%.2f%%, worst %.2f%%\n",
           100 * far_median, 100 * far_p95, 100 * worst);
    gp_fit_result_destroy(result);
    GPT_CHECK_MSG(far_p95 > 1.5 * p95 && far_median > median,
                  "distant rig: median %.4f, 95th %.4f; pose: %.4f, %.4f", far_median, far_p95,
                  median, p95);
    gp_gamut_destroy(truth);
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

GP_TEST(noise_free_recovers_truth)
{
    /* No clipping and next to no noise: the fit gives the true gamut's appearance back to
     * 1e-3. */
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *truth;
    gp_chart *chart;
    const shoot clean = {true, true, 64, halves, NPHOTOS, 0};
    const char *dir = make_shoot(ctx, &truth, &chart, &clean);
    int rc =
        gpt_clif("fit %s --geometry '%s' --layout '%s' -o '%s'", photo_args(dir, 1, 1, NPHOTOS),
                 gpt_tmp("geometry.json"), gpt_tmp("chart.json"), gpt_tmp("fit.csv"));
    GPT_REQUIRE(rc == 0 || (fprintf(stderr, "%s", gpt_cli_stderr()), false));
    gp_gamut *fit;
    GPT_OK(gp_gamut_load(ctx, gpt_tmp("fit.csv"), &fit));
    double median, p95, worst;
    GPT_OK(gp__fit_compare(ctx, truth, fit, &median, &p95, &worst));
    GPT_CHECK_MSG(worst < 1e-3, "worst %.5f (median %.5f)", worst, median);
    gp_gamut_destroy(fit);
    gp_gamut_destroy(truth);
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

/* The bad inputs: one line naming the file and the reason, exit code 2, no output left. */
static void
check_refused(const char *args, const char *file, const char *reason)
{
    int rc = gpt_cli(args);
    GPT_CHECK_MSG(rc == 2, "exit %d: %s", rc, gpt_cli_stderr());
    GPT_CHECK_MSG(one_line(gpt_cli_stderr()), "%s", gpt_cli_stderr());
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), file) != NULL, "%s", gpt_cli_stderr());
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), reason) != NULL, "%s", gpt_cli_stderr());
    GPT_CHECK(!gpt_file_exists(gpt_tmp("fit.csv")));
}

GP_TEST(bad_inputs)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *truth;
    gp_chart *chart;
    const char *dir = make_shoot(ctx, &truth, &chart, &NOISY);
    static char args[16384], photos[8192];
    snprintf(photos, sizeof photos, "%s", photo_args(dir, 1, 1, NPHOTOS));
    char geometry[1024], layout[1024], out[1024];
    snprintf(geometry, sizeof geometry, "%s", gpt_tmp("geometry.json"));
    snprintf(layout, sizeof layout, "%s", gpt_tmp("chart.json"));
    snprintf(out, sizeof out, "%s", gpt_tmp("fit.csv"));

    /* Fewer photos than a page needs: how many more, and where. */
    snprintf(args, sizeof args, "fit %s --geometry '%s' --layout '%s' -o '%s'",
             photo_args(dir, 1, 1, 4), geometry, layout, out);
    check_refused(args, "fit.csv", "page 1 of the chart is in 4 photographs, 6 needed: 2 more");

    /* A photograph of something else, named. */
    gp_image *other;
    GPT_OK(gp_image_create(ctx, 200, 150, &other));
    float *px = gp_image_pixels(other);
    for (size_t i = 0; i < (size_t)200 * 150 * 3; i++)
        px[i] = (float)(0.2 + 0.1 * sin((double)i * 0.01));
    GPT_OK(gp_image_write(ctx, other, gpt_tmp("holiday.exr"), NULL));
    gp_image_destroy(other);
    snprintf(args, sizeof args, "fit %s '%s' --geometry '%s' --layout '%s' -o '%s'", photos,
             gpt_tmp("holiday.exr"), geometry, layout, out);
    /* (Its geometry entry is missing: the geometry file is checked first.) */
    check_refused(args, "geometry.json", "no entry for the photograph");
    char geo2[1024];
    snprintf(geo2, sizeof geo2, "%s", gpt_tmp("geometry2.json"));
    static const char holiday_geo[] = "{\"photos\": [{\"file\": \"holiday.exr\", \"scenario\": "
                                      "\"light\", \"half_angle_deg\": 3}]}";
    gpt_write_file(geo2, holiday_geo, sizeof holiday_geo - 1);
    snprintf(args, sizeof args, "fit '%s' --geometry '%s' --layout '%s' -o '%s'",
             gpt_tmp("holiday.exr"), geo2, layout, out);
    check_refused(args, "holiday.exr", "0 of the chart's markers found, 3 needed");

    /* A geometry entry that is not one. */
    static const char bad_geo[] = "{\"photos\": [{\"file\": \"holiday.exr\", \"light\": [0, 1]}]}";
    gpt_write_file(geo2, bad_geo, sizeof bad_geo - 1);
    check_refused(args, "geometry2.json", "\"light\" is not 3 numbers with z > 0");

    /* The layout of another chart (3 levels on the same sheet: the same markers). */
    gp_chart_config c3 = *gp_chart_get_config(chart);
    c3.levels = 3;
    gp_chart *other_chart;
    GPT_OK(gp_chart_create(ctx, &c3, &other_chart));
    GPT_OK(gp_chart_layout_write(ctx, other_chart, NULL, NULL, gpt_tmp("chart3.json")));
    gp_chart_destroy(other_chart);
    snprintf(args, sizeof args, "fit %s --geometry '%s' --layout '%s' -o '%s'", photos, geometry,
             gpt_tmp("chart3.json"), out);
    check_refused(args, "chart3.json", "is this the layout of the chart photographed");

    /* A clipped photo at the mirror: the saturated patches are named. */
    gp_image *mirror;
    char first[1024];
    snprintf(first, sizeof first, "%s/photo-1-00.exr", dir);
    GPT_OK(gp_image_read(ctx, first, &mirror));
    px = gp_image_pixels(mirror);
    size_t n = (size_t)gp_image_width(mirror) * (size_t)gp_image_height(mirror) * 3;
    float top = 0;
    for (size_t i = 0; i < n; i++)
        top = px[i] > top ? px[i] : top;
    for (size_t i = 0; i < n; i++)
        px[i] = px[i] > 0.05f * top ? 0.05f * top : px[i];
    GPT_OK(gp_image_write(ctx, mirror, first, NULL));
    gp_image_destroy(mirror);
    snprintf(args, sizeof args, "fit %s --geometry '%s' --layout '%s' -o '%s'", photos, geometry,
             layout, out);
    check_refused(args, "photo-1-00.exr", "patches saturate");
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), ": r=0 g=0 b=170 w=0, r=0 g=0 b=255 w=0, ") != NULL,
                  "%s", gpt_cli_stderr());

    /* Usage errors: exit 1. */
    GPT_CHECK(gpt_clif("fit --geometry '%s' -o '%s'", geometry, out) == 1);
    GPT_CHECK(gpt_clif("fit %s -o '%s'", photos, out) == 1);
    GPT_CHECK(gpt_clif("fit %s --geometry '%s'", photos, geometry) == 1);
    gp_gamut_destroy(truth);
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

GP_TEST(two_pages)
{
    /* A chart on two pages, 7 photos of each: every photo's page is found from its markers,
     * and every combination is fitted from its own page's photos. */
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *truth;
    gp_chart *chart;
    const char *dir = make_shoot(ctx, &truth, &chart, &TWO_PAGES);
    GPT_REQUIRE(gp_chart_pages(chart) == 2);
    int rc = gpt_clif("fit %s --geometry '%s' --layout '%s' -o '%s' --report '%s'",
                      photo_args(dir, 1, 2, 7), gpt_tmp("geometry.json"), gpt_tmp("chart.json"),
                      gpt_tmp("fit.csv"), gpt_tmp("fit.json"));
    GPT_REQUIRE(rc == 0 || (fprintf(stderr, "%s", gpt_cli_stderr()), false));
    gp_gamut *fit;
    GPT_OK(gp_gamut_load(ctx, gpt_tmp("fit.csv"), &fit));
    double median, p95, worst;
    GPT_OK(gp__fit_compare(ctx, truth, fit, &median, &p95, &worst));
    GPT_CHECK_MSG(median < 0.03 && p95 < 0.10, "median %.4f, 95th percentile %.4f", median, p95);
    char *json;
    size_t size;
    GPT_OK(gp_file_read(ctx, gpt_tmp("fit.json"), 0, &json, &size));
    GPT_CHECK(strstr(json, "photo-2-06.exr\", \"page\": 2,") != NULL);
    GPT_CHECK(strstr(json, "photo-1-06.exr\", \"page\": 1,") != NULL);
    gp_file_free(ctx, json);
    /* Page 2's photos alone leave page 1 without any. */
    static char args[16384];
    snprintf(args, sizeof args, "fit %s --geometry '%s' --layout '%s' -o '%s'",
             photo_args(dir, 2, 2, 7), gpt_tmp("geometry.json"), gpt_tmp("chart.json"),
             gpt_tmp("fit2.csv"));
    GPT_CHECK(gpt_cli(args) == 2);
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "page 1 of the chart is in 0 photographs, 6 needed") !=
                      NULL,
                  "%s", gpt_cli_stderr());
    gp_gamut_destroy(fit);
    gp_gamut_destroy(truth);
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

GP_TEST(allocation_failures)
{
    /* gp_fit_run and the report with the Nth allocation failing, N spread over all a run
     * makes: each ends with GP_ERR_NOMEM (or GP_ERR_LIMIT), reported, and leaks nothing. */
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *truth;
    gp_chart *chart;
    const char *dir = make_shoot(ctx, &truth, &chart, &SEVEN);
    const char *paths[7];
    char names[7][1024];
    for (int i = 0; i < 7; i++) {
        snprintf(names[i], sizeof names[i], "%s/photo-1-%02d.exr", dir, i);
        paths[i] = names[i];
    }
    gp_fit_photo photos[7];
    GPT_OK(gp_fit_geometry_read(ctx, gpt_tmp("geometry.json"), paths, 7, photos));
    long before = gpt_allocation_count();
    gp_fit_result *r;
    GPT_OK(gp_fit_run(ctx, chart, photos, 7, NULL, &r));
    GPT_OK(gp_fit_report_write(ctx, r, gpt_tmp("chart.json"), gpt_tmp("fit.json")));
    gp_fit_result_destroy(r);
    long total = gpt_allocation_count() - before;
    GPT_REQUIRE(total > 10);
    printf("%ld allocations in a fit and its report\n", total);
    long step = total / 12 > 1 ? total / 12 : 1;
    for (long n = 1; n <= total; n += step) {
        gpt_fail_allocation(n);
        gp_status st = gp_fit_run(ctx, chart, photos, 7, NULL, &r);
        if (st == GP_OK) {
            st = gp_fit_report_write(ctx, r, gpt_tmp("chart.json"), gpt_tmp("fit.json"));
            gp_fit_result_destroy(r);
        } else {
            GPT_CHECK(r == NULL);
        }
        gpt_fail_allocation(0);
        GPT_CHECK_MSG(st == GP_ERR_NOMEM || st == GP_ERR_LIMIT, "allocation %ld of %ld: %s", n,
                      total, gp_status_name(st));
        GPT_CHECK(*gp_ctx_last_error(ctx) != '\0');
        gp_ctx_clear_error(ctx);
    }
    gp_gamut_destroy(truth);
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

/* A job separated with other settings than the chart its gamut was measured on is warned of,
 * by print --separate and by separate, naming each setting that differs; the chart's own
 * settings and a gamut without a fit report are not. */
GP_TEST(separation_unlike_the_charts_is_warned)
{
    if (!gpt_file_exists(GP_SEPARATE_DEFAULT_PRESS_PROFILE))
        gpt_skip(GP_SEPARATE_DEFAULT_PRESS_PROFILE " is missing (apt-get install libgs-common)");
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "sunset", 32, 16);
    char in[512], gamut[512], fit[512], inks[512], job[512];
    snprintf(in, sizeof in, "%s", gpt_tmp("in.pfm"));
    snprintf(gamut, sizeof gamut, "%s", gpt_tmp("press.csv"));
    snprintf(fit, sizeof fit, "%s", gpt_tmp("press.json"));
    snprintf(inks, sizeof inks, "%s", gpt_tmp("p.tif"));
    snprintf(job, sizeof job, "%s", gpt_tmp("j.pdf"));
    GPT_OK(gp_image_write(ctx, img, in, NULL));
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
    GPT_REQUIRE(gpt_clif("gamut virtual -o '%s' --levels 2 -q", gamut) == 0);
    static const char other[] =
        "{\"separation\": {\"press_profile\": \"/srv/shop/other.icc\", \"ink_profile\": "
        "\"sRGB (built in)\", \"intent\": 0, \"black_point_compensation\": true, "
        "\"tac_percent\": 0, \"bits\": 8, \"dpi\": 700, \"white_name\": \"White\"}}";
    gpt_write_file(fit, other, sizeof other - 1);
    GPT_CHECK(gpt_clif("print '%s' -o '%s' --gamut '%s' --separate '%s' --frames 4 --iterations 1",
                       in, inks, gamut, job) == 0);
    const char *err = gpt_cli_stderr();
    GPT_CHECK_MSG(strstr(err, "measured on a chart separated with other settings") &&
                      strstr(err, "press profile /srv/shop/other.icc") &&
                      strstr(err, "intent 0 (this job: 1)") && !strstr(err, "black-point"),
                  "%s", err);
    GPT_CHECK(gpt_clif("separate '%s' -o '%s' --intent perceptual", inks, gpt_tmp("s.pdf")) == 0);
    err = gpt_cli_stderr();
    GPT_CHECK_MSG(strstr(err, "press profile /srv/shop/other.icc") && !strstr(err, "intent"), "%s",
                  err);
    /* the chart's own settings: nothing said */
    static const char same[] =
        "{\"separation\": {\"press_profile\": \"" GP_SEPARATE_DEFAULT_PRESS_PROFILE
        "\", \"ink_profile\": \"sRGB (built in)\", \"intent\": 1, "
        "\"black_point_compensation\": true, \"tac_percent\": 0, \"bits\": 8, \"dpi\": "
        "700, \"white_name\": \"White\"}}";
    gpt_write_file(fit, same, sizeof same - 1);
    GPT_CHECK(gpt_clif("separate '%s' -o '%s'", inks, gpt_tmp("s.pdf")) == 0);
    GPT_CHECK_MSG(!strstr(gpt_cli_stderr(), "other settings"), "%s", gpt_cli_stderr());
    /* a gamut without a fit report (measured elsewhere): nothing said */
    GPT_REQUIRE(unlink(fit) == 0);
    GPT_CHECK(gpt_clif("print '%s' -o '%s' --gamut '%s' --separate '%s' --frames 4 --iterations 1",
                       in, inks, gamut, job) == 0);
    GPT_CHECK_MSG(!strstr(gpt_cli_stderr(), "other settings"), "%s", gpt_cli_stderr());
}

GP_TEST_MAIN(GPT_CASE(separation_unlike_the_charts_is_warned), GPT_CASE(round_trip),
             GPT_CASE(close_camera), GPT_CASE(noise_free_recovers_truth), GPT_CASE(bad_inputs),
             GPT_CASE(two_pages), GPT_CASE(allocation_failures))
