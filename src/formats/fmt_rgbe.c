/* SPDX-License-Identifier: MIT */
/*
 * Radiance RGBE (.hdr, .pic): sniffing, and decoding scanlines in order from a read-ahead
 * window over the file (the writer is fmt_rgbe_write.c).
 *
 * The reader follows Radiance's own (src/common/header.c, resolu.c and color.c of Radiance 5):
 * the header is any number of text lines ended by an empty line, the "#?PROGRAM" magic line is
 * optional, the resolution string may name the axes in any of the eight orders, scanlines may be
 * flat, old-style run-length encoded ("1 1 1 n" repeats the previous pixel) or new-style ("2 2
 * hi lo", then four runs of components), freely mixed, and a component m with exponent e decodes
 * to (m + 0.5) * 2^(e - 136). Sniffing is tolerant; everything after it is validated strictly:
 * where Radiance would read past a run's end or repeat a pixel that is not there, we stop with a
 * message naming the scanline.
 *
 * Scanlines are numbered from 0 in file order in messages; pixels from 0 along the scanline.
 */
#include "formats/decoder.h"
#include "checked.h"
#include "formats/bytes.h"
#include "formats/fmt_rgbe.h"
#include "formats/source.h"
#include "image/color.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Radiance writes new-style RLE only for scanlines of this many pixels (color.c MINELEN and
 * MAXELEN): shorter ones do not gain, longer ones do not fit the 15-bit length. */
#define RGBE_RLE_MIN_LEN 8
#define RGBE_RLE_MAX_LEN 0x7fff
/* Longest header line or resolution string quoted in a message. */
#define RGBE_QUOTE_MAX 48

/* Resolution-string flags (Radiance resolu.h). */
#define RGBE_XDECR 1
#define RGBE_YDECR 2
#define RGBE_YMAJOR 4

/* What the header and resolution string said. */
typedef struct rgbe_header {
    bool xyze;                           /* FORMAT=32-bit_rle_xyze: the pixels are CIE XYZ */
    double exposure;                     /* product of every EXPOSURE= line */
    double colorcorr[3];                 /* per-channel product of every COLORCORR= line */
    bool has_primaries;                  /* a PRIMARIES= line that is not all zero */
    float primaries[8];                  /* rx ry gx gy bx by wx wy */
    int order;                           /* RGBE_XDECR | RGBE_YDECR | RGBE_YMAJOR */
    int64_t xres, yres;                  /* the picture's width and height */
    char resolution[RGBE_QUOTE_MAX + 8]; /* the resolution string, for messages */
} rgbe_header;

/* State of the pixel decoder: the cursor and where it is, for messages. */
typedef struct rgbe_decoder {
    gp_ctx *ctx;
    const char *path;
    gp__cursor c;
    int32_t len;      /* pixels per scanline */
    int64_t nscan;    /* scanlines in the file */
    int64_t scanline; /* the one being decoded */
    bool used_runs;   /* the last scanline decoded used new- or old-style runs */
} rgbe_decoder;

/* Copies at most RGBE_QUOTE_MAX bytes of a line into `out`, replacing what is not printable
 * ASCII with '?', so that a quoted line cannot break the one-line message. */
static void
quote_line(const uint8_t *s, size_t n, char *out, size_t out_size)
{
    size_t k = 0;
    for (size_t i = 0; i < n && k + 4 < out_size; i++) {
        if (i == RGBE_QUOTE_MAX) {
            memcpy(out + k, "...", 3);
            k += 3;
            break;
        }
        out[k++] = (s[i] >= 0x20 && s[i] < 0x7f) ? (char)s[i] : '?';
    }
    out[k] = '\0';
}

static bool
is_blank(uint8_t c)
{
    return c == ' ' || c == '\t' || c == '\r';
}

