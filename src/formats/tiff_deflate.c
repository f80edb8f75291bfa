/* SPDX-License-Identifier: MIT */
/*
 * TIFF strips differenced and deflated on the threads (tiff_deflate.h). The horizontal
 * predictor (TIFF 6.0, section 14) replaces each sample, from the row's end back to its second
 * pixel, by its difference to the same sample of the pixel before, modulo 2^bits.
 */
#include "formats/tiff_deflate.h"
#include "checked.h"

#include <libdeflate.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* The level of gp__tiff_set_common_tags' TIFFTAG_ZIPQUALITY: Deflate's fastest. */
#define LEVEL 1

struct gp__strip_deflater {
    gp_ctx *ctx;
    size_t row_bytes;
    int samples, bits, threads;
    struct libdeflate_compressor **compressors; /* one a thread */
    int jobs;                                   /* strips the buffers below have room for */
    size_t bound;   /* libdeflate's bound for the largest strip given so far */
    size_t strip;   /* the bytes of that strip */
    uint8_t *work;  /* jobs * strip: the differenced rows */
    uint8_t *coded; /* jobs * bound: the compressed strips */
    size_t *sizes;  /* jobs */
};

gp_status
gp__strip_deflater_create(gp_ctx *ctx, size_t row_bytes, int samples, int bits,
                          gp__strip_deflater **out)
{
    *out = NULL;
    gp__strip_deflater *d = gp__calloc_array(ctx, 1, sizeof *d);
    if (!d)
        return ctx->last_status;
    d->ctx = ctx;
    d->row_bytes = row_bytes;
    d->samples = samples;
    d->bits = bits;
    d->threads = gp__threads(ctx);
    d->compressors = gp__calloc_array(ctx, (size_t)d->threads, sizeof *d->compressors);
    if (!d->compressors) {
        gp__free(ctx, d);
        return ctx->last_status;
    }
    for (int i = 0; i < d->threads; i++) {
        d->compressors[i] = libdeflate_alloc_compressor(LEVEL);
        if (!d->compressors[i]) {
            gp__strip_deflater_destroy(d);
            return gp__fail(ctx, GP_ERR_NOMEM, NULL, "out of memory: no Deflate compressor");
        }
    }
    *out = d;
    return GP_OK;
}

void
gp__strip_deflater_destroy(gp__strip_deflater *d)
{
    if (!d)
        return;
    for (int i = 0; d->compressors && i < d->threads; i++)
        libdeflate_free_compressor(d->compressors[i]);
    void *owned[] = {d->compressors, d->work, d->coded, d->sizes, d};
    gp__free_each(d->ctx, owned, sizeof owned / sizeof owned[0]);
}

/* Room for `count` strips of at most `strip` bytes. */
static gp_status
reserve(gp__strip_deflater *d, int count, size_t strip)
{
    if (count <= d->jobs && strip <= d->strip)
        return GP_OK;
    gp_ctx *ctx = d->ctx;
    size_t bound = libdeflate_zlib_compress_bound(d->compressors[0], strip);
    void *owned[] = {d->work, d->coded, d->sizes};
    gp__free_each(ctx, owned, sizeof owned / sizeof owned[0]);
    d->jobs = 0;
    d->work = gp__alloc_array(ctx, (size_t)count, strip);
    d->coded = d->work ? gp__alloc_array(ctx, (size_t)count, bound) : NULL;
    d->sizes = d->coded ? gp__alloc_array(ctx, (size_t)count, sizeof *d->sizes) : NULL;
    if (!d->sizes)
        return ctx->last_status;
    d->jobs = count;
    d->strip = strip;
    d->bound = bound;
    return GP_OK;
}

static void
difference_row(uint8_t *row, size_t row_bytes, int samples, int bits)
{
    if (bits == 8) {
        for (size_t i = row_bytes - 1; i >= (size_t)samples && i < row_bytes; i--)
            row[i] = (uint8_t)(row[i] - row[i - (size_t)samples]);
        return;
    }
    const size_t n = row_bytes / 2;
    for (size_t i = n - 1; i >= (size_t)samples && i < n; i--) {
        uint16_t a, b;
        memcpy(&a, row + 2 * i, 2);
        memcpy(&b, row + 2 * (i - (size_t)samples), 2);
        a = (uint16_t)(a - b);
        memcpy(row + 2 * i, &a, 2);
    }
}

gp_status
gp__strip_deflater_write(gp__strip_deflater *d, TIFF *tif, uint32_t first, int count,
                         const uint8_t *const *src, const uint32_t *rows, bool *written)
{
    *written = true;
    if (count <= 0)
        return GP_OK;
    uint32_t most = 0;
    for (int i = 0; i < count; i++)
        most = rows[i] > most ? rows[i] : most;
    size_t strip;
    if (!gp__size_mul(d->row_bytes, most, &strip))
        return gp__fail(d->ctx, GP_ERR_LIMIT, NULL, "TIFF strip size overflows");
    gp_status st = reserve(d, count, strip);
    if (st != GP_OK)
        return st;
#pragma omp parallel for schedule(dynamic, 1) num_threads(d->threads)
    for (int i = 0; i < count; i++) {
#ifdef _OPENMP
        struct libdeflate_compressor *c = d->compressors[omp_get_thread_num()];
#else
        struct libdeflate_compressor *c = d->compressors[0];
#endif
        uint8_t *work = d->work + (size_t)i * d->strip;
        const size_t bytes = (size_t)rows[i] * d->row_bytes;
        memcpy(work, src[i], bytes);
        for (uint32_t r = 0; r < rows[i]; r++)
            difference_row(work + (size_t)r * d->row_bytes, d->row_bytes, d->samples, d->bits);
        d->sizes[i] =
            libdeflate_zlib_compress(c, work, bytes, d->coded + (size_t)i * d->bound, d->bound);
    }
    for (int i = 0; i < count; i++) {
        /* the bound is libdeflate's own: a strip always fits */
        const tmsize_t size = (tmsize_t)d->sizes[i];
        if (size <= 0 || TIFFWriteRawStrip(tif, first + (uint32_t)i,
                                           d->coded + (size_t)i * d->bound, size) != size) {
            *written = false;
            return GP_OK;
        }
    }
    return GP_OK;
}
