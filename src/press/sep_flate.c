/* SPDX-License-Identifier: MIT */
/*
 * The PDF image's Flate stream, made on the threads: rows are cut into pieces of a fixed
 * number of rows; each piece is deflated by zlib on its own, with no history
 * from the piece before, and ended with a sync flush, so that it ends on a byte boundary with
 * no final block. Joined in order, after the two-byte zlib header and before an empty final
 * block and the Adler-32 of the whole (adler32_combine over the pieces), the pieces are one
 * valid zlib stream (RFC 1950, RFC 1951) that any inflater reads as one; this is how pigz
 * makes its streams. The pieces depend on the rows alone, never on the thread count, so the
 * file is the same on any number of threads.
 *
 * No PNG predictor (PDF 1.6, 3.3.3): on the CMYK of real ink maps, whose levels repeat, the
 * best of None/Sub/Up/Paeth per row made the stream 36% larger than none, and Sub, Up or
 * Paeth alone 43-72% larger (bench/RESULTS.md): it does not pay here.
 */
#include "checked.h"
#include "press/pdf_writer.h"
#include "press/sep_flate.h"

#include <omp.h>
#include <string.h>
#include <zlib.h>

/* The least a piece holds, in whole rows (13 rows of an 8000-pixel map): large enough that
 * starting each piece without history costs little (0.02% of a 48 MP job's stream,
 * bench/RESULTS.md), small enough that the encoder's buffers stay a few MB. */
#define PIECE_BYTES (512u * 1024u)

/* zlib's fastest level, the effort the TIFF's strips get from libdeflate (tiff_deflate.c). On
 * the realistic 48 MP map (bench/RESULTS.md) level 6 took 7.8-8.8 s of CPU for the PDF job
 * against the TIFF's 4.4 s; level 1 takes 4.4 s and makes the stream 10.5% larger (60.8 MB
 * against 55.0 MB), still 23% smaller than the TIFF (79.2 MB). Level 4 was 5.9 s and 1.3%. */
#define FLATE_LEVEL 1

/* One thread's deflater. */
typedef struct flate_lane {
    z_stream z;
    bool live;
} flate_lane;

/* What the encoder tracks: the rows gathered since the last batch, each piece's output, and
 * the Adler-32 so far. */
struct gp__sep_flate {
    gp_ctx *ctx;
    size_t row_bytes;
    int32_t piece_rows; /* rows a piece holds */
    int32_t capacity;   /* rows a batch holds: a piece for each thread */
    uint8_t *rows;      /* capacity rows */
    int32_t count;      /* rows gathered in the batch */
    int lanes;
    flate_lane *lane;
    uint8_t **piece_out;
    size_t *piece_len, piece_cap;
    uLong *piece_adler;
    uLong adler;
};

