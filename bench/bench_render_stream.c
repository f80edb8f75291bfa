/* SPDX-License-Identifier: MIT */
/*
 * Benchmark of wall-sized prints (streaming): for each size (default 48 and 200 MP)
 * an ink map TIFF is made row by row through gp_inkmap_writer under DIR (default /tmp), then one
 * frame of it is rendered to an image file, each way in a child process whose peak RSS
 * (getrusage through wait4) and wall time are printed: `glossprint render INKS -o OUT --frame 10`
 * (strips: gp_inkmap_reader, gp_render_frame_rows, gp_image_writer), and the whole-image path
 * (gp_inkmap_read, gp_render_frame, gp_image_write; --no-whole skips it). Every file is deleted
 * afterwards. The inks vary from pixel to pixel (no runs for the renderer to reuse) over the
 * smooth ramps of a photograph.
 *
 * usage: bench_render_stream [--threads N] [--dir DIR] [--format png|tif|exr|hdr|pfm] [--no-whole]
 *                     [MP ...]
 */
#include "glossprint.h"
#include "image/image.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define FRAME 10

static long long
file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long long)sb.st_size : -1;
}

/* Row y of the test print: ramps in r and g, a pattern in b and w, and one to seven levels of
 * per-pixel noise on every ink, so that neighbouring inks differ. */
static void
make_row(int32_t w, int32_t h, int32_t y, uint8_t *row)
{
    for (int32_t x = 0; x < w; x++) {
        uint32_t n = (uint32_t)x * 73856093u ^ (uint32_t)y * 19349663u;
        n ^= n >> 13;
        int v[4] = {(int)((int64_t)x * 240 / w), (int)((int64_t)y * 240 / h),
                    (int)((x / 97 + y / 89) % 2 * 120 + 40), (int)((x + y) / 211 % 3 * 60)};
        for (int c = 0; c < 4; c++) {
            int q = v[c] + (int)((n >> (3 * c)) & 7);
            row[(size_t)x * 4 + (size_t)c] = (uint8_t)(q > 255 ? 255 : q);
        }
    }
}

static int
make_inkmap(gp_ctx *ctx, const char *path, int32_t w, int32_t h)
{
    uint8_t *row = malloc((size_t)w * 4);
    gp_inkmap_writer *wr = NULL;
    gp_status st = row ? gp_inkmap_writer_open(ctx, path, w, h, &wr) : GP_ERR_NOMEM;
    for (int32_t y = 0; st == GP_OK && y < h; y++) {
        make_row(w, h, y, row);
        st = gp_inkmap_writer_write(wr, 1, row);
    }
    gp_status closed = gp_inkmap_writer_close(wr, st == GP_OK);
    free(row);
    if (st == GP_OK)
        st = closed;
    if (st != GP_OK)
        fprintf(stderr, "bench_render_stream: %s\n", gp_ctx_last_error(ctx));
    return st == GP_OK ? 0 : 1;
}

/* The whole-image path, in the child: what render did for one frame before it streamed. */
static int
render_whole(const char *inks, const char *out, int threads)
{
    gp_ctx_config cc = GP_CTX_CONFIG_INIT;
    cc.threads = threads;
    gp_ctx *ctx;
    if (gp_ctx_create(&cc, &ctx) != GP_OK)
        return 1;
    gp_inkmap *m = NULL;
    gp_gamut *g = NULL;
    gp_viewing *v = NULL;
    gp_appearance *a = NULL;
    gp_image *img = NULL;
    gp_viewing_config vc = GP_VIEWING_INIT;
    gp_status st = gp_inkmap_read(ctx, inks, &m);
    if (st == GP_OK)
        st = gp_gamut_virtual(ctx, NULL, 16, &g);
    if (st == GP_OK)
        st = gp_viewing_create(ctx, &vc, &v);
    if (st == GP_OK)
        st = gp_appearance_compute(ctx, g, v, &a);
    if (st == GP_OK)
        st = gp_render_frame(ctx, g, a, m, FRAME, 1.0, &img);
    if (st == GP_OK)
        st = gp_image_write(ctx, img, out, NULL);
    if (st != GP_OK)
        fprintf(stderr, "bench_render_stream: %s\n", gp_ctx_last_error(ctx));
    gp_image_destroy(img);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_inkmap_destroy(m);
    gp_ctx_destroy(ctx);
    return st == GP_OK ? 0 : 1;
}