/* Parses exactly `count` finite numbers separated by blanks from s[0..n), nothing else. */
static bool
parse_numbers(const uint8_t *s, size_t n, int count, double *out)
{
    char buf[256];
    if (n >= sizeof buf)
        return false;
    memcpy(buf, s, n);
    buf[n] = '\0';
    char *p = buf;
    for (int i = 0; i < count; i++) {
        while (*p && is_blank((uint8_t)*p))
            p++;
        if (!*p)
            return false;
        char *end;
        out[i] = strtod(p, &end);
        if (end == p || !isfinite(out[i]))
            return false;
        p = end;
        /* Numbers must be separated: "1.0.5" is not two numbers. */
        if (*p && !is_blank((uint8_t)*p))
            return false;
    }
    while (*p && is_blank((uint8_t)*p))
        p++;
    return *p == '\0';
}

/* Parses an unsigned decimal of at most 12 digits at s[*i], moving *i past it. */
static bool
parse_count(const uint8_t *s, size_t n, size_t *i, int64_t *out)
{
    int64_t v = 0;
    size_t start = *i;
    while (*i < n && s[*i] >= '0' && s[*i] <= '9') {
        if (*i - start == 12)
            return false;
        v = v * 10 + (s[*i] - '0');
        (*i)++;
    }
    *out = v;
    return *i > start;
}

/* Parses one of the eight resolution strings, "[+-][XY] N [+-][YX] M" (Radiance str2resolu,
 * which is looser: it finds the X and Y anywhere and atoi()s what follows). */
static bool
parse_resolution(const uint8_t *s, size_t n, rgbe_header *h)
{
    size_t i = 0;
    char axis[2];
    int64_t value[2];
    int sign[2];
    for (int k = 0; k < 2; k++) {
        if (k == 1) {
            if (i >= n || !is_blank(s[i]))
                return false;
            while (i < n && is_blank(s[i]))
                i++;
        }
        if (i + 2 > n || (s[i] != '+' && s[i] != '-') || (s[i + 1] != 'X' && s[i + 1] != 'Y'))
            return false;
        sign[k] = s[i] == '-' ? -1 : 1;
        axis[k] = (char)s[i + 1];
        i += 2;
        if (i >= n || !is_blank(s[i]))
            return false;
        while (i < n && is_blank(s[i]))
            i++;
        if (!parse_count(s, n, &i, &value[k]))
            return false;
    }
    while (i < n && is_blank(s[i]))
        i++;
    if (i != n || axis[0] == axis[1])
        return false;
    /* The first axis named is the slow one: "-Y N +X M" stores rows, "+X M -Y N" columns. */
    int kx = axis[0] == 'X' ? 0 : 1, ky = 1 - kx;
    h->order = (axis[0] == 'Y' ? RGBE_YMAJOR : 0) | (sign[kx] < 0 ? RGBE_XDECR : 0) |
               (sign[ky] < 0 ? RGBE_YDECR : 0);
    h->xres = value[kx];
    h->yres = value[ky];
    return true;
}

static bool
has_prefix(const uint8_t *s, size_t n, const char *prefix)
{
    size_t k = strlen(prefix);
    return n >= k && memcmp(s, prefix, k) == 0;
}

/* Acts on one header line s[0..n) (its newline and any CR removed); `line` is its number from
 * 1 for messages. Lines that are not variables we use (comments, commands that made the file,
 * VIEW=, SOFTWARE=, PIXASPECT=, GAMMA=, CAPDATE=, ...) are ignored, as Radiance does. */
