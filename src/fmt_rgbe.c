/* SPDX-License-Identifier: MIT */
/*
 * Radiance RGBE (.hdr, .pic): sniffing, decoding a whole file held in memory, and the
 * run-length-encoding writer.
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
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Radiance writes new-style RLE only for scanlines of this many pixels (color.c MINELEN and
 * MAXELEN): shorter ones do not gain, longer ones do not fit the 15-bit length. */
#define RGBE_RLE_MIN_LEN 8
#define RGBE_RLE_MAX_LEN 0x7fff
/* Radiance's writer never starts a run of fewer than this many equal bytes (color.c MINRUN). */
#define RGBE_MIN_RUN 4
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
    gp__reader r;
    int32_t len;       /* pixels per scanline */
    int64_t nscan;     /* scanlines in the file */
    int64_t scanline;  /* the one being decoded */
    int64_t rle_lines; /* scanlines that used new- or old-style runs */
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
read_header(gp_ctx *ctx, const char *path, gp__reader *r, rgbe_header *h)
{
    memset(h, 0, sizeof *h);
    h->exposure = 1.0;
    h->colorcorr[0] = h->colorcorr[1] = h->colorcorr[2] = 1.0;
    char quoted[RGBE_QUOTE_MAX + 8];
    for (int line = 1;; line++) {
        const uint8_t *s = r->data + r->pos;
        size_t left = gp__reader_left(r);
        const uint8_t *nl = memchr(s, '\n', left);
        if (!nl)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "truncated in the header at line %d: no blank line after the header",
                            line);
        size_t n = (size_t)(nl - s);
        gp__reader_take(r, n + 1);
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
    size_t left = gp__reader_left(r);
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
    gp__reader_take(r, n + 1);
    return GP_OK;
}

static gp_status
truncated(rgbe_decoder *d)
{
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
            const uint8_t *code = gp__reader_take(&d->r, 1);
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
            const uint8_t *v = gp__reader_take(&d->r, *code > 128 ? 1 : (size_t)count);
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
        const uint8_t *p = gp__reader_take(&d->r, 4);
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
    if (len >= RGBE_RLE_MIN_LEN && len <= RGBE_RLE_MAX_LEN && gp__reader_left(&d->r) >= 4) {
        const uint8_t *p = d->r.data + d->r.pos;
        /* A flat pixel may begin 2 2 too; its blue byte then has the top bit set. */
        if (p[0] == 2 && p[1] == 2 && !(p[2] & 0x80)) {
            int32_t n = (int32_t)p[2] << 8 | p[3];
            if (n != len)
                return gp__fail(d->ctx, GP_ERR_BAD_INPUT, d->path,
                                "scanline %lld: run-length scanline of %d pixels, expected %d",
                                (long long)d->scanline, (int)n, (int)len);
            gp__reader_take(&d->r, 4);
            d->rle_lines++;
            return decode_new_rle(d, out);
        }
    }
    bool used_runs = false;
    gp_status st = decode_old(d, out, &used_runs);
    if (used_runs)
        d->rle_lines++;
    return st;
}

/* The fewest bytes a scanline of `len` pixels can take: one pixel and, for more, one repeat
 * (new-style RLE takes at least 4 + 4 * 2 bytes). Checked before allocating, so that a short
 * file cannot make us allocate for a picture it does not hold. */
static size_t
min_scanline_bytes(int32_t len)
{
    return len > 1 ? 8 : 4;
}

/* Converts the decoded RGBE bytes, in file order, to float pixels top to bottom, left to right,
 * dividing by the header's exposure and colour correction (Radiance colr_color, and its tools
 * divide by EXPOSURE and COLORCORR to recover the original values). */
static void
convert_pixels(gp_ctx *ctx, const rgbe_header *h, const uint8_t *rgbe, gp_image *img)
{
    float unit[256];
    unit[0] = 0.0f;
    for (int e = 1; e < 256; e++)
        unit[e] = (float)ldexp(1.0, e - (128 + 8));
    float mult[3];
    for (int c = 0; c < 3; c++)
        mult[c] = (float)(1.0 / (h->exposure * h->colorcorr[c]));
    const int64_t w = h->xres, hgt = h->yres;
    const bool ymajor = (h->order & RGBE_YMAJOR) != 0;
    const bool xdecr = (h->order & RGBE_XDECR) != 0, ydecr = (h->order & RGBE_YDECR) != 0;
    const int64_t nscan = ymajor ? hgt : w, len = ymajor ? w : hgt;
    float *dst = img->rgb;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int64_t s = 0; s < nscan; s++) {
        const uint8_t *src = rgbe + (size_t)s * (size_t)len * 4;
        for (int64_t i = 0; i < len; i++, src += 4) {
            /* Radiance's y axis points up: a decreasing Y (-Y) starts at the top row. */
            int64_t x, y;
            if (ymajor) {
                y = ydecr ? s : hgt - 1 - s;
                x = xdecr ? w - 1 - i : i;
            } else {
                x = xdecr ? w - 1 - s : s;
                y = ydecr ? i : hgt - 1 - i;
            }
            float *p = dst + ((size_t)y * (size_t)w + (size_t)x) * 3;
            float u = unit[src[3]];
            for (int c = 0; c < 3; c++)
                p[c] = src[3] ? ((float)src[c] + 0.5f) * u * mult[c] : 0.0f;
        }
    }
}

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

