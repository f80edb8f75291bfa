/* SPDX-License-Identifier: MIT */
/*
 * Benchmark of the separation: memory and speed of gp_separate_file on a large ink
 * map, to PDF/X-4 and to TIFF, 8 and 16 bits. Each case runs in its own process, so its peak
 * RSS (wait4) is its own. The map is made strip by strip by tiling a real print (a small ink
 * map TIFF, e.g. `glossprint print ../shared/data/hdri/city.exr -o city.tif`), so making it
 * needs no whole-image buffer either.
 *
 * usage: bench_separate --make OUT.tif WIDTH HEIGHT TILE.tif
 *        bench_separate INKS.tif [OUTDIR]
 */
#include "glossprint.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <tiffio.h>
#include <time.h>
#include <unistd.h>

/* Writes a width x height ink map that repeats `tile`, row by row. */
static int
make_map(const char *out, uint32_t w, uint32_t h, const char *tile_path)
{
    gp_ctx *ctx;
    gp_inkmap *tile;
    if (gp_ctx_create(NULL, &ctx) != GP_OK)
        return 1;
    if (gp_inkmap_read(ctx, tile_path, &tile) != GP_OK) {
        fprintf(stderr, "bench_separate: %s\n", gp_ctx_last_error(ctx));
        return 1;
    }
    uint32_t tw = (uint32_t)gp_inkmap_width(tile), th = (uint32_t)gp_inkmap_height(tile);
    const uint8_t *t = gp_inkmap_data_const(tile);
    TIFF *tif = TIFFOpen(out, (uint64_t)w * h * 4 > (3ull << 30) ? "w8" : "w");
    uint8_t *row = malloc((size_t)w * 4);
    if (!tif || !row)
        return 1;
    uint16_t extra = EXTRASAMPLE_UNSPECIFIED;
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, w);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, h);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 4);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_RGB);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, 1, &extra);
    TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 16);
    for (uint32_t y = 0; y < h; y++) {
        for (uint32_t x = 0; x < w; x++)
            memcpy(row + (size_t)x * 4, t + ((size_t)(y % th) * tw + x % tw) * 4, 4);
        if (TIFFWriteScanline(tif, row, y, 0) != 1)
            return 1;
    }
    TIFFClose(tif);
    free(row);
    gp_inkmap_destroy(tile);
    gp_ctx_destroy(ctx);
    return 0;
}

static int
run_case(const char *inks, const char *out, int bits)
{
    gp_ctx *ctx;
    if (gp_ctx_create(NULL, &ctx) != GP_OK)
        return 1;
    gp_separate_config cfg = GP_SEPARATE_INIT;
    cfg.bits = bits;
    gp_separation_info info = GP_SEPARATION_INFO_INIT;
    double t0 = gp_clock_seconds();
    gp_status st = gp_separate_file(ctx, inks, out, &cfg, &info);
    double t1 = gp_clock_seconds();
    if (st != GP_OK) {
        fprintf(stderr, "bench_separate: %s\n", gp_ctx_last_error(ctx));
        return 1;
    }
    printf("| %-9s | %2d | %5dx%-5d | %6.2f s | %6.1f MP/s |",
           strstr(out, ".pdf") ? "PDF/X-4" : "TIFF", bits, (int)info.width, (int)info.height,
           t1 - t0, (double)info.pixels / 1e6 / (t1 - t0));
    fflush(stdout);
    gp_ctx_destroy(ctx);
    return 0;
}

int
main(int argc, char **argv)
{
    if (argc == 6 && strcmp(argv[1], "--make") == 0)
        return make_map(argv[2], (uint32_t)atol(argv[3]), (uint32_t)atol(argv[4]), argv[5]);
    if (argc < 2) {
        fprintf(stderr, "usage: bench_separate --make OUT.tif W H TILE.tif | INKS.tif [OUTDIR]\n");
        return 1;
    }
    const char *dir = argc > 2 ? argv[2] : "/tmp";
    const char *kinds[4] = {"pdf", "pdf", "tif", "tif"};
    printf("| format | bits | pixels | time | speed | peak RSS | file |\n"
           "| --- | --- | --- | --- | --- | --- | --- |\n");
    for (int k = 0; k < 4; k++) {
        char out[1024];
        int bits = k % 2 ? 16 : 8;
        snprintf(out, sizeof out, "%s/bench_separate_%d.%s", dir, bits, kinds[k]);
        fflush(stdout);
        pid_t pid = fork();
        if (pid == 0)
            _exit(run_case(argv[1], out, bits));
        int status;
        struct rusage ru;
        if (pid < 0 || wait4(pid, &status, 0, &ru) < 0 || !WIFEXITED(status) ||
            WEXITSTATUS(status) != 0)
            return 1;
        FILE *fp = fopen(out, "rb");
        long size = 0;
        if (fp) {
            fseek(fp, 0, SEEK_END);
            size = ftell(fp);
            fclose(fp);
        }
        printf(" %5.1f MB | %6.1f MB |\n", (double)ru.ru_maxrss / 1024.0, (double)size / 1e6);
        remove(out);
    }
    return 0;
}
