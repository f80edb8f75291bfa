/* SPDX-License-Identifier: MIT */
/* The Radiance RGBE writer: Radiance's own float-to-RGBE rounding and its run-length encoding
 * (color.c of Radiance 5), scanlines from the top (-Y N +X M), each encoded as it comes. */
#include "internal.h"
#include "checked.h"
#include "formats/fmt_rgbe.h"

#include <math.h>
#include <string.h>

/* Radiance writes new-style RLE only for scanlines of this many pixels (color.c MINELEN and
 * MAXELEN): shorter ones do not gain, longer ones do not fit the 15-bit length. */
#define RGBE_RLE_MIN_LEN 8
#define RGBE_RLE_MAX_LEN 0x7fff
/* Radiance's writer never starts a run of fewer than this many equal bytes (color.c MINRUN). */
#define RGBE_MIN_RUN 4

/* Radiance's setcolr: the largest component's frexp exponent is shared, mantissas truncate, so
 * the reader's +0.5 lands in the middle of each interval (error <= 2^-8 of the largest). */
static void
float_to_rgbe(const float *in, double scale, uint8_t out[4])
{
    double v[3];
    for (int c = 0; c < 3; c++) {
        double x = (double)in[c] * scale;
        v[c] = x > 0 ? x : 0; /* NaN and negatives have no RGBE value */
        if (isinf(v[c]))
            v[c] = 1e300;
    }
    double d = fmax(v[0], fmax(v[1], v[2]));
    if (d <= 1e-32) {
        memset(out, 0, 4);
        return;
    }
    int e;
    frexp(d, &e);
    if (e > 127)
        e = 127; /* beyond the largest exponent: the components saturate at 255 */
    double f = ldexp(1.0, 8 - e);
    for (int c = 0; c < 3; c++) {
        double m = v[c] * f;
        out[c] = (uint8_t)(m >= 255.0 ? 255 : (int)m);
    }
    out[3] = (uint8_t)(e + 128);
}

/* Encodes one component of a scanline, Radiance fwritecolrs' way: runs of at least
 * RGBE_MIN_RUN equal bytes (up to 127), literals (up to 128) between them, and a short run
 * written as a run when it reaches the next long one. Returns the bytes written to out. */
static size_t
encode_component(const uint8_t *row, int32_t len, int c, uint8_t *out)
{
    size_t n = 0;
#define ROW(i) row[(size_t)(i)*4 + (size_t)c]
    int32_t j = 0;
    while (j < len) {
        int32_t beg = j, cnt = 0;
        for (; beg < len; beg += cnt) {
            for (cnt = 1; cnt < 127 && beg + cnt < len && ROW(beg + cnt) == ROW(beg); cnt++)
                ;
            if (cnt >= RGBE_MIN_RUN)
                break;
        }
        if (beg - j > 1 && beg - j < RGBE_MIN_RUN) {
            int32_t k = j + 1;
            while (k < beg && ROW(k) == ROW(j))
                k++;
            if (k == beg) {
                out[n++] = (uint8_t)(128 + beg - j);
                out[n++] = ROW(j);
                j = beg;
            }
        }
        while (j < beg) {
            int32_t lit = beg - j > 128 ? 128 : beg - j;
            out[n++] = (uint8_t)lit;
            for (int32_t k = 0; k < lit; k++)
                out[n++] = ROW(j++);
        }
        if (beg < len && cnt >= RGBE_MIN_RUN) {
            out[n++] = (uint8_t)(128 + cnt);
            out[n++] = ROW(beg);
            j = beg + cnt;
        }
    }
#undef ROW
    return n;
}

/* An RGBE file being written: the header is out; each row is converted and encoded as it
 * comes. */
struct gp__rgbe_out {
    gp_ctx *ctx;
    const char *path; /* borrowed */
    FILE *fp;
    int32_t width;
    int32_t rows_done;
    double scale;
    bool rle;
    size_t row_bytes;
    uint8_t *row; /* width * 4: one scanline of RGBE */
    uint8_t *enc; /* its run-length encoding */
};

void
gp__rgbe_out_destroy(gp__rgbe_out *r)
{
    if (r) {
        void *owned[] = {r->enc, r->row, r};
        gp__free_each(r->ctx, owned, 3);
    }
}

gp_status
gp__rgbe_out_begin(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height,
                   double scale, gp__rgbe_out **out)
{
    *out = NULL;
    /* Worst case per component: a literal count byte for every 128 bytes. */
    size_t row_bytes, enc_bytes;
    if (!gp__size_mul((size_t)width, 4, &row_bytes) ||
        !gp__size_add(row_bytes, 4 * ((size_t)width / 128 + 1) + 4, &enc_bytes))
        return gp__fail(ctx, GP_ERR_LIMIT, path, "width %d is too large", (int)width);
    gp__rgbe_out *r = gp__calloc_array(ctx, 1, sizeof *r);
    if (!r)
        return ctx->last_status;
    r->ctx = ctx;
    r->path = path;
    r->fp = fp;
    r->width = width;
    r->scale = scale;
    r->rle = width >= RGBE_RLE_MIN_LEN && width <= RGBE_RLE_MAX_LEN;
    r->row_bytes = row_bytes;
    r->row = gp__alloc(ctx, row_bytes);
    r->enc = r->row ? gp__alloc(ctx, enc_bytes) : NULL;
    if (!r->enc) {
        gp__rgbe_out_destroy(r);
        return ctx->last_status;
    }
    if (fprintf(fp, "#?RADIANCE\nSOFTWARE=glossprint %s\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n",
                gp_version_string(), (int)height, (int)width) < 0) {
        gp__rgbe_out_destroy(r);
        return gp__fail(ctx, GP_ERR_IO, path, "cannot write the header");
    }
    *out = r;
    return GP_OK;
}

gp_status
gp__rgbe_out_rows(gp__rgbe_out *r, int32_t rows, const float *rgb)
{
    const int32_t w = r->width;
    for (int32_t k = 0; k < rows; k++, r->rows_done++) {
        const float *src = rgb + (size_t)k * (size_t)w * 3;
        for (int32_t x = 0; x < w; x++)
            float_to_rgbe(src + (size_t)x * 3, r->scale, r->row + (size_t)x * 4);
        const uint8_t *bytes = r->row;
        size_t n = r->row_bytes;
        if (r->rle) {
            uint8_t *enc = r->enc;
            enc[0] = 2;
            enc[1] = 2;
            enc[2] = (uint8_t)(w >> 8);
            enc[3] = (uint8_t)(w & 0xff);
            n = 4;
            for (int c = 0; c < 4; c++)
                n += encode_component(r->row, w, c, enc + n);
            bytes = enc;
        }
        if (fwrite(bytes, 1, n, r->fp) != n)
            return gp__fail(r->ctx, GP_ERR_IO, r->path, "cannot write scanline %d",
                            (int)r->rows_done);
    }
    return GP_OK;
}
