/* SPDX-License-Identifier: MIT */
/*
 * Benchmark of seeing the print: the bundled photograph (data/courtyard.exr, read from
 * the shared data, or the
 * image given) printed by gp_optimize on the 16^4 virtual press, T = 20, then every frame
 * rendered, one frame at any half angle (its own appearance table included), the side-by-side
 * composition of every frame, the animated WebP (lossy and lossless) and the HTML report.
 * Prints one line per stage: best wall time of `repeat` runs.
 *
 * usage: bench_render [--repeat N] [--threads N] [IMAGE]
 */
#include "glossprint.h"
#include "image/image.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static long
file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

#define CHECK(expr)                                                                                \
    do {                                                                                           \
        if ((expr) != GP_OK) {                                                                     \
            fprintf(stderr, "bench_render: %s: %s\n", #expr, gp_ctx_last_error(ctx));              \
            return 1;                                                                              \
        }                                                                                          \
    } while (0)

int
main(int argc, char **argv)
{
    const char *path = GP_DATA_DIR "/hdri/courtyard.exr"; /* the same file as data/ */
    int repeat = 3, threads = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--repeat") == 0 && i + 1 < argc)
            repeat = atoi(argv[++i]);
        else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
            threads = atoi(argv[++i]);
        else
            path = argv[i];
    }
    gp_ctx_config cc = GP_CTX_CONFIG_INIT;
    cc.threads = threads;
    gp_ctx *ctx;
    if (gp_ctx_create(&cc, &ctx) != GP_OK)
        return 1;
    gp_image *img;
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    gp_solution *sol;
    gp_viewing_config vc = GP_VIEWING_INIT;
    gp_optimize_config oc = GP_OPTIMIZE_INIT;
    CHECK(gp_image_read(ctx, path, &img));
    CHECK(gp_gamut_virtual(ctx, NULL, 16, &g));
    CHECK(gp_viewing_create(ctx, &vc, &v));
    CHECK(gp_appearance_compute(ctx, g, v, &a));
    CHECK(gp_optimize(ctx, img, g, a, &oc, &sol));
    const gp_inkmap *inks = gp_solution_inkmap(sol);
    const int T = gp_appearance_frames(a);
    char dir[] = "/tmp/bench_render-XXXXXX";
    if (!mkdtemp(dir))
        return 1;
    char webp[64], html[64];
    snprintf(webp, sizeof webp, "%s/sweep.webp", dir);
    snprintf(html, sizeof html, "%s/report.html", dir);
    printf("bench_render: %s, %d x %d, %d frames, 16^4 virtual press, %d threads\n", path,
           gp_image_width(img), gp_image_height(img), T, threads);
    double best[7];
    for (int s = 0; s < 7; s++)
        best[s] = 1e30;
    long webp_lossy = 0, webp_lossless = 0, html_bytes = 0;
    for (int r = 0; r < repeat; r++) {
        gp_image *frames[256], *one, *shown[256];
        double t0 = gp_clock_seconds();
        CHECK(gp_render_frames(ctx, g, a, inks, NULL, frames));
        double t1 = gp_clock_seconds();
        gp_viewing_config c1 = vc;
        c1.frames = 1;
        c1.half_angle_min_deg = c1.half_angle_max_deg = 3.3;
        gp_viewing *v1;
        gp_appearance *a1;
        CHECK(gp_viewing_create(ctx, &c1, &v1));
        CHECK(gp_appearance_compute(ctx, g, v1, &a1));
        CHECK(gp_render_frame(ctx, g, a1, inks, 0, gp_render_gain(a1, 0, a, vc.normalize), &one));
        double t2 = gp_clock_seconds();
        for (int t = 0; t < T; t++) {
            gp_image *target;
            CHECK(gp_render_target(ctx, img, gp_solution_key(sol), gp_solution_exposures(sol)[t],
                                   &target));
            CHECK(gp_render_compose(ctx, target, frames[t], NULL, &shown[t]));
            gp_image_destroy(target);
        }
        double t3 = gp_clock_seconds();
        gp_animation_options ao = GP_ANIMATION_INIT;
        CHECK(gp_animation_write(ctx, (const gp_image *const *)frames, T, webp, &ao));
        webp_lossy = file_size(webp);
        double t4 = gp_clock_seconds();
        ao.lossless = 1;
        CHECK(gp_animation_write(ctx, (const gp_image *const *)frames, T, webp, &ao));
        webp_lossless = file_size(webp);
        double t5 = gp_clock_seconds();
        gp_report_html_source src = GP_REPORT_HTML_INIT;
        src.inkmap = inks;
        src.gamut = g;
        src.viewing = v;
        src.appearance = a;
        src.hdr = img;
        src.key = gp_solution_key(sol);
        src.exposures = gp_solution_exposures(sol);
        src.metrics = gp_solution_metrics(sol);
        CHECK(gp_report_html_write(ctx, html, &src));
        html_bytes = file_size(html);
        double t6 = gp_clock_seconds();
        double d[6] = {t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5};
        for (int s = 0; s < 6; s++)
            best[s] = d[s] < best[s] ? d[s] : best[s];
        for (int t = 0; t < T; t++) {
            gp_image_destroy(frames[t]);
            gp_image_destroy(shown[t]);
        }
        gp_image_destroy(one);
        gp_appearance_destroy(a1);
        gp_viewing_destroy(v1);
    }
    printf("  render every frame      %8.3f s  (%.1f ms a frame)\n", best[0], 1e3 * best[0] / T);
    printf("  one frame at 3.3 deg    %8.3f s  (its appearance table included)\n", best[1]);
    printf("  side by side, %d frames %8.3f s\n", T, best[2]);
    printf("  animated WebP, lossy    %8.3f s  %ld bytes, %d steps\n", best[3], webp_lossy,
           2 * T - 2);
    printf("  animated WebP, lossless %8.3f s  %ld bytes\n", best[4], webp_lossless);
    printf("  HTML report             %8.3f s  %ld bytes\n", best[5], html_bytes);
    remove(webp);
    remove(html);
    rmdir(dir);
    gp_solution_destroy(sol);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gp_ctx_destroy(ctx);
    return 0;
}
