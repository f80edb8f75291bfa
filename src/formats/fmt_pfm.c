/* SPDX-License-Identifier: MIT */
/*
 * PFM, the portable float map: sniffing, reading rows in place (each at its offset), and the
 * writer.
 *
 * A PFM file is "PF" (three channels) or "Pf" (one), whitespace, the width, whitespace, the
 * height, whitespace, a scale whose sign gives the byte order (negative: little-endian), one
 * whitespace byte, then width * height * channels IEEE floats, rows from the bottom up.
 * The scale's magnitude is ignored, as pfstools, ImageMagick and Netpbm ignore it.
 *
 * Policy: the header is strict (positive decimal sizes, a finite non-zero scale; "#" comments
 * before a field are skipped, as Netpbm's and ImageMagick's readers skip them);
 * a file shorter than its pixels is rejected; bytes after the pixels are ignored with a
 * warning (the header fixes the pixel count, so they cannot be pixels, and a writer that pads
 * or a file with something appended still reads). One tolerance: a "\r\n" after the scale, as
 * Windows writers leave, when the file's size shows that both bytes are header.
 */
#include "formats/decoder.h"
#include "checked.h"
#include "formats/bytes.h"
#include "formats/fmt_pfm.h"
#include "formats/source.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

/* Longest header token accepted and quoted. */
#define PFM_TOKEN_MAX 32

static bool
is_space(uint8_t c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/* Skips whitespace and comments and reads the next token into tok; false at the end of the
 * data. ImageMagick writes the comment it keeps from its input ("#?RADIANCE" for a .hdr) as a
 * Netpbm-style "#" line in the header, and reads such lines itself. */
static bool
next_token(gp__bytes *r, char tok[PFM_TOKEN_MAX + 4])
{
    while (gp__bytes_left(r) > 0 && (is_space(r->data[r->pos]) || r->data[r->pos] == '#')) {
        if (r->data[r->pos] == '#') {
            const uint8_t *nl = memchr(r->data + r->pos, '\n', gp__bytes_left(r));
            r->pos = nl ? (size_t)(nl - r->data) : r->size;
        } else {
            r->pos++;
        }
    }
    size_t n = 0;
    while (gp__bytes_left(r) > 0 && !is_space(r->data[r->pos])) {
        uint8_t c = r->data[r->pos++];
        if (n < PFM_TOKEN_MAX)
            tok[n] = (c >= 0x20 && c < 0x7f) ? (char)c : '?';
        else if (n == PFM_TOKEN_MAX)
            memcpy(tok + n, "...", 3);
        n++;
    }
    tok[n <= PFM_TOKEN_MAX ? n : PFM_TOKEN_MAX + 3] = '\0';
    return n > 0;
}

/* Parses a positive decimal size of at most 12 digits. */
static bool
parse_size(const char *tok, int64_t *out)
{
    int64_t v = 0;
    size_t n = 0;
    for (; tok[n]; n++) {
        if (tok[n] < '0' || tok[n] > '9' || n == 12)
            return false;
        v = v * 10 + (tok[n] - '0');
    }
    *out = v;
    return n > 0;
}

static float
load_float(const uint8_t *p, bool little)
{
    uint32_t u =
        little ? (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24
               : (uint32_t)p[3] | (uint32_t)p[2] << 8 | (uint32_t)p[1] << 16 | (uint32_t)p[0] << 24;
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static void
store_float_le(float f, uint8_t *p)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    p[0] = (uint8_t)u;
    p[1] = (uint8_t)(u >> 8);
    p[2] = (uint8_t)(u >> 16);
    p[3] = (uint8_t)(u >> 24);
}

bool
gp__pfm_sniff(const uint8_t *data, size_t size)
{
    return size >= 3 && data[0] == 'P' && (data[1] == 'F' || data[1] == 'f') && is_space(data[2]);
}

/* The most of a file read for its header: comments may make it long, never this long. */
#define PFM_HEADER_MAX (16u << 20)
/* The most bytes of rows read at once. */
#define PFM_BLOCK_BYTES (4u << 20)

/* What the header said, and where the rows are. */
typedef struct pfm_state {
    gp_ctx *ctx;
    const char *path;
    const gp__source *src;
    int64_t w, h;
    int channels;
    bool little;
    uint64_t data_off;  /* the first byte of the bottom row */
    size_t row_bytes;   /* one stored row */
    uint8_t *block;     /* rows read from a file (NULL in memory) */
    int64_t block_rows; /* rows the block holds */
} pfm_state;

/* True if `data` holds the whole header and the byte after it: the three tokens, the one
 * whitespace byte that ends them, and one more. */
static bool
header_complete(const uint8_t *data, size_t len)
{
    gp__bytes r = {data, len, 2};
    char tok[PFM_TOKEN_MAX + 4];
    for (int k = 0; k < 3; k++)
        if (!next_token(&r, tok))
            return false;
    return r.pos + 1 < len;
}

/* Reads the header from the prefix (which holds all of it, or the whole file) and checks it
 * against the file's size. */
static gp_status
read_header(gp_ctx *ctx, const char *path, const uint8_t *data, size_t len, uint64_t size,
            pfm_state *s)
{
    gp__bytes r = {data, len, 0};
    const uint8_t *magic = gp__bytes_take(&r, 2);
    if (!magic || magic[0] != 'P' || (magic[1] != 'F' && magic[1] != 'f'))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "not a PFM file (no PF or Pf)");
    const int channels = magic[1] == 'F' ? 3 : 1;
    char tok[3][PFM_TOKEN_MAX + 4];
    static const char *const what[3] = {"width", "height", "scale"};
    for (int k = 0; k < 3; k++)
        if (!next_token(&r, tok[k]))
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "truncated in the header: no %s", what[k]);
    int64_t w, h;
    if (!parse_size(tok[0], &w))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "bad width '%s' (a positive decimal number is needed)", tok[0]);
    if (!parse_size(tok[1], &h))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "bad height '%s' (a positive decimal number is needed)", tok[1]);
    char *end;
    double scale = strtod(tok[2], &end);
    if (end == tok[2] || *end != '\0' || !isfinite(scale) || scale == 0)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "bad scale '%s' (a finite non-zero number is needed)", tok[2]);
    /* The token ended at one whitespace byte (or the end); the pixels start right after it. */
    if (!gp__bytes_take(&r, 1))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "truncated after the header: no pixel data");
    gp_status st = gp__ctx_check_image(ctx, path, w, h);
    if (st != GP_OK)
        return st;
    size_t need;
    if (!gp__size_mul3((size_t)w * (size_t)h, (size_t)channels, 4, &need))
        return gp__fail(ctx, GP_ERR_LIMIT, path, "%lldx%lld pixels overflow memory sizes",
                        (long long)w, (long long)h);
    uint64_t left = size - r.pos;
    if (r.data[r.pos - 1] == '\r' && left == (uint64_t)need + 1 && r.pos < len &&
        r.data[r.pos] == '\n') {
        r.pos++;
        left--;
    }
    if (left < need)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "truncated: %lldx%lld pixels need %zu bytes of data, %llu present",
                        (long long)w, (long long)h, need, (unsigned long long)left);
    if (left > need)
        gp__warn(ctx, path, "ignored %llu bytes after the pixel data",
                 (unsigned long long)(left - need));
    s->w = w;
    s->h = h;
    s->channels = channels;
    s->little = scale < 0;
    s->data_off = r.pos;
    s->row_bytes = (size_t)w * (size_t)channels * 4;
    return GP_OK;
}

