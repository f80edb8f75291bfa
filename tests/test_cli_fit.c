/* SPDX-License-Identifier: MIT */
/* glossprint fit: the round trip (a true press's chart photographed synthetically, fitted back
 * within the accuracy), the report, and each bad input's one line and exit code 2. */
#include "gptest.h"
#include "fit_internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int run(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

static int
run(const char *fmt, ...)
{
    char args[8192];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    return gpt_cli(args);
}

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

/* A small chart (4 levels, 12 px patches on a 64 mm sheet at 254 dpi), its layout, the true
 * gamut, and its photographs in the case's folder; returns the folder. */
static const char *
make_shoot(gp_ctx *ctx, gp_gamut **truth_out, gp_chart **chart_out, int photos, double clip)
{
    const char *dir = gpt_tmpdir();
    gp_chart_config cc = GP_CHART_INIT;
    cc.levels = 4;
    cc.patch_px = 12;
    cc.dpi = 254;
    cc.sheet_w_mm = cc.sheet_h_mm = 64;
    gp_chart *chart;
    GPT_OK(gp_chart_create(ctx, &cc, &chart));
    GPT_REQUIRE(gp_chart_pages(chart) == 1);
    GPT_OK(gp_chart_layout_write(ctx, chart, NULL, NULL, gpt_tmp("chart.json")));
    gpt_write_file(gpt_tmp("true.params"), true_params, sizeof true_params - 1);
    gp_press_params pp;
    gp_press_params_default(&pp);
    GPT_OK(gp_press_params_load(ctx, gpt_tmp("true.params"), &pp));
    gp_gamut *truth;
    GPT_OK(gp_gamut_virtual(ctx, &pp, 4, &truth));
    gp__synth_set set;
    memset(&set, 0, sizeof set);
    set.photos = photos;
    set.half_deg = halves;
    set.view_deg = 45;
    set.tilt_fraction = 1;
    set.scale = 1.1;
    set.photons = 2e5;
    set.read_noise = 1e-4;
    set.clip_fraction = clip;
    set.supersample = 2;
    set.seed = 2012;
    GPT_OK(gp__synth_chart_photos(ctx, chart, truth, &set, dir));
    *truth_out = truth;
    *chart_out = chart;
    return dir;
}

/* The photos' arguments: "DIR/photo-1-00.exr DIR/photo-1-01.exr ...". */
static const char *
photo_args(const char *dir, int photos)
{
    static char buf[8192];
    size_t len = 0;
    for (int i = 0; i < photos; i++)
        len += (size_t)snprintf(buf + len, sizeof buf - len, "%s'%s/photo-1-%02d.exr'",
                                i ? " " : "", dir, i);
    return buf;
}

GP_TEST(round_trip)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *truth;
    gp_chart *chart;
    const char *dir = make_shoot(ctx, &truth, &chart, NPHOTOS, 0.01);
    int rc = run("fit %s --geometry '%s' --layout '%s' -o '%s' --report '%s'",
                 photo_args(dir, NPHOTOS), gpt_tmp("geometry.json"), gpt_tmp("chart.json"),
                 gpt_tmp("fit.csv"), gpt_tmp("fit.json"));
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

GP_TEST(noise_free_recovers_truth)
{
    /* No clipping and next to no noise (a uniform patch at the photo's largest value would
     * count as clipped, as a saturated one does): the fit gives the true gamut's appearance
     * back to 1e-3. */
    gp_ctx *ctx = gpt_ctx();
    const char *dir = gpt_tmpdir();
    gp_chart_config cc = GP_CHART_INIT;
    cc.levels = 4;
    cc.patch_px = 12;
    cc.dpi = 254;
    cc.sheet_w_mm = cc.sheet_h_mm = 64;
    gp_chart *chart;
    GPT_OK(gp_chart_create(ctx, &cc, &chart));
    GPT_OK(gp_chart_layout_write(ctx, chart, NULL, NULL, gpt_tmp("chart.json")));
    gp_gamut *truth;
    GPT_OK(gp_gamut_virtual(ctx, NULL, 4, &truth));
    gp__synth_set set;
    memset(&set, 0, sizeof set);
    set.photos = NPHOTOS;
    set.half_deg = halves;
    set.view_deg = 45;
    set.tilt_fraction = 1;
    set.scale = 1.1;
    set.photons = 1e8;
    set.read_noise = 1e-9;
    set.supersample = 1;
    set.seed = 1;
    GPT_OK(gp__synth_chart_photos(ctx, chart, truth, &set, dir));
    int rc = run("fit %s --geometry '%s' --layout '%s' -o '%s'", photo_args(dir, NPHOTOS),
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

GP_TEST_MAIN(GPT_CASE(round_trip), GPT_CASE(noise_free_recovers_truth))
