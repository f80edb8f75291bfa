/* SPDX-License-Identifier: MIT */
/*
 * The PDF image's Flate stream, made on the threads: rows are cut into pieces of a fixed
 * number of rows; each piece is deflated on its own, with no history from the piece before,
 * and ended with a sync flush, so that it ends on a byte boundary with no final block. Joined
 * in order, after the two-byte zlib header and before an empty final block and the Adler-32 of
 * the whole (adler32_combine over the pieces), the pieces are one valid zlib stream (RFC 1950,
 * RFC 1951) that any inflater reads as one; this is how pigz makes its streams. The pieces
 * depend on the rows alone, never on the thread count, so the file is the same on any number
 * of threads.
 *
 * The deflater is ISA-L's igzip at its level 1 (Intel's Intelligent Storage Acceleration
 * Library, Debian's libisal, BSD-3-Clause), not zlib: it makes a sync flush as zlib does, which
 * libdeflate (1.14, Debian 12) cannot (its every output ends with a final block), and on the
 * realistic 48 MP map (bench/RESULTS.md, bench_flate) it deflates the job's 240 MB of rows in
 * 0.39 s of CPU, against zlib level 1's 1.8 s and libdeflate level 1's 0.86 s, into a stream
 * 2.4% smaller than zlib's (64.7 MB against 66.3 MB). That brings the PDF job on one
 * thread under the TIFF's CPU. Around zlib there was too little to save: the Adler-32 was 75
 * ms of the 0.4-0.5 s the PDF took over the TIFF, and zlib's other strategies were no faster
 * (Z_FILTERED) or made the stream 2.8 times larger (Z_RLE).
 *
 * Why one image in one stream rather than a band of image XObjects each deflated whole by
 * libdeflate (libdeflate_zlib_compress, no sync flush needed): igzip is faster still (0.39 s
 * against 0.86 s) for a stream 3.4% larger, and one image is what the designer placed and the
 * shop's preflight expects. Adobe's viewers smooth each image's edges on screen, known to draw
 * hairlines between abutting images; Ghostscript and Poppler showed no seam between bands
 * (bench/RESULTS.md), but one image leaves no edge to ask about.
 *
 * The bytes of a piece are igzip's, which can differ with the ISA-L version and the code path
 * it picks for the CPU (as zlib's may with its version); what the stream inflates to never
 * does, and on one machine the file is the same on any thread count.
 *
 * No PNG predictor (PDF 1.6, 3.3.3): on the CMYK of real ink maps, whose levels repeat, the
 * best of None/Sub/Up/Paeth per row made the stream 36% larger than none, and Sub, Up or
 * Paeth alone 43-72% larger (bench/RESULTS.md): it does not pay here.
 */
#include "checked.h"
#include "press/pdf_writer.h"
#include "press/sep_flate.h"

#include <isa-l/igzip_lib.h>
#include <libdeflate.h>
#include <omp.h>
#include <string.h>
#include <zlib.h>

/* The least a piece holds, in whole rows (13 rows of an 8000-pixel map): large enough that
 * starting each piece without history costs little (0.02% of a 48 MP job's stream,
 * bench/RESULTS.md), small enough that the encoder's buffers stay a few MB. */
#define PIECE_BYTES (512u * 1024u)

/* igzip's level 1, its fastest with Huffman codes made for each block (level 0 has one fixed
 * table: 19% larger on the realistic map); the TIFF's strips get libdeflate's fastest
 * (tiff_deflate.c). Level 2 was 0.4% smaller and 3% slower, level 3 larger and 1.5 times
 * slower (bench/RESULTS.md). */
#define FLATE_LEVEL 1
#define FLATE_LEVEL_BUF ISAL_DEF_LVL1_DEFAULT

