/* SPDX-License-Identifier: MIT */
/*
 * The calibration round trip's two private steps (bench/calibration_roundtrip.sh): synthetic
 * photographs of a chart printed on a "true" gamut, and the recovered gamut's appearance error
 * against the truth under the default viewing.
 *
 *   bench_calibration photos CHART.json TRUE.csv OUT_DIR [--photos N] [--scale S] [--half]
 *                     [--close D]
 *   bench_calibration compare TRUE.csv FIT.csv
 *   bench_calibration unchecked CHART.json TRUE.csv GEOM.json PHOTO...
 *
 * `--close D` puts the camera at D page diagonals, each pixel seen from its own direction, the
 * near-mirror photos aimed in turn toward the grid's corners and at its centre (close_halves;
 * --photos up to 24), and writes geometry-distant.json beside geometry.json: the same photos
 * without the focal length. `unchecked` fits the photos without the layout check, which refuses a
 * close camera's photos fitted as a distant rig's, and prints the error against the truth.
 */
#include "calibration/fit_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Half angles of the photographs (degrees): dense near the mirror, as docs/calibration.md
 * advises; the first N are used. */
static const double halves[] = {0,  0.6, 1.3, 2.1, 3,  4.2, 5.6, 7.5, 10,
                                14, 20,  28,  38,  45, 0.3, 1.7, 2.6, 6.5};
/* A close camera's (--close): its mirror is a spot on the chart, so the near ones come five
 * times, aimed in turn toward the grid's corners and at its centre (gp__synth_set.spot_spread
 * 0.3: every patch then has at least 2 photos within 5 degrees of its mirror). */
static const double close_halves[] = {0,   0,   0,   0, 0,   0.8, 0.8, 0.8, 0.8, 0.8, 1.8, 1.8,
                                      1.8, 1.8, 1.8, 3, 4.2, 5.6, 7.5, 10,  14,  20,  28,  38};

static int
usage(void)
{
    fprintf(stderr, "usage: bench_calibration photos CHART.json TRUE.csv OUT_DIR [--photos N] "
                    "[--scale S] [--half] [--close D]\n"
                    "       bench_calibration compare TRUE.csv FIT.csv\n"
                    "       bench_calibration unchecked CHART.json TRUE.csv GEOM.json PHOTO...\n");
    return 1;
}

static int
fail(gp_ctx *ctx)
{
    fprintf(stderr, "bench_calibration: %s\n", gp_ctx_last_error(ctx));
    gp_ctx_destroy(ctx);
    return 2;
}

/* The fitted gamut's appearance against the truth's, as calibration_roundtrip.sh reads it. */
static gp_status
print_comparison(gp_ctx *ctx, const gp_gamut *truth, const gp_gamut *fit)
{
    double median = 0, p95 = 0, worst = 0;
    gp_status st = gp__fit_compare(ctx, truth, fit, &median, &p95, &worst);
    if (st == GP_OK)
        printf("median relative %.2f%%\n95th percentile %.2f%%\nworst %.2f%%\n", 100 * median,
               100 * p95, 100 * worst);
    return st;
}

int
main(int argc, char **argv)
{
    if (argc < 4)
        return usage();
    gp_ctx *ctx;
    gp_ctx_config cc = GP_CTX_CONFIG_INIT;
    if (gp_ctx_create(&cc, &ctx) != GP_OK)
        return 3;
    if (strcmp(argv[1], "photos") == 0 && argc >= 5) {
        gp__synth_set set;
        gp__synth_set_default(&set, halves, 13);
        for (int i = 5; i < argc; i++) {
            if (strcmp(argv[i], "--photos") == 0 && i + 1 < argc)
                set.photos = atoi(argv[++i]);
            else if (strcmp(argv[i], "--scale") == 0 && i + 1 < argc)
                set.scale = atof(argv[++i]);
            else if (strcmp(argv[i], "--half") == 0)
                set.half_float = 1;
            else if (strcmp(argv[i], "--close") == 0 && i + 1 < argc) {
                set.distance = atof(argv[++i]);
                set.half_deg = close_halves;
                set.spot_spread = 0.3;
            } else
                return usage();
        }
        int most = set.distance > 0 ? (int)(sizeof close_halves / sizeof close_halves[0])
                                    : (int)(sizeof halves / sizeof halves[0]);
        if (set.photos < 6 || set.photos > most)
            return usage();
        gp_chart *chart = NULL;
        gp_gamut *truth = NULL;
        gp_status st = gp_chart_layout_read(ctx, argv[2], &chart);
        if (st == GP_OK)
            st = gp_gamut_load(ctx, argv[3], &truth);
        if (st == GP_OK)
            st = gp__synth_chart_photos(ctx, chart, truth, &set, argv[4]);
        gp_chart_destroy(chart);
        gp_gamut_destroy(truth);
        if (st != GP_OK)
            return fail(ctx);
    } else if (strcmp(argv[1], "compare") == 0) {
        gp_gamut *truth = NULL, *fit = NULL;
        gp_status st = gp_gamut_load(ctx, argv[2], &truth);
        if (st == GP_OK)
            st = gp_gamut_load(ctx, argv[3], &fit);
        if (st == GP_OK)
            st = print_comparison(ctx, truth, fit);
        gp_gamut_destroy(truth);
        gp_gamut_destroy(fit);
        if (st != GP_OK)
            return fail(ctx);
    } else if (strcmp(argv[1], "unchecked") == 0 && argc >= 6) {
        int n = argc - 5;
        if (n > GP_FIT_MAX_PHOTOS) {
            gp_ctx_destroy(ctx);
            return usage();
        }
        gp_chart *chart = NULL;
        gp_gamut *truth = NULL;
        gp_fit_result *result = NULL;
        gp_fit_photo photos[GP_FIT_MAX_PHOTOS];
        gp_status st = gp_chart_layout_read(ctx, argv[2], &chart);
        if (st == GP_OK)
            st = gp_gamut_load(ctx, argv[3], &truth);
        if (st == GP_OK)
            st = gp_fit_geometry_read(ctx, argv[4], (const char *const *)argv + 5, n, photos);
        if (st == GP_OK)
            st = gp__fit_run(ctx, chart, photos, n, NULL, false, &result);
        if (st == GP_OK)
            st = print_comparison(ctx, truth, gp_fit_result_gamut(result));
        gp_fit_result_destroy(result);
        gp_chart_destroy(chart);
        gp_gamut_destroy(truth);
        if (st != GP_OK)
            return fail(ctx);
    } else {
        gp_ctx_destroy(ctx);
        return usage();
    }
    gp_ctx_destroy(ctx);
    return 0;
}
