/* SPDX-License-Identifier: MIT */
/*
 * The appearance table's speed: the virtual press's 65,536 samples x 20 frames, under the
 * default lighting (directional + uniform ambient) and under a 1024x512 light probe, in both
 * scenarios; the virtual press and the probe's loading are timed apart. Prints the median and
 * best of N runs of each (bench/RESULTS.md).
 *
 *   bench_appearance [PROBE] [N]    default probe: GP_DATA_DIR/hdri/studio.exr, N = 15
 */
#include "glossprint.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define MAX_RUNS 101

static int
compare(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void
report(const char *what, double *t, int n)
{
    qsort(t, (size_t)n, sizeof *t, compare);
    printf("%-44s median %8.1f ms   best %8.1f ms   (%d runs)\n", what, 1e3 * t[n / 2], 1e3 * t[0],
           n);
}

static int
fail(gp_ctx *ctx)
{
    fprintf(stderr, "bench_appearance: %s\n", gp_ctx_last_error(ctx));
    return 1;
}

/* Times gp_appearance_compute for one viewing. */
static int
time_table(gp_ctx *ctx, const gp_gamut *g, const gp_viewing_config *c, const char *what, int n)
{
    double t[MAX_RUNS];
    double t0 = gp_clock_seconds();
    gp_viewing *vw;
    if (gp_viewing_create(ctx, c, &vw) != GP_OK)
        return fail(ctx);
    double load = gp_clock_seconds() - t0;
    if (c->probe_path)
        printf("%-44s %8.1f ms\n", "  (loading and preparing the probe)", 1e3 * load);
    for (int i = 0; i < n; i++) {
        gp_appearance *a;
        double s = gp_clock_seconds();
        if (gp_appearance_compute(ctx, g, vw, &a) != GP_OK)
            return fail(ctx);
        t[i] = gp_clock_seconds() - s;
        gp_appearance_destroy(a);
    }
    report(what, t, n);
    gp_viewing_destroy(vw);
    return 0;
}

int
main(int argc, char **argv)
{
    const char *probe = argc > 1 ? argv[1] : GP_DATA_DIR "/hdri/studio.exr";
    int n = argc > 2 ? atoi(argv[2]) : 15;
    if (n < 1 || n > MAX_RUNS)
        n = 15;
    gp_ctx *ctx;
    if (gp_ctx_create(NULL, &ctx) != GP_OK)
        return 1;
    double t[MAX_RUNS];
    gp_gamut *g = NULL;
    for (int i = 0; i < n; i++) {
        gp_gamut_destroy(g);
        double s = gp_clock_seconds();
        if (gp_gamut_virtual(ctx, NULL, 16, &g) != GP_OK)
            return fail(ctx);
        t[i] = gp_clock_seconds() - s;
    }
    printf("%zu samples x 20 frames\n", gp_gamut_sample_count(g));
    report("virtual press, 16 levels", t, n);
    gp_viewing_config c = GP_VIEWING_INIT;
    int rc = time_table(ctx, g, &c, "table, default lighting (light)", n);
    c.scenario = GP_SCENARIO_TILT;
    rc |= time_table(ctx, g, &c, "table, default lighting (tilt)", n);
    c = (gp_viewing_config)GP_VIEWING_INIT;
    c.probe_path = probe;
    rc |= time_table(ctx, g, &c, "table, probe + light (light)", n);
    c.scenario = GP_SCENARIO_TILT;
    rc |= time_table(ctx, g, &c, "table, probe + light (tilt)", n);
    gp_gamut_destroy(g);
    gp_ctx_destroy(ctx);
    return rc;
}