/* One thread's deflater and its level buffer (igzip's hash table and tokens). */
typedef struct flate_lane {
    struct isal_zstream z;
    uint8_t *level_buf;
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
    uint32_t *piece_adler;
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
    f->adler = 1; /* the Adler-32 of nothing (RFC 1950, 8.2) */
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
    /* A piece's output: igzip writes stored blocks where its codes would be larger (560,051
     * bytes for 560,000 random ones, the sync flush included), so an eighth more is room to
     * spare; a piece that still did not fit fails the job rather than the file. Under 2^30
     * bytes a piece, this cannot wrap. */
    if (st == GP_OK) {
        f->piece_cap = piece + piece / 8 + 1024;
        f->rows = gp__alloc_array(ctx, (size_t)f->capacity, row_bytes);
        f->lane = gp__calloc_array(ctx, (size_t)f->lanes, sizeof *f->lane);
        f->piece_out = gp__calloc_array(ctx, (size_t)pieces, sizeof *f->piece_out);
        f->piece_len = gp__calloc_array(ctx, (size_t)pieces, sizeof *f->piece_len);
        f->piece_adler = gp__calloc_array(ctx, (size_t)pieces, sizeof *f->piece_adler);
        if (!f->rows || !f->lane || !f->piece_out || !f->piece_len || !f->piece_adler)
            st = ctx->last_status;
    }
    for (int i = 0; st == GP_OK && i < f->lanes; i++) {
        f->lane[i].level_buf = gp__alloc(ctx, FLATE_LEVEL_BUF);
        st = f->lane[i].level_buf ? GP_OK : ctx->last_status;
    }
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
        gp__free(ctx, f->lane[i].level_buf);
    for (int p = 0; f->piece_out && p < pieces; p++)
        gp__free(ctx, f->piece_out[p]);
    gp__free(ctx, f->lane);
    gp__free(ctx, f->piece_out);
    gp__free(ctx, f->piece_len);
    gp__free(ctx, f->piece_adler);
    gp__free(ctx, f->rows);
    gp__free(ctx, f);
}

/* Deflates piece p of the batch on lane l; false if igzip failed or the piece did not fit. */
static bool
encode_piece(gp__sep_flate *f, flate_lane *l, int p)
{
    int32_t first = p * f->piece_rows;
    int32_t rows = f->count - first < f->piece_rows ? f->count - first : f->piece_rows;
    const uint8_t *in = f->rows + (size_t)first * f->row_bytes;
    uint32_t n = (uint32_t)((size_t)rows * f->row_bytes);
    /* libdeflate's Adler-32 is the fastest of the three at hand: 6 ms for the 48 MP job's
     * 240 MB, ISA-L's 21 ms, zlib's 75 ms (bench_flate) */
    f->piece_adler[p] = libdeflate_adler32(1, in, n);
    /* a fresh stream each piece: no history from the piece before, whatever the lane did. The
     * stream and the level buffer are cleared as well: with isal_deflate_init alone, 2 runs of
     * gp.separate.pdf_image_is_deflated_in_pieces_by_igzip in about 120 on a loaded machine made
     * a piece other bytes than igzip makes of the same rows afresh (valid, but not the same
     * file on 1 and 2 threads); cleared, none in 250. */
    struct isal_zstream *z = &l->z;
    memset(z, 0, sizeof *z);
    memset(l->level_buf, 0, FLATE_LEVEL_BUF);
    isal_deflate_init(z);
    z->level = FLATE_LEVEL;
    z->level_buf = l->level_buf;
    z->level_buf_size = FLATE_LEVEL_BUF;
    z->gzip_flag = IGZIP_DEFLATE; /* raw deflate: the header and check are written here */
    z->flush = SYNC_FLUSH;
    z->end_of_stream = 0;
    z->next_in = (uint8_t *)(uintptr_t)in;
    z->avail_in = n;
    z->next_out = f->piece_out[p];
    z->avail_out = (uint32_t)f->piece_cap;
    int rc = isal_deflate(z);
    f->piece_len[p] = f->piece_cap - z->avail_out;
    return rc == COMP_OK && z->avail_in == 0 && z->avail_out > 0 &&
           z->internal_state.state == ZSTATE_NEW_HDR;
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
        return gp__fail(f->ctx, GP_ERR_IO, NULL, "igzip: deflate failed");
    gp_status st = GP_OK;
    for (int p = 0; st == GP_OK && p < pieces; p++) {
        int32_t rows = f->count - p * f->piece_rows < f->piece_rows ? f->count - p * f->piece_rows
                                                                    : f->piece_rows;
        uLong len = (uLong)rows * (uLong)f->row_bytes;
        f->adler = adler32_combine(f->adler, (uLong)f->piece_adler[p], (z_off_t)len);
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