/* Runs `argv` (or render_whole when argv is NULL) in a child; its wall time and peak RSS. */
static int
measure(char *const argv[], const char *inks, const char *out, int threads, double *seconds,
        long *peak_kib)
{
    double t0 = gp_clock_seconds();
    pid_t pid = fork();
    if (pid < 0)
        return 1;
    if (pid == 0) {
        if (argv) {
            execv(argv[0], argv);
            _exit(127);
        }
        _exit(render_whole(inks, out, threads));
    }
    int status;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid)
        return 1;
    *seconds = gp_clock_seconds() - t0;
    *peak_kib = ru.ru_maxrss;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 1;
}

int
main(int argc, char **argv)
{
    const char *dir = "/tmp", *format = "png";
    int threads = 0, whole = 1;
    double sizes[8];
    int nsizes = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
            threads = atoi(argv[++i]);
        else if (strcmp(argv[i], "--dir") == 0 && i + 1 < argc)
            dir = argv[++i];
        else if (strcmp(argv[i], "--format") == 0 && i + 1 < argc)
            format = argv[++i];
        else if (strcmp(argv[i], "--no-whole") == 0)
            whole = 0;
        else if (nsizes < 8 && atof(argv[i]) > 0)
            sizes[nsizes++] = atof(argv[i]);
        else {
            fprintf(stderr, "usage: bench_render_stream [--threads N] [--dir DIR] [--format EXT] "
                            "[--no-whole] [MP ...]\n");
            return 1;
        }
    }
    if (nsizes == 0) {
        sizes[0] = 48;
        sizes[1] = 200;
        nsizes = 2;
    }
    gp_ctx *ctx;
    gp_ctx_config cc = GP_CTX_CONFIG_INIT;
    cc.threads = threads;
    if (gp_ctx_create(&cc, &ctx) != GP_OK)
        return 1;
    char threads_arg[16];
    snprintf(threads_arg, sizeof threads_arg, "%d", threads > 0 ? threads : 1);
    printf(
        "bench_render_stream: frame %d of the default viewing, 16^4 virtual press, %s output, %s "
        "threads\n",
        FRAME, format, threads > 0 ? threads_arg : "all");
    int rc = 0;
    for (int k = 0; k < nsizes && rc == 0; k++) {
        /* 4:3, as a wall print */
        int32_t h = (int32_t)sqrt(sizes[k] * 1e6 * 3.0 / 4.0);
        int32_t w = (int32_t)(sizes[k] * 1e6 / h + 0.5);
        double mp = (double)w * (double)h / 1e6;
        char inks[4200], out[4200];
        snprintf(inks, sizeof inks, "%s/bench_render_stream-%d.tif", dir, (int)getpid());
        snprintf(out, sizeof out, "%s/bench_render_stream-%d.%s", dir, (int)getpid(), format);
        double t0 = gp_clock_seconds();
        rc = make_inkmap(ctx, inks, w, h);
        double t_make = gp_clock_seconds() - t0;
        if (rc != 0)
            break;
        printf("%dx%d (%.1f MP): ink map written row by row in %.1f s (%.1f MP/s, %.0f MB)\n",
               (int)w, (int)h, mp, t_make, mp / t_make, (double)file_size(inks) / 1e6);
        char frame_arg[8];
        snprintf(frame_arg, sizeof frame_arg, "%d", FRAME);
        char *cli[] = {GP_CLI_PATH, "render",  inks, "-o", out, "--frame",
                       frame_arg,   "--quiet", NULL, NULL, NULL};
        if (threads > 0) {
            cli[8] = "--threads";
            cli[9] = threads_arg;
        }
        double s;
        long kib;
        rc = measure(cli, inks, out, threads, &s, &kib);
        if (rc == 0)
            printf("  render --frame %d, strips: %6.1f s, %5.2f MP/s, peak RSS %7.1f MB, %s %.0f "
                   "MB\n",
                   FRAME, s, mp / s, (double)kib / 1024.0, format, (double)file_size(out) / 1e6);
        unlink(out);
        if (rc == 0 && whole) {
            rc = measure(NULL, inks, out, threads, &s, &kib);
            if (rc == 0)
                printf("  whole image (read, gp_render_frame, gp_image_write): %6.1f s, %5.2f "
                       "MP/s, peak RSS %7.1f MB\n",
                       s, mp / s, (double)kib / 1024.0);
            unlink(out);
        }
        unlink(inks);
        fflush(stdout);
    }
    gp_ctx_destroy(ctx);
    return rc;
}