static gp_status
header_line(gp_ctx *ctx, const char *path, const uint8_t *s, size_t n, int line, rgbe_header *h)
{
    char quoted[RGBE_QUOTE_MAX + 8];
    if (has_prefix(s, n, "FORMAT=")) {
        size_t a = 7, b = n;
        while (a < b && is_blank(s[a]))
            a++;
        while (b > a && is_blank(s[b - 1]))
            b--;
        quote_line(s + a, b - a, quoted, sizeof quoted);
        if (b - a == 15 && memcmp(s + a, "32-bit_rle_rgbe", 15) == 0)
            h->xyze = false;
        else if (b - a == 15 && memcmp(s + a, "32-bit_rle_xyze", 15) == 0)
            h->xyze = true;
        else
            return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                            "header line %d: unsupported FORMAT '%s' (supported: "
                            "32-bit_rle_rgbe, 32-bit_rle_xyze)",
                            line, quoted);
        return GP_OK;
    }
    double v[8];
    if (has_prefix(s, n, "EXPOSURE=")) {
        if (!parse_numbers(s + 9, n - 9, 1, v) || !(v[0] > 0)) {
            quote_line(s, n, quoted, sizeof quoted);
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "header line %d: bad EXPOSURE '%s' (a positive number is needed)", line,
                            quoted);
        }
        /* Radiance's programs multiply the exposure they apply into one cumulative value. */
        h->exposure *= v[0];
        return GP_OK;
    }
    if (has_prefix(s, n, "COLORCORR=")) {
        if (!parse_numbers(s + 10, n - 10, 3, v) || !(v[0] > 0 && v[1] > 0 && v[2] > 0)) {
            quote_line(s, n, quoted, sizeof quoted);
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "header line %d: bad COLORCORR '%s' (three positive numbers are "
                            "needed)",
                            line, quoted);
        }
        for (int c = 0; c < 3; c++)
            h->colorcorr[c] *= v[c];
        return GP_OK;
    }
    if (has_prefix(s, n, "PRIMARIES=")) {
        if (!parse_numbers(s + 10, n - 10, 8, v)) {
            quote_line(s, n, quoted, sizeof quoted);
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "header line %d: bad PRIMARIES '%s' (eight numbers are needed)", line,
                            quoted);
        }
        /* ImageMagick writes "PRIMARIES=0 0 0 0 0 0 0 0" when it knows none: that is absent. */
        bool zero = true;
        for (int k = 0; k < 8; k++)
            if (v[k] != 0)
                zero = false;
        h->has_primaries = !zero;
        for (int k = 0; k < 8; k++)
            h->primaries[k] = (float)v[k];
        return GP_OK;
    }
    return GP_OK;
}

/* Reads the header and the resolution string; leaves r->pos at the first pixel byte. */
static gp_status
read_header(gp_ctx *ctx, const char *path, gp__bytes *r, rgbe_header *h)
{
    memset(h, 0, sizeof *h);
    h->exposure = 1.0;
    h->colorcorr[0] = h->colorcorr[1] = h->colorcorr[2] = 1.0;
    char quoted[RGBE_QUOTE_MAX + 8];
    for (int line = 1;; line++) {
        const uint8_t *s = r->data + r->pos;
        size_t left = gp__bytes_left(r);
        const uint8_t *nl = memchr(s, '\n', left);
        if (!nl)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "truncated in the header at line %d: no blank line after the header",
                            line);
        size_t n = (size_t)(nl - s);
        gp__bytes_take(r, n + 1);
        if (n > 0 && s[n - 1] == '\r')
            n--;
        if (n == 0)
            break;
        if (line == 1 && n >= 2 && s[0] == '#' && s[1] == '?')
            continue; /* "#?RADIANCE", "#?RGBE", or any other program's name */
        /* Header lines are text. Binary bytes, or a resolution string, mean that the pixels
         * have begun without the blank line that must end the header. */
        for (size_t i = 0; i < n; i++)
            if ((s[i] < 0x20 && s[i] != '\t') || s[i] == 0x7f)
                return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                                "no blank line after the header (binary data in line %d)", line);
        rgbe_header probe;
        if (parse_resolution(s, n, &probe)) {
            quote_line(s, n, quoted, sizeof quoted);
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "no blank line after the header (line %d is the resolution string "
                            "'%s')",
                            line, quoted);
        }
        gp_status st = header_line(ctx, path, s, n, line, h);
        if (st != GP_OK)
            return st;
    }
    const uint8_t *s = r->data + r->pos;
    size_t left = gp__bytes_left(r);
    if (left == 0)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "truncated after the header: no resolution string");
    const uint8_t *nl = memchr(s, '\n', left < 256 ? left : 256);
    size_t n = nl ? (size_t)(nl - s) : (left < 256 ? left : 256);
    quote_line(s, n, h->resolution, sizeof h->resolution);
    if (!nl && left < 256)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "truncated in the resolution string '%s'",
                        h->resolution);
    if (!nl || !parse_resolution(s, n, h))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "bad resolution string '%s' (expected e.g. '-Y 512 +X 768')",
                        h->resolution);
    if (h->xres == 0 || h->yres == 0)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "bad resolution string '%s': zero %s",
                        h->resolution, h->xres == 0 ? "width" : "height");
    gp__bytes_take(r, n + 1);
    return GP_OK;
}

