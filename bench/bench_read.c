/* SPDX-License-Identifier: MIT */
/*
 * Image read speed: reads a file N times through gp_image_read (file to linear Rec.709 float,
 * repair included) and prints megapixels per second, best and median.
 *
 *   bench_read FILE [N]           time N reads (default 10)
 *   bench_read --make PATH W H    write a W x H float ZIP test image (gp_image_write)
 */
#include "glossprint.h"
#include "image/image.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int
compare(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* A smooth HDR scene with fine noise: gradients over 16 stops and a bright disc, so that ZIP
 * sees realistic (not trivially compressible) data. */
static int
make(gp_ctx *ctx, const char *path, int32_t w, int32_t h)
{
    gp_image *img;
    if (gp_image_create(ctx, w, h, &img) != GP_OK)
        return 1;
    float *p = gp_image_pixels(img);
    uint32_t seed = 12345;
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++) {
            double u = (double)x / w, v = (double)y / h;
            double base = exp2(16.0 * u - 8.0) * (0.5 + 0.5 * v);
            double dx = u - 0.7, dy = v - 0.3;
            if (dx * dx + dy * dy < 0.002)
                base += 5000.0;
            for (int c = 0; c < 3; c++) {
                seed = seed * 1664525u + 1013904223u;
                double noise = 1.0 + 0.02 * ((double)(seed >> 8) / 16777216.0 - 0.5);
                p[((size_t)y * (size_t)w + (size_t)x) * 3 + (size_t)c] =
                    (float)(base * noise * (1.0 - 0.2 * c));
            }
        }
    gp_status st = gp_image_write(ctx, img, path, NULL);
    gp_image_destroy(img);
    if (st != GP_OK) {
        fprintf(stderr, "%s\n", gp_ctx_last_error(ctx));
        return 1;
    }
    return 0;
}

int
main(int argc, char **argv)
{
    gp_ctx *ctx;
    if (gp_ctx_create(NULL, &ctx) != GP_OK)
        return 1;
    if (argc == 5 && strcmp(argv[1], "--make") == 0) {
        int rc = make(ctx, argv[2], (int32_t)atoi(argv[3]), (int32_t)atoi(argv[4]));
        gp_ctx_destroy(ctx);
        return rc;
    }
    if (argc < 2 || argc > 3) {
        fprintf(stderr, "usage: bench_read FILE [N] | bench_read --make PATH W H\n");
        gp_ctx_destroy(ctx);
        return 1;
    }
    int n = argc == 3 ? atoi(argv[2]) : 10;
    if (n < 1 || n > 1000)
        n = 10;
    double *t = calloc((size_t)n, sizeof *t);
    double mp = 0;
    for (int i = 0; i < n; i++) {
        gp_image *img;
        double t0 = gp_clock_seconds();
        if (gp_image_read(ctx, argv[1], &img) != GP_OK) {
            fprintf(stderr, "%s\n", gp_ctx_last_error(ctx));
            free(t);
            gp_ctx_destroy(ctx);
            return 1;
        }
        t[i] = gp_clock_seconds() - t0;
        mp = (double)gp_image_width(img) * gp_image_height(img) / 1e6;
        gp_image_destroy(img);
    }
    qsort(t, (size_t)n, sizeof *t, compare);
    printf("%s: %.2f MP, %d reads: best %.1f ms (%.1f MP/s), median %.1f ms (%.1f MP/s)\n", argv[1],
           mp, n, t[0] * 1e3, mp / t[0], t[n / 2] * 1e3, mp / t[n / 2]);
    free(t);
    gp_ctx_destroy(ctx);
    return 0;
}