gp_status
gp__rgbe_decode(gp_ctx *ctx, const char *path, const uint8_t *data, size_t size, gp_image **out)
{
    *out = NULL;
    rgbe_header h;
    gp__reader r = {data, size, 0};
    gp_status st = read_header(ctx, path, &r, &h);
    if (st != GP_OK)
        return st;
    st = gp__image_check_size(ctx, path, h.xres, h.yres);
    if (st != GP_OK)
        return st;
    const bool ymajor = (h.order & RGBE_YMAJOR) != 0;
    rgbe_decoder d = {ctx, path, r, (int32_t)(ymajor ? h.xres : h.yres), ymajor ? h.yres : h.xres,
                      0,   0};
    size_t need;
    if (!gp__size_mul((size_t)d.nscan, min_scanline_bytes(d.len), &need) ||
        gp__reader_left(&d.r) < need)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "truncated: %lld scanlines of %d pixels need at least %zu bytes, %zu "
                        "remain",
                        (long long)d.nscan, (int)d.len, need, gp__reader_left(&d.r));
    gp_image *img;
    st = gp__image_new(ctx, path, h.xres, h.yres, &img);
    if (st != GP_OK)
        return st;
    uint8_t *rgbe = gp__alloc_array(ctx, (size_t)h.xres * (size_t)h.yres, 4);
    if (!rgbe) {
        gp_image_destroy(img);
        return ctx->last_status;
    }
    /* Scanline boundaries are known only by decoding each in turn, so this part is serial. */
    size_t scan_bytes = (size_t)d.len * 4;
    for (d.scanline = 0; d.scanline < d.nscan && st == GP_OK; d.scanline++)
        st = decode_scanline(&d, rgbe + (size_t)d.scanline * scan_bytes);
    if (st == GP_OK)
        convert_pixels(ctx, &h, rgbe, img);
    gp__free(ctx, rgbe);
    if (st == GP_OK && h.xyze) {
        /* XYZ as pfstools and ImageMagick read it, relative to D65. (Radiance's own RGB<->XYZ
         * uses an equal-energy white; no writer we know relies on the difference.) */
        gp__image_xyz_to_rec709(img);
        if (h.has_primaries)
            gp__warn(ctx, path, "PRIMARIES ignored: the pixels are CIE XYZ");
    } else if (st == GP_OK && h.has_primaries) {
        st = gp__image_convert_primaries(img, path, h.primaries);
    }
    if (st != GP_OK) {
        gp_image_destroy(img);
        return st;
    }
    gp_image_info *info = &img->info;
    info->format = GP_FORMAT_RGBE;
    snprintf(info->channels, sizeof info->channels, "%s", h.xyze ? "X,Y,Z" : "R,G,B");
    snprintf(info->pixel_type, sizeof info->pixel_type, "rgbe");
    snprintf(info->compression, sizeof info->compression, "%s",
             d.rle_lines == d.nscan ? "rle" : (d.rle_lines == 0 ? "flat" : "mixed"));
    if (h.has_primaries && !h.xyze) {
        info->has_chromaticities = 1;
        memcpy(info->chromaticities, h.primaries, sizeof h.primaries);
    }
    if (h.order != (RGBE_YMAJOR | RGBE_YDECR))
        snprintf(info->note, sizeof info->note, "resolution string '%s' turned to -Y %lld +X %lld",
                 h.resolution, (long long)h.yres, (long long)h.xres);
    gp__image_repair(img, path);
    *out = img;
    return GP_OK;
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
    if (!r)
        return;
    gp__free(r->ctx, r->enc);
    gp__free(r->ctx, r->row);
    gp__free(r->ctx, r);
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
    gp__rgbe_out *r = gp__alloc(ctx, sizeof *r);
    if (!r)
        return ctx->last_status;
    memset(r, 0, sizeof *r);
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