static gp_status
truncated(rgbe_decoder *d)
{
    if (d->c.failed)
        return gp__fail(d->ctx, GP_ERR_IO, d->path, "cannot read scanline %lld of %lld: %s",
                        (long long)d->scanline, (long long)d->nscan, strerror(errno));
    return gp__fail(d->ctx, GP_ERR_BAD_INPUT, d->path, "truncated in scanline %lld of %lld",
                    (long long)d->scanline, (long long)d->nscan);
}

/* Decodes a new-style scanline, its 4-byte marker already consumed: each of the four
 * components in turn as runs (a count byte above 128, then the byte to repeat count-128 times)
 * and literals (a count of 1..128, then that many bytes). */
static gp_status
decode_new_rle(rgbe_decoder *d, uint8_t *out)
{
    const int32_t len = d->len;
    for (int c = 0; c < 4; c++) {
        for (int32_t j = 0; j < len;) {
            const uint8_t *code = gp__cursor_take(&d->c, 1);
            if (!code)
                return truncated(d);
            int32_t count = *code > 128 ? *code - 128 : *code;
            if (count == 0)
                return gp__fail(d->ctx, GP_ERR_BAD_INPUT, d->path,
                                "scanline %lld: zero-length run in component %d at pixel %d",
                                (long long)d->scanline, c, (int)j);
            if (count > len - j)
                return gp__fail(d->ctx, GP_ERR_BAD_INPUT, d->path,
                                "scanline %lld: %s of %d at pixel %d exceeds scanline length %d",
                                (long long)d->scanline, *code > 128 ? "run" : "literal", (int)count,
                                (int)j, (int)len);
            const uint8_t *v = gp__cursor_take(&d->c, *code > 128 ? 1 : (size_t)count);
            if (!v)
                return truncated(d);
            for (int32_t k = 0; k < count; k++, j++)
                out[(size_t)j * 4 + (size_t)c] = *code > 128 ? v[0] : v[k];
        }
    }
    return GP_OK;
}

/* Decodes a flat or old-style scanline: 4-byte pixels, where "1 1 1 n" repeats the previous
 * pixel n times, and consecutive repeats add higher bytes of the count (Radiance oldreadcolrs).
 */
