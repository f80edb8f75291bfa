/* SPDX-License-Identifier: MIT */
/*
 * Streaming read speed and memory: makes a large synthetic Radiance or OpenEXR file row by row
 * (never the image in memory), then reads it through gp_image_reader in strips, twice (as a
 * two-pass print does), printing megapixels per second and the peak resident memory. Each
 * mode is its own process, so that the peak is the reading's alone.
 *
 *   bench_stream --make-rgbe PATH W H   write a W x H run-length-encoded Radiance file
 *   bench_stream --make-exr PATH W H    write a W x H half ZIP OpenEXR file (the C core)
 *   bench_stream PATH [STRIP]           read it twice in strips of STRIP rows (default 64)
 *   bench_stream --whole PATH           read it with gp_image_read, for comparison
 */
#include "glossprint.h"
#include "image/image.h"

#include <openexr.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

static double
peak_rss_mib(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_maxrss / 1024.0; /* Linux: KiB */
}

/* A smooth HDR scene over 16 stops with fine noise, so that the codecs see realistic data. */
static void
scene_row(int32_t w, int32_t h, int32_t y, float *out)
{
    for (int32_t x = 0; x < w; x++) {
        double u = (double)x / w, v = (double)y / h;
        uint32_t k = (uint32_t)x * 2654435761u ^ (uint32_t)y * 40503u;
        double noise = ((k >> 8) & 0xff) / 255.0 * 0.05;
        double base = exp2(16.0 * u - 8.0) * (0.5 + 0.5 * v);
        for (int c = 0; c < 3; c++)
            out[(size_t)x * 3 + (size_t)c] = (float)(base * (1.0 + 0.2 * c) * (1.0 + noise));
    }
}

/* Radiance's float to RGBE: the largest component's exponent is shared. */
static void
to_rgbe(const float *p, uint8_t out[4])
{
    double d = fmax(p[0], fmax(p[1], p[2]));
    if (d <= 1e-32) {
        memset(out, 0, 4);
        return;
    }
    int e;
    frexp(d, &e);
    double f = ldexp(1.0, 8 - e);
    for (int c = 0; c < 3; c++)
        out[c] = (uint8_t)(p[c] * f);
    out[3] = (uint8_t)(e + 128);
}

