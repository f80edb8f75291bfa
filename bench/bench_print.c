/* SPDX-License-Identifier: MIT */
/*
 * Benchmark of the optimization end to end: a real photograph (hdri/city.exr)
 * resampled to 768x768 (the paper's case), 1, 12 and 48 megapixels, the 16^4 virtual press,
 * T = 20, both methods. Each case runs in its own process so that its peak memory is its own.
 * Prints one line per case: wall time, time per stage, peak RSS (getrusage).
 *
 * usage: bench_print [--quick] [--iterations N] [--threads N] [IMAGE]
 */
#include "glossprint.h"
#include "image/image.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static int
run_case(const char *path, int w, int h, gp_method method, int iterations, int threads)
{
    gp_ctx_config cc = GP_CTX_CONFIG_INIT;
    cc.threads = threads;
    gp_ctx *ctx;
    if (gp_ctx_create(&cc, &ctx) != GP_OK)
        return 1;
    gp_image *src = NULL, *img = NULL;
    if (gp_image_read(ctx, path, &src) != GP_OK || gp_image_resize(ctx, src, w, h, &img) != GP_OK) {
        fprintf(stderr, "bench_print: %s\n", gp_ctx_last_error(ctx));
        return 1;
    }
    gp_image_destroy(src);
    double t0 = gp_clock_seconds();
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    gp_viewing_config vc = GP_VIEWING_INIT;
    gp_status st = gp_gamut_virtual(ctx, NULL, 16, &g);
    if (st == GP_OK)
        st = gp_viewing_fit_gamut(ctx, &vc, g); /* as glossprint print does */
    if (st == GP_OK)
        st = gp_viewing_create(ctx, &vc, &v);
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, g, v, &a);
    double t1 = gp_clock_seconds();
    gp_optimize_config oc = GP_OPTIMIZE_INIT;
    oc.method = method;
    oc.iterations = iterations;
    if (method == GP_METHOD_PAPER)
        oc.init = GP_INIT_MINMAX; /* the paper as written, as glossprint print --method paper */
    gp_solution *s = NULL;
    if (st == GP_OK)
        st = gp_optimize(ctx, img, g, a, &oc, &s);
    double t2 = gp_clock_seconds();
    char out[64];
    snprintf(out, sizeof out, "/tmp/bench_print_%d.tif", (int)getpid());
    if (st == GP_OK)
        st = gp_inkmap_write(ctx, gp_solution_inkmap(s), out);
    double t3 = gp_clock_seconds();
    if (st != GP_OK) {
        fprintf(stderr, "bench_print: %s\n", gp_ctx_last_error(ctx));
        return 1;
    }
    remove(out);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    const gp_timing *tm = gp_solution_timing(s);
    const gp_metrics *m = gp_solution_metrics(s);
    printf("| %5.1f MP %5dx%-5d | %-7s | %6.3f | %6.3f | %6.3f | %6.3f | %6.3f | %6.3f | %6.3f | "
           "%6.3f | %5d | %6.4f | %5.2f | %2d | %5.3f | %5.3f |\n",
           (double)w * h / 1e6, w, h, gp_solution_method(s), t3 - t0, t1 - t0, tm->setup, tm->ink,
           tm->exposure, tm->inkmap, tm->metrics, t3 - t2, (int)(ru.ru_maxrss / 1024), m->rmse,
           m->exposure_span_stops, gp_solution_iteration_count(s), m->seen.coverage,
           m->seen.median_ssim);
    fflush(stdout);
    gp_solution_destroy(s);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gp_ctx_destroy(ctx);
    return 0;
}

int
main(int argc, char **argv)
{
    const char *path = GP_DATA_DIR "/hdri/city.exr";
    int quick = 0, iterations = 10, threads = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--quick") == 0)
            quick = 1;
        else if (strcmp(argv[i], "--iterations") == 0 && i + 1 < argc)
            iterations = atoi(argv[++i]);
        else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
            threads = atoi(argv[++i]);
        else
            path = argv[i];
    }
    static const int sizes[4][2] = {{768, 768}, {1224, 816}, {4240, 2832}, {8480, 5664}};
    printf("| size | method | wall s | appearance | setup | ink | exposure | inkmap | metrics | "
           "write | peak MiB | rmse | span | iters | coverage | median SSIM |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    fflush(stdout);
    for (int c = 0; c < (quick ? 1 : 4); c++)
        for (int m = 0; m < 2; m++) {
            pid_t pid = fork();
            if (pid == 0)
                _exit(run_case(path, sizes[c][0], sizes[c][1],
                               m ? GP_METHOD_PAPER : GP_METHOD_DEFAULT, iterations, threads));
            int status = 0;
            if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) ||
                WEXITSTATUS(status) != 0)
                fprintf(stderr, "bench_print: case %dx%d failed\n", sizes[c][0], sizes[c][1]);
        }
    return 0;
}