static gp_status
decode_old(rgbe_decoder *d, uint8_t *out, bool *used_runs)
{
    const int32_t len = d->len;
    int shift = 0;
    for (int32_t j = 0; j < len;) {
        const uint8_t *p = gp__cursor_take(&d->c, 4);
        if (!p)
            return truncated(d);
        if (p[0] == 1 && p[1] == 1 && p[2] == 1) {
            /* Radiance copies from before the scanline's start here, which is undefined. */
            if (j == 0)
                return gp__fail(d->ctx, GP_ERR_BAD_INPUT, d->path,
                                "scanline %lld: repeat with no pixel before it",
                                (long long)d->scanline);
            if (shift > 16)
                return gp__fail(d->ctx, GP_ERR_BAD_INPUT, d->path,
                                "scanline %lld: more than three repeat bytes at pixel %d",
                                (long long)d->scanline, (int)j);
            uint64_t count = (uint64_t)p[3] << shift;
            if (count == 0)
                return gp__fail(d->ctx, GP_ERR_BAD_INPUT, d->path,
                                "scanline %lld: zero-length repeat at pixel %d",
                                (long long)d->scanline, (int)j);
            if (count > (uint64_t)(len - j))
                return gp__fail(d->ctx, GP_ERR_BAD_INPUT, d->path,
                                "scanline %lld: run of %llu at pixel %d exceeds scanline "
                                "length %d",
                                (long long)d->scanline, (unsigned long long)count, (int)j,
                                (int)len);
            for (uint64_t k = 0; k < count; k++, j++)
                memcpy(out + (size_t)j * 4, out + (size_t)(j - 1) * 4, 4);
            shift += 8;
            *used_runs = true;
        } else {
            memcpy(out + (size_t)j * 4, p, 4);
            j++;
            shift = 0;
        }
    }
    return GP_OK;
}

/* Decodes one scanline of d->len pixels into out (4 bytes per pixel). */
static gp_status
decode_scanline(rgbe_decoder *d, uint8_t *out)
{
    const int32_t len = d->len;
    const uint8_t *p;
    if (len >= RGBE_RLE_MIN_LEN && len <= RGBE_RLE_MAX_LEN && (p = gp__cursor_peek(&d->c, 4))) {
        /* A flat pixel may begin 2 2 too; its blue byte then has the top bit set. */
        if (p[0] == 2 && p[1] == 2 && !(p[2] & 0x80)) {
            int32_t n = (int32_t)p[2] << 8 | p[3];
            if (n != len)
                return gp__fail(d->ctx, GP_ERR_BAD_INPUT, d->path,
                                "scanline %lld: run-length scanline of %d pixels, expected %d",
                                (long long)d->scanline, (int)n, (int)len);
            gp__cursor_take(&d->c, 4);
            d->used_runs = true;
            return decode_new_rle(d, out);
        }
    }
    d->used_runs = false;
    return decode_old(d, out, &d->used_runs);
}

/* The fewest bytes a scanline of `len` pixels can take: one pixel and, for more, one repeat
 * (new-style RLE takes at least 4 + 4 * 2 bytes). Checked before allocating, so that a short
 * file cannot make us allocate for a picture it does not hold. */
static size_t
min_scanline_bytes(int32_t len)
{
    return len > 1 ? 8 : 4;
}

bool
gp__rgbe_sniff(const uint8_t *data, size_t size)
{
    if (size >= 2 && data[0] == '#' && data[1] == '?')
        return true;
    /* Radiance's header reader needs no magic line, and some writers leave it out: accept a
     * file that opens with a header variable only Radiance files carry. */
    static const char *const vars[] = {
        "FORMAT=32-bit_rle_", "EXPOSURE=", "COLORCORR=", "PRIMARIES=",
        "PIXASPECT=",         "SOFTWARE=", "VIEW="};
    for (size_t i = 0; i < sizeof vars / sizeof vars[0]; i++)
        if (has_prefix(data, size, vars[i]))
            return true;
    return false;
}

/* The most of a file read for its header. */
#define RGBE_HEADER_MAX (16u << 20)
/* The read-ahead window over the scanlines of a file. */
#define RGBE_WINDOW (1u << 20)
/* A scanline whose offset is remembered, every this many: going back costs at most as many. */
#define RGBE_MARK_EVERY 64