gp_status
gp__sep_flate_create(gp_ctx *ctx, size_t row_bytes, gp__sep_flate **out)
{
    *out = NULL;
    gp__sep_flate *f = gp__calloc_array(ctx, 1, sizeof *f);
    if (!f)
        return ctx->last_status;
    f->ctx = ctx;
    f->row_bytes = row_bytes;
    f->adler = adler32(0L, Z_NULL, 0);
    f->lanes = gp__threads(ctx) < 1 ? 1 : gp__threads(ctx);
    /* a batch is a piece for each thread, and a multiple of the piece, so that the pieces are
     * the same rows on any number of threads */
    size_t pr = (PIECE_BYTES + row_bytes - 1) / row_bytes;
    f->piece_rows = pr < 1 ? 1 : (int32_t)pr;
    f->capacity = f->piece_rows * f->lanes;
    int pieces = f->lanes;
    size_t piece = 0;
    gp_status st = gp__size_mul(row_bytes, (size_t)f->piece_rows, &piece) && piece < (1u << 30)
                       ? GP_OK
                       : gp__fail(ctx, GP_ERR_LIMIT, NULL,
                                  "PDF: rows of %zu bytes are too long to compress", row_bytes);
    if (st == GP_OK) {
        f->rows = gp__alloc_array(ctx, (size_t)f->capacity, row_bytes);
        f->lane = gp__calloc_array(ctx, (size_t)f->lanes, sizeof *f->lane);
        f->piece_out = gp__calloc_array(ctx, (size_t)pieces, sizeof *f->piece_out);
        f->piece_len = gp__calloc_array(ctx, (size_t)pieces, sizeof *f->piece_len);
        f->piece_adler = gp__calloc_array(ctx, (size_t)pieces, sizeof *f->piece_adler);
        if (!f->rows || !f->lane || !f->piece_out || !f->piece_len || !f->piece_adler)
            st = ctx->last_status;
    }
    /* a piece's output is at most deflateBound of its input, plus the sync flush's 5 bytes
     * (and 5 more should zlib end its last block on a boundary); deflateBound needs a
     * stream, so the lanes start first */
    for (int i = 0; st == GP_OK && i < f->lanes; i++) {
        flate_lane *l = &f->lane[i];
        /* raw deflate (negative window bits): the header and check are written here */
        if (deflateInit2(&l->z, FLATE_LEVEL, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
            st = gp__fail(ctx, GP_ERR_NOMEM, NULL, "zlib: cannot start a stream");
        else
            l->live = true;
    }
    if (st == GP_OK)
        f->piece_cap = deflateBound(&f->lane[0].z, (uLong)piece) + 16;
    for (int p = 0; st == GP_OK && p < pieces; p++) {
        f->piece_out[p] = gp__alloc(ctx, f->piece_cap);
        st = f->piece_out[p] ? GP_OK : ctx->last_status;
    }
    if (st != GP_OK) {
        gp__sep_flate_destroy(f);
        return st;
    }
    *out = f;
    return GP_OK;
}

void
gp__sep_flate_destroy(gp__sep_flate *f)
{
    if (!f)
        return;
    gp_ctx *ctx = f->ctx;
    int pieces = f->lanes;
    for (int i = 0; f->lane && i < f->lanes; i++)
        if (f->lane[i].live)
            deflateEnd(&f->lane[i].z);
    for (int p = 0; f->piece_out && p < pieces; p++)
        gp__free(ctx, f->piece_out[p]);
    gp__free(ctx, f->lane);
    gp__free(ctx, f->piece_out);
    gp__free(ctx, f->piece_len);
    gp__free(ctx, f->piece_adler);
    gp__free(ctx, f->rows);
    gp__free(ctx, f);
}

/* Deflates piece p of the batch on lane l; false if zlib failed. */
static bool
encode_piece(gp__sep_flate *f, flate_lane *l, int p)
{
    int32_t first = p * f->piece_rows;
    int32_t rows = f->count - first < f->piece_rows ? f->count - first : f->piece_rows;
    const uint8_t *in = f->rows + (size_t)first * f->row_bytes;
    uInt n = (uInt)((size_t)rows * f->row_bytes);
    f->piece_adler[p] = adler32(adler32(0L, Z_NULL, 0), in, n);
    if (deflateReset(&l->z) != Z_OK)
        return false;
    l->z.next_in = (Bytef *)(uintptr_t)in;
    l->z.avail_in = n;
    l->z.next_out = f->piece_out[p];
    l->z.avail_out = (uInt)f->piece_cap;
    int rc = deflate(&l->z, Z_SYNC_FLUSH);
    f->piece_len[p] = f->piece_cap - l->z.avail_out;
    return rc == Z_OK && l->z.avail_in == 0 && l->z.avail_out > 0;
}

/* Encodes the gathered rows on the threads and writes them into the PDF's open stream. */
static gp_status
encode_batch(gp__sep_flate *f, gp__pdf *pdf)
{
    if (f->count == 0)
        return GP_OK;
    int pieces = (f->count + f->piece_rows - 1) / f->piece_rows;
    int failed = 0;
    int lanes = f->lanes < pieces ? f->lanes : pieces;
#pragma omp parallel for schedule(dynamic, 1) num_threads(lanes) reduction(+ : failed)
    for (int p = 0; p < pieces; p++)
        failed += !encode_piece(f, &f->lane[omp_get_thread_num()], p);
    if (failed)
        return gp__fail(f->ctx, GP_ERR_IO, NULL, "zlib: deflate failed");
    gp_status st = GP_OK;
    for (int p = 0; st == GP_OK && p < pieces; p++) {
        int32_t rows = f->count - p * f->piece_rows < f->piece_rows ? f->count - p * f->piece_rows
                                                                    : f->piece_rows;
        uLong len = (uLong)rows * (uLong)f->row_bytes;
        f->adler = adler32_combine(f->adler, f->piece_adler[p], (z_off_t)len);
        st = gp__pdf_stream_write(pdf, f->piece_out[p], f->piece_len[p]);
    }
    f->count = 0;
    return st;
}

gp_status
gp__sep_flate_begin(gp__sep_flate *f, gp__pdf *pdf)
{
    /* CMF 0x78: deflate, a 32 KB window; FLG 0x01: FLEVEL 0 (the fastest), no dictionary,
     * and the check bits that make 0x7801 a multiple of 31 (RFC 1950, 2.2) */
    static const uint8_t header[2] = {0x78, 0x01};
    (void)f;
    return gp__pdf_stream_write(pdf, header, 2);
}

gp_status
gp__sep_flate_row(gp__sep_flate *f, gp__pdf *pdf, const uint8_t *row)
{
    memcpy(f->rows + (size_t)f->count * f->row_bytes, row, f->row_bytes);
    f->count++;
    return f->count == f->capacity ? encode_batch(f, pdf) : GP_OK;
}

gp_status
gp__sep_flate_finish(gp__sep_flate *f, gp__pdf *pdf)
{
    gp_status st = encode_batch(f, pdf);
    if (st != GP_OK)
        return st;
    /* an empty final block with fixed codes (BFINAL 1, BTYPE 01, end of block), then the
     * Adler-32 of the uncompressed data, most significant byte first */
    uint8_t tail[6] = {0x03,
                       0x00,
                       (uint8_t)(f->adler >> 24),
                       (uint8_t)(f->adler >> 16),
                       (uint8_t)(f->adler >> 8),
                       (uint8_t)f->adler};
    return gp__pdf_stream_write(pdf, tail, sizeof tail);
}