/* Converts stored rows to float RGB: `src` holds file rows from the bottom up, the first of
 * them image row y0 + rows - 1. */
static void
convert_rows(const pfm_state *s, const uint8_t *src, int64_t rows, float *out)
{
    const int64_t w = s->w;
#pragma omp parallel for schedule(static) num_threads(gp__threads(s->ctx))
    for (int64_t i = 0; i < rows; i++) {
        const uint8_t *row = src + (size_t)(rows - 1 - i) * s->row_bytes;
        float *dst = out + (size_t)i * (size_t)w * 3;
        for (int64_t x = 0; x < w; x++) {
            if (s->channels == 3) {
                for (int c = 0; c < 3; c++)
                    dst[3 * x + c] = load_float(row + 12 * x + 4 * c, s->little);
            } else {
                float v = load_float(row + 4 * x, s->little);
                dst[3 * x] = dst[3 * x + 1] = dst[3 * x + 2] = v;
            }
        }
    }
}

/* Rows are stored from the bottom up: rows [y0, y0 + rows) are one run of the file, read a
 * block at a time, last block first. */
static gp_status
pfm_read(void *state, int32_t y0, int32_t rows, float *out)
{
    pfm_state *s = state;
    for (int64_t done = 0; done < rows;) {
        int64_t n = rows - done < s->block_rows ? rows - done : s->block_rows;
        int64_t top = y0 + done, bottom = top + n - 1;
        uint64_t off = s->data_off + (uint64_t)(s->h - 1 - bottom) * s->row_bytes;
        size_t bytes = (size_t)n * s->row_bytes;
        const uint8_t *src;
        if (s->src->fd < 0) {
            src = s->src->data + off;
        } else {
            size_t got;
            if (!gp__source_pread(s->src, off, s->block, bytes, &got))
                return gp__fail(s->ctx, GP_ERR_IO, s->path, "cannot read rows %lld to %lld: %s",
                                (long long)top, (long long)bottom, strerror(errno));
            if (got < bytes)
                return gp__fail(s->ctx, GP_ERR_BAD_INPUT, s->path,
                                "truncated: rows %lld to %lld end after %zu of %zu bytes (the "
                                "file shrank?)",
                                (long long)top, (long long)bottom, got, bytes);
            src = s->block;
        }
        convert_rows(s, src, n, out + (size_t)done * (size_t)s->w * 3);
        done += n;
    }
    return GP_OK;
}