/* True if `data` holds the header, its blank line and the resolution string's line. */
static bool
header_complete(const uint8_t *data, size_t len)
{
    size_t i = 0;
    for (;;) {
        const uint8_t *nl = memchr(data + i, '\n', len - i);
        if (!nl)
            return false;
        size_t n = (size_t)(nl - (data + i));
        bool blank = n == 0 || (n == 1 && data[i] == '\r');
        i = (size_t)(nl - data) + 1;
        if (blank)
            break;
    }
    size_t left = len - i;
    return left >= 256 || memchr(data + i, '\n', left) != NULL;
}

/* The reader's state: the header, the scanline decoder, and the offsets of the scanlines it
 * has passed. */
typedef struct rgbe_state {
    rgbe_header h;
    rgbe_decoder d;
    gp_image_info *info; /* the reader's, for the compression once every scanline is seen */
    uint64_t *marks;     /* marks[k]: offset of scanline k * RGBE_MARK_EVERY */
    int64_t marks_known; /* marks[0 .. marks_known) are known */
    int64_t next;        /* the scanline the cursor is at */
    int64_t frontier;    /* scanlines 0 .. frontier have each been decoded once */
    int64_t rle_lines;   /* of those, the ones that used runs */
    uint8_t *line;       /* one decoded scanline */
    uint8_t *whole;      /* column-major files: every scanline, decoded once */
    float unit[256], mult[3];
} rgbe_state;

/* One RGBE pixel as float: (m + 0.5) * 2^(e - 136), divided by the header's exposure and
 * colour correction (Radiance colr_color; its tools divide by EXPOSURE and COLORCORR to
 * recover the original values). */
static inline void
to_float(const rgbe_state *s, const uint8_t *src, float *p)
{
    float u = s->unit[src[3]];
    for (int c = 0; c < 3; c++)
        p[c] = src[3] ? ((float)src[c] + 0.5f) * u * s->mult[c] : 0.0f;
}

/* Decodes scanline d.scanline at the cursor into s->line, remembering where the scanlines
 * start and what the first pass found. */
static gp_status
next_scanline(rgbe_state *s)
{
    rgbe_decoder *d = &s->d;
    int64_t k = d->scanline;
    if (k % RGBE_MARK_EVERY == 0 && k / RGBE_MARK_EVERY == s->marks_known)
        s->marks[s->marks_known++] = gp__cursor_tell(&d->c);
    gp_status st = decode_scanline(d, s->line);
    if (st != GP_OK) {
        s->next = -1; /* the cursor stopped inside the scanline: the next read seeks */
        return st;
    }
    if (k == s->frontier) {
        s->frontier++;
        s->rle_lines += d->used_runs;
        if (s->frontier == d->nscan)
            snprintf(s->info->compression, sizeof s->info->compression, "%s",
                     s->rle_lines == d->nscan ? "rle" : (s->rle_lines == 0 ? "flat" : "mixed"));
    }
    d->scanline++;
    s->next = d->scanline;
    return GP_OK;
}

/* Puts the cursor at scanline k: from where it is if that is before k, else from the last
 * remembered scanline at or before k, decoding the ones between. */
static gp_status
seek_scanline(rgbe_state *s, int64_t k)
{
    rgbe_decoder *d = &s->d;
    int64_t mark = k / RGBE_MARK_EVERY;
    if (mark >= s->marks_known)
        mark = s->marks_known - 1;
    if (!(s->next <= k && s->next >= mark * RGBE_MARK_EVERY)) {
        gp__cursor_seek(&d->c, s->marks[mark]);
        d->scanline = s->next = mark * RGBE_MARK_EVERY;
    }
    gp_status st = GP_OK;
    while (st == GP_OK && d->scanline < k)
        st = next_scanline(s);
    return st;
}