static int
make_rgbe(const char *path, int32_t w, int32_t h)
{
    FILE *f = fopen(path, "wb");
    float *row = malloc((size_t)w * 3 * sizeof *row);
    uint8_t *px = malloc((size_t)w * 4), *enc = malloc((size_t)w * 5 + 16);
    if (!f || !row || !px || !enc || w < 8 || w > 0x7fff)
        return 1;
    fprintf(f, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n", (int)h, (int)w);
    for (int32_t y = 0; y < h; y++) {
        scene_row(w, h, y, row);
        for (int32_t x = 0; x < w; x++)
            to_rgbe(row + (size_t)x * 3, px + (size_t)x * 4);
        /* New-style run-length scanline: runs of 4 or more equal bytes, literals between. */
        size_t n = 0;
        enc[n++] = 2;
        enc[n++] = 2;
        enc[n++] = (uint8_t)(w >> 8);
        enc[n++] = (uint8_t)(w & 0xff);
        for (int c = 0; c < 4; c++) {
            int32_t j = 0;
            while (j < w) {
                int32_t run = 1;
                while (j + run < w && run < 127 &&
                       px[(size_t)(j + run) * 4 + (size_t)c] == px[(size_t)j * 4 + (size_t)c])
                    run++;
                if (run >= 4) {
                    enc[n++] = (uint8_t)(128 + run);
                    enc[n++] = px[(size_t)j * 4 + (size_t)c];
                    j += run;
                    continue;
                }
                int32_t lit = w - j < 128 ? w - j : 128;
                enc[n++] = (uint8_t)lit;
                for (int32_t k = 0; k < lit; k++)
                    enc[n++] = px[(size_t)(j + k) * 4 + (size_t)c];
                j += lit;
            }
        }
        if (fwrite(enc, 1, n, f) != n)
            return 1;
    }
    free(row);
    free(px);
    free(enc);
    return fclose(f) == 0 ? 0 : 1;
}

static int
make_exr(const char *path, int32_t w, int32_t h)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t e = NULL;
    int part = 0;
    exr_result_t rv = exr_start_write(&e, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_add_part(e, "rgb", EXR_STORAGE_SCANLINE, &part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(e, part, w, h, EXR_COMPRESSION_ZIP);
    static const char *const names[3] = {"B", "G", "R"};
    for (int c = 0; c < 3 && rv == EXR_ERR_SUCCESS; c++)
        rv = exr_add_channel(e, part, names[c], EXR_PIXEL_HALF, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_write_header(e);
    int32_t lpc = 16;
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_scanlines_per_chunk(e, part, &lpc);
    /* One chunk of rows at a time. */
    float *rows = malloc((size_t)w * (size_t)lpc * 3 * sizeof *rows);
    if (!rows)
        return 1;
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int ready = 0;
    for (int32_t y = 0; rv == EXR_ERR_SUCCESS && y < h; y += lpc) {
        for (int32_t k = 0; k < lpc && y + k < h; k++)
            scene_row(w, h, y + k, rows + (size_t)k * (size_t)w * 3);
        exr_chunk_info_t ci;
        rv = exr_write_scanline_chunk_info(e, part, y, &ci);
        if (rv == EXR_ERR_SUCCESS)
            rv = ready ? exr_encoding_update(e, part, &ci, &enc)
                       : exr_encoding_initialize(e, part, &ci, &enc);
        if (rv != EXR_ERR_SUCCESS)
            break;
        ready = 1;
        for (int c = 0; c < enc.channel_count; c++) {
            exr_coding_channel_info_t *ch = &enc.channels[c];
            int k = ch->channel_name[0] == 'R' ? 0 : ch->channel_name[0] == 'G' ? 1 : 2;
            ch->user_bytes_per_element = 4;
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_pixel_stride = 3 * (int32_t)sizeof(float);
            ch->user_line_stride = w * 3 * (int32_t)sizeof(float);
            ch->encode_from_ptr = (const uint8_t *)(rows + k);
        }
        rv = exr_encoding_choose_default_routines(e, part, &enc);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_encoding_run(e, part, &enc);
    }
    if (ready)
        exr_encoding_destroy(e, &enc);
    free(rows);
    exr_result_t fin = exr_finish(&e);
    if (rv != EXR_ERR_SUCCESS || fin != EXR_ERR_SUCCESS) {
        fprintf(stderr, "%s: %s\n", path, exr_get_default_error_message(rv ? rv : fin));
        return 1;
    }
    return 0;
}

static int
read_twice(gp_ctx *ctx, const char *path, int32_t strip)
{
    double t0 = gp_clock_seconds();
    gp_image_reader *r;
    if (gp_image_reader_open(ctx, path, &r) != GP_OK) {
        fprintf(stderr, "%s\n", gp_ctx_last_error(ctx));
        return 1;
    }
    const int32_t w = gp_image_reader_width(r), h = gp_image_reader_height(r);
    float *buf = malloc((size_t)w * (size_t)strip * 3 * sizeof *buf);
    if (!buf)
        return 1;
    double mp = (double)w * h / 1e6, sum = 0;
    for (int pass = 0; pass < 2; pass++) {
        double p0 = gp_clock_seconds();
        for (int32_t y = 0; y < h; y += strip) {
            int32_t n = h - y < strip ? h - y : strip;
            if (gp_image_reader_read(r, y, n, buf) != GP_OK) {
                fprintf(stderr, "%s\n", gp_ctx_last_error(ctx));
                return 1;
            }
            sum += buf[0];
        }
        double dt = gp_clock_seconds() - p0;
        printf("%s: %dx%d (%.0f MP), pass %d in %d-row strips: %.2f s, %.1f MP/s\n", path, (int)w,
               (int)h, mp, pass + 1, (int)strip, dt, mp / dt);
    }
    gp_image_reader_close(r);
    free(buf);
    printf("%s: total %.2f s, peak RSS %.0f MiB (checksum %g)\n", path, gp_clock_seconds() - t0,
           peak_rss_mib(), sum);
    return 0;
}

static int
read_whole(gp_ctx *ctx, const char *path)
{
    double t0 = gp_clock_seconds();
    gp_image *img;
    if (gp_image_read(ctx, path, &img) != GP_OK) {
        fprintf(stderr, "%s\n", gp_ctx_last_error(ctx));
        return 1;
    }
    double mp = (double)gp_image_width(img) * gp_image_height(img) / 1e6,
           dt = gp_clock_seconds() - t0;
    printf("%s: gp_image_read %.0f MP: %.2f s, %.1f MP/s, peak RSS %.0f MiB\n", path, mp, dt,
           mp / dt, peak_rss_mib());
    gp_image_destroy(img);
    return 0;
}

int
main(int argc, char **argv)
{
    if (argc == 5 && strcmp(argv[1], "--make-rgbe") == 0)
        return make_rgbe(argv[2], atoi(argv[3]), atoi(argv[4]));
    if (argc == 5 && strcmp(argv[1], "--make-exr") == 0)
        return make_exr(argv[2], atoi(argv[3]), atoi(argv[4]));
    if (argc < 2 || argc > 3) {
        fprintf(stderr, "usage: bench_stream --make-rgbe|--make-exr PATH W H | [--whole] PATH "
                        "[STRIP]\n");
        return 2;
    }
    gp_ctx_config cfg = GP_CTX_CONFIG_INIT;
    gp_ctx *ctx;
    if (gp_ctx_create(&cfg, &ctx) != GP_OK)
        return 1;
    int rc = strcmp(argv[1], "--whole") == 0 && argc == 3
                 ? read_whole(ctx, argv[2])
                 : read_twice(ctx, argv[1], argc == 3 ? atoi(argv[2]) : 64);
    gp_ctx_destroy(ctx);
    return rc;
}