static void
pfm_close(void *state)
{
    pfm_state *s = state;
    gp__free(s->ctx, s->block);
    gp__free(s->ctx, s);
}

gp_status
gp__pfm_open(gp_ctx *ctx, const char *path, const gp__source *src, gp__decoder *out)
{
    memset(out, 0, sizeof *out);
    uint8_t stack[4096], *owned = NULL;
    const uint8_t *prefix = NULL;
    size_t len = 0;
    gp_status st = gp__source_header(ctx, path, src, PFM_HEADER_MAX, header_complete, stack,
                                     sizeof stack, &prefix, &len, &owned);
    pfm_state h;
    memset(&h, 0, sizeof h);
    if (st == GP_OK)
        st = read_header(ctx, path, prefix, len, src->size, &h);
    gp__free(ctx, owned);
    if (st != GP_OK)
        return st;
    h.ctx = ctx;
    h.path = path;
    h.src = src;
    h.block_rows = (int64_t)(PFM_BLOCK_BYTES / h.row_bytes);
    if (h.block_rows < 1)
        h.block_rows = 1;
    if (h.block_rows > h.h)
        h.block_rows = h.h;
    pfm_state *s = gp__alloc(ctx, sizeof *s);
    if (!s)
        return ctx->last_status;
    *s = h;
    if (src->fd >= 0) {
        s->block = gp__alloc_array(ctx, (size_t)s->block_rows, s->row_bytes);
        if (!s->block)
            st = ctx->last_status;
    }
    gp_image_info *info = &out->info;
    info->format = GP_FORMAT_PFM;
    snprintf(info->channels, sizeof info->channels, "%s", s->channels == 3 ? "R,G,B" : "Y");
    snprintf(info->pixel_type, sizeof info->pixel_type, "float32");
    snprintf(info->compression, sizeof info->compression, "none");
    snprintf(info->note, sizeof info->note, "%s-endian", s->little ? "little" : "big");
    return gp__decoder_take(out, st, (int32_t)s->w, (int32_t)s->h, s, pfm_read, pfm_close);
}

/* A PFM file being written: the header is out and each row goes to its place, counted from the
 * bottom, so rows can come top to bottom without the image being held. */
struct gp__pfm_out {
    gp_ctx *ctx;
    const char *path; /* borrowed */
    FILE *fp;
    int32_t width, height;
    int32_t rows_done;
    float scale;
    long header_bytes;
    uint8_t *row; /* width * 12 */
};

void
gp__pfm_out_destroy(gp__pfm_out *p)
{
    if (p) {
        void *owned[] = {p->row, p};
        gp__free_each(p->ctx, owned, 2);
    }
}

gp_status
gp__pfm_out_begin(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height,
                  double scale, gp__pfm_out **out)
{
    *out = NULL;
    size_t row_bytes, total;
    if (!gp__size_mul((size_t)width, 12, &row_bytes) ||
        !gp__size_mul(row_bytes, (size_t)height, &total) || total > (size_t)INT64_MAX / 2)
        return gp__fail(ctx, GP_ERR_LIMIT, path, "%dx%d pixels overflow file offsets", (int)width,
                        (int)height);
    gp__pfm_out *p = gp__calloc_array(ctx, 1, sizeof *p);
    if (!p)
        return ctx->last_status;
    p->ctx = ctx;
    p->path = path;
    p->fp = fp;
    p->width = width;
    p->height = height;
    p->scale = (float)scale;
    p->row = gp__alloc(ctx, row_bytes);
    if (!p->row) {
        gp__pfm_out_destroy(p);
        return ctx->last_status;
    }
    /* A negative scale says little-endian; 1.0 is the scale every reader assumes anyway. */
    int n = fprintf(fp, "PF\n%d %d\n-1.0\n", (int)width, (int)height);
    if (n < 0) {
        gp__pfm_out_destroy(p);
        return gp__fail(ctx, GP_ERR_IO, path, "cannot write the header");
    }
    p->header_bytes = n;
    *out = p;
    return GP_OK;
}

gp_status
gp__pfm_out_rows(gp__pfm_out *p, int32_t rows, const float *rgb)
{
    const size_t w = (size_t)p->width, row_bytes = w * 12;
    for (int32_t k = 0; k < rows; k++, p->rows_done++) {
        const float *src = rgb + (size_t)k * w * 3;
        for (size_t i = 0; i < w * 3; i++)
            store_float_le(src[i] * p->scale, p->row + 4 * i);
        /* Rows are stored from the bottom up: row y is the (height - 1 - y)th of the file. */
        off_t at =
            (off_t)p->header_bytes + (off_t)(p->height - 1 - p->rows_done) * (off_t)row_bytes;
        if (fseeko(p->fp, at, SEEK_SET) != 0 || fwrite(p->row, 12, w, p->fp) != w)
            return gp__fail(p->ctx, GP_ERR_IO, p->path, "cannot write row %d: %s",
                            (int)p->rows_done, strerror(errno));
    }
    return GP_OK;
}