static gp_status
rgbe_read(void *state, int32_t y0, int32_t rows, float *out)
{
    rgbe_state *s = state;
    const rgbe_header *h = &s->h;
    const int64_t w = h->xres, hgt = h->yres;
    const bool xdecr = (h->order & RGBE_XDECR) != 0, ydecr = (h->order & RGBE_YDECR) != 0;
    gp_status st = GP_OK;
    if (!(h->order & RGBE_YMAJOR)) {
        /* Each scanline is a column: every row needs all of them, so they are decoded once. */
        const size_t len = (size_t)s->d.len;
        if (s->frontier < s->d.nscan) {
            st = seek_scanline(s, 0);
            for (int64_t k = 0; k < s->d.nscan && st == GP_OK; k++) {
                st = next_scanline(s);
                if (st == GP_OK)
                    memcpy(s->whole + (size_t)k * len * 4, s->line, len * 4);
            }
        }
        for (int32_t r = 0; r < rows && st == GP_OK; r++) {
            int64_t y = y0 + r, i = ydecr ? y : hgt - 1 - y;
            float *dst = out + (size_t)r * (size_t)w * 3;
            for (int64_t x = 0; x < w; x++) {
                int64_t k = xdecr ? w - 1 - x : x;
                to_float(s, s->whole + ((size_t)k * len + (size_t)i) * 4, dst + x * 3);
            }
        }
        return st;
    }
    /* Radiance's y axis points up: a decreasing Y (-Y) starts at the top row. */
    int64_t first = ydecr ? y0 : hgt - (y0 + rows);
    st = seek_scanline(s, first);
    for (int32_t r = 0; r < rows && st == GP_OK; r++) {
        int64_t k = s->d.scanline;
        st = next_scanline(s);
        if (st != GP_OK)
            break;
        int64_t y = ydecr ? k : hgt - 1 - k;
        float *dst = out + (size_t)(y - y0) * (size_t)w * 3;
        for (int64_t i = 0; i < w; i++) {
            int64_t x = xdecr ? w - 1 - i : i;
            to_float(s, s->line + (size_t)i * 4, dst + x * 3);
        }
    }
    return st;
}

static void
rgbe_close(void *state)
{
    rgbe_state *s = state;
    gp_ctx *ctx = s->d.ctx;
    gp__cursor_free(ctx, &s->d.c);
    gp__free(ctx, s->marks);
    gp__free(ctx, s->line);
    gp__free(ctx, s->whole);
    gp__free(ctx, s);
}

/* Reads the header and checks it against the file's size, allocating nothing: *data_off is
 * where the scanlines start. */
static gp_status
rgbe_header_read(gp_ctx *ctx, const char *path, const gp__source *src, rgbe_header *h,
                 uint64_t *data_off)
{
    uint8_t stack[4096], *owned = NULL;
    const uint8_t *prefix = NULL;
    size_t plen = 0;
    gp_status st = gp__source_header(ctx, path, src, RGBE_HEADER_MAX, header_complete, stack,
                                     sizeof stack, &prefix, &plen, &owned);
    gp__bytes r = {prefix, plen, 0};
    if (st == GP_OK)
        st = read_header(ctx, path, &r, h);
    gp__free(ctx, owned);
    if (st == GP_OK)
        st = gp__ctx_check_image(ctx, path, h->xres, h->yres);
    if (st != GP_OK)
        return st;
    const bool ymajor = (h->order & RGBE_YMAJOR) != 0;
    int32_t len = (int32_t)(ymajor ? h->xres : h->yres);
    int64_t nscan = ymajor ? h->yres : h->xres;
    uint64_t left = src->size - r.pos;
    size_t need;
    if (!gp__size_mul((size_t)nscan, min_scanline_bytes(len), &need) || left < need)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "truncated: %lld scanlines of %d pixels need at least %zu bytes, %llu "
                        "remain",
                        (long long)nscan, (int)len, need, (unsigned long long)left);
    *data_off = r.pos;
    return GP_OK;
}

/* Sets up the decoder after the header, and says what the header said. */
static gp_status
rgbe_setup(gp_ctx *ctx, const char *path, const gp__source *src, uint64_t data_off, rgbe_state *s,
           gp__decoder *out)
{
    const rgbe_header *h = &s->h;
    const bool ymajor = (h->order & RGBE_YMAJOR) != 0;
    rgbe_decoder *d = &s->d;
    d->ctx = ctx;
    d->path = path;
    d->len = (int32_t)(ymajor ? h->xres : h->yres);
    d->nscan = ymajor ? h->yres : h->xres;
    gp_status st = gp__cursor_init(ctx, &d->c, src, data_off, RGBE_WINDOW);
    if (st != GP_OK)
        return st;
    s->marks = gp__alloc_array(ctx, (size_t)(d->nscan / RGBE_MARK_EVERY + 1), sizeof *s->marks);
    s->line = s->marks ? gp__alloc_array(ctx, (size_t)d->len, 4) : NULL;
    if (!s->line)
        return ctx->last_status;
    s->marks[0] = data_off;
    s->marks_known = 1;
    if (!ymajor) {
        s->whole = gp__alloc_array(ctx, (size_t)h->xres * (size_t)h->yres, 4);
        if (!s->whole)
            return ctx->last_status;
    }
    s->unit[0] = 0.0f;
    for (int e = 1; e < 256; e++)
        s->unit[e] = (float)ldexp(1.0, e - (128 + 8));
    for (int c = 0; c < 3; c++)
        s->mult[c] = (float)(1.0 / (h->exposure * h->colorcorr[c]));
    if (h->xyze) {
        /* XYZ as pfstools and ImageMagick read it, relative to D65. (Radiance's own RGB<->XYZ
         * uses an equal-energy white; no writer we know relies on the difference.) */
        out->convert = true;
        gp__xyz_matrix(out->matrix);
        if (h->has_primaries)
            gp__warn(ctx, path, "PRIMARIES ignored: the pixels are CIE XYZ");
    } else if (h->has_primaries) {
        st = gp__primaries_matrix(ctx, path, h->primaries, &out->convert, out->matrix);
        if (st != GP_OK)
            return st;
    }
    gp_image_info *info = &out->info;
    info->format = GP_FORMAT_RGBE;
    snprintf(info->channels, sizeof info->channels, "%s", h->xyze ? "X,Y,Z" : "R,G,B");
    snprintf(info->pixel_type, sizeof info->pixel_type, "rgbe");
    /* Known once every scanline has been decoded; until then, what the first one says. */
    const uint8_t *p = gp__cursor_peek(&d->c, 4);
    bool rle = p && p[0] == 2 && p[1] == 2 && !(p[2] & 0x80);
    snprintf(info->compression, sizeof info->compression, "%s", rle ? "rle" : "flat");
    if (h->has_primaries && !h->xyze) {
        info->has_chromaticities = 1;
        memcpy(info->chromaticities, h->primaries, sizeof h->primaries);
    }
    if (h->order != (RGBE_YMAJOR | RGBE_YDECR))
        snprintf(info->note, sizeof info->note, "resolution string '%s' turned to -Y %lld +X %lld",
                 h->resolution, (long long)h->yres, (long long)h->xres);
    s->info = info;
    return GP_OK;
}

gp_status
gp__rgbe_open(gp_ctx *ctx, const char *path, const gp__source *src, gp__decoder *out)
{
    memset(out, 0, sizeof *out);
    rgbe_header h;
    uint64_t data_off;
    gp_status st = rgbe_header_read(ctx, path, src, &h, &data_off);
    if (st != GP_OK)
        return st;
    rgbe_state *s = gp__calloc_array(ctx, 1, sizeof *s);
    if (!s)
        return ctx->last_status;
    s->h = h;
    s->d.ctx = ctx;
    st = rgbe_setup(ctx, path, src, data_off, s, out);
    return gp__decoder_take(out, st, (int32_t)s->h.xres, (int32_t)s->h.yres, s, rgbe_read,
                            rgbe_close);
}
