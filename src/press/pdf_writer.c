/* SPDX-License-Identifier: MIT */
/*
 * A small PDF writer on zlib: numbered objects, streams compressed with Flate as they are
 * written (so an image goes out strip by strip), the cross-reference table and the trailer
 * (PDF 1.6, sections 3.4 and 3.3.3). No Debian C library writes DeviceN images streamed.
 */
#include "press/pdf_writer.h"

#include <errno.h>
#include <stdarg.h>
#include <string.h>
#include <zlib.h>

#define ZBUF_BYTES 65536

/* What the writer tracks: where each object starts, and the stream being written. */
struct gp__pdf {
    gp_ctx *ctx;
    const char *path;
    FILE *fp;
    uint64_t pos; /* bytes written so far */
    uint64_t offset[GP_PDF_MAX_OBJECTS + 1];
    int objects;
    bool failed;
    bool in_stream, flate;
    uint64_t stream_start;
    z_stream z;
    uint8_t zbuf[ZBUF_BYTES];
};

static void
put(gp__pdf *pdf, const void *data, size_t n)
{
    if (pdf->failed || n == 0)
        return;
    if (fwrite(data, 1, n, pdf->fp) != n)
        pdf->failed = true;
    pdf->pos += n;
}

static gp_status
write_failed(gp__pdf *pdf)
{
    return gp__fail(pdf->ctx, GP_ERR_IO, pdf->path, "cannot write: %s",
                    errno ? strerror(errno) : "write error");
}

gp_status
gp__pdf_create(gp_ctx *ctx, const char *path, FILE *fp, gp__pdf **out)
{
    *out = NULL;
    gp__pdf *pdf = gp__calloc_array(ctx, 1, sizeof *pdf);
    if (!pdf)
        return ctx->last_status;
    pdf->ctx = ctx;
    pdf->path = path;
    pdf->fp = fp;
    /* The binary comment tells transfer programs that the file is not text (section 3.4.1). */
    put(pdf, "%PDF-1.6\n%\xe2\xe3\xcf\xd3\n", 15);
    *out = pdf;
    return GP_OK;
}

void
gp__pdf_destroy(gp__pdf *pdf)
{
    if (!pdf)
        return;
    if (pdf->in_stream && pdf->flate)
        deflateEnd(&pdf->z);
    gp__free(pdf->ctx, pdf);
}

int
gp__pdf_reserve(gp__pdf *pdf)
{
    if (pdf->objects >= GP_PDF_MAX_OBJECTS) {
        pdf->failed = true;
        return GP_PDF_MAX_OBJECTS;
    }
    return ++pdf->objects;
}

void
gp__pdf_obj_begin(gp__pdf *pdf, int num)
{
    if (num < 1 || num > pdf->objects) {
        pdf->failed = true;
        return;
    }
    pdf->offset[num] = pdf->pos;
    gp__pdf_printf(pdf, "%d 0 obj\n", num);
}

void
gp__pdf_obj_end(gp__pdf *pdf)
{
    gp__pdf_printf(pdf, "\nendobj\n");
}

void
gp__pdf_printf(gp__pdf *pdf, const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof buf) {
        pdf->failed = true; /* every caller writes short pieces; a long one is a bug */
        return;
    }
    put(pdf, buf, (size_t)n);
}

void
gp__pdf_string(gp__pdf *pdf, const char *s)
{
    put(pdf, "(", 1);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        char esc[8];
        if (*c == '(' || *c == ')' || *c == '\\') {
            esc[0] = '\\';
            esc[1] = (char)*c;
            put(pdf, esc, 2);
        } else if (*c < 0x20 || *c > 0x7e) {
            snprintf(esc, sizeof esc, "\\%03o", *c);
            put(pdf, esc, 4);
        } else {
            put(pdf, c, 1);
        }
    }
    put(pdf, ")", 1);
}

/* The next code point of UTF-8 text (U+FFFD for a malformed sequence); moves past it. */
static unsigned
next_utf8(const unsigned char **p)
{
    const unsigned char *c = *p;
    int extra = c[0] >= 0xf0 && c[0] < 0xf5 ? 3 : c[0] >= 0xe0 ? 2 : c[0] >= 0xc2 ? 1 : -1;
    if (c[0] < 0x80) {
        *p = c + 1;
        return c[0];
    }
    unsigned v = extra == 3 ? c[0] & 0x07u : extra == 2 ? c[0] & 0x0fu : c[0] & 0x1fu;
    for (int i = 1; extra > 0 && i <= extra; i++) {
        if ((c[i] & 0xc0) != 0x80) {
            *p = c + i;
            return 0xfffd;
        }
        v = v << 6 | (c[i] & 0x3fu);
    }
    *p = c + (extra > 0 ? extra + 1 : 1);
    return extra > 0 && v <= 0x10ffff && (v < 0xd800 || v > 0xdfff) ? v : 0xfffd;
}

void
gp__pdf_text(gp__pdf *pdf, const char *s)
{
    bool ascii = true;
    for (const unsigned char *c = (const unsigned char *)s; *c; c++)
        ascii = ascii && *c >= 0x20 && *c < 0x7f;
    if (ascii) {
        gp__pdf_string(pdf, s);
        return;
    }
    /* UTF-16BE with its byte order mark (section 3.8.1, "Text Strings") */
    put(pdf, "<FEFF", 5);
    for (const unsigned char *c = (const unsigned char *)s; *c;) {
        unsigned v = next_utf8(&c);
        char hex[10];
        if (v >= 0x10000) {
            v -= 0x10000;
            snprintf(hex, sizeof hex, "%04X%04X", 0xd800 + (v >> 10), 0xdc00 + (v & 0x3ff));
            put(pdf, hex, 8);
        } else {
            snprintf(hex, sizeof hex, "%04X", v);
            put(pdf, hex, 4);
        }
    }
    put(pdf, ">", 1);
}

void
gp__pdf_name(gp__pdf *pdf, const char *s)
{
    put(pdf, "/", 1);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        /* Delimiters, whitespace, '#' and bytes outside printable ASCII take #xx (3.2.4). */
        if (*c < 0x21 || *c > 0x7e || strchr("#()<>[]{}/%", *c)) {
            char esc[4];
            snprintf(esc, sizeof esc, "#%02X", *c);
            put(pdf, esc, 3);
        } else {
            put(pdf, c, 1);
        }
    }
}

gp_status
gp__pdf_stream_begin(gp__pdf *pdf, int flate)
{
    gp__pdf_printf(pdf, "\nstream\n");
    pdf->stream_start = pdf->pos;
    pdf->flate = flate != 0;
    if (pdf->flate) {
        memset(&pdf->z, 0, sizeof pdf->z);
        if (deflateInit(&pdf->z, 6) != Z_OK)
            return gp__fail(pdf->ctx, GP_ERR_NOMEM, pdf->path, "zlib: cannot start a stream");
    }
    pdf->in_stream = true;
    return pdf->failed ? write_failed(pdf) : GP_OK;
}

/* Runs deflate over the input given (or to the end with Z_FINISH), writing what it makes. */
static gp_status
deflate_out(gp__pdf *pdf, int flush)
{
    int rc;
    do {
        pdf->z.next_out = pdf->zbuf;
        pdf->z.avail_out = ZBUF_BYTES;
        rc = deflate(&pdf->z, flush);
        if (rc == Z_STREAM_ERROR)
            return gp__fail(pdf->ctx, GP_ERR_IO, pdf->path, "zlib: deflate failed");
        put(pdf, pdf->zbuf, ZBUF_BYTES - pdf->z.avail_out);
    } while (pdf->z.avail_out == 0 || (flush == Z_FINISH && rc != Z_STREAM_END));
    return pdf->failed ? write_failed(pdf) : GP_OK;
}

gp_status
gp__pdf_stream_write(gp__pdf *pdf, const void *data, size_t n)
{
    if (!pdf->flate) {
        put(pdf, data, n);
        return pdf->failed ? write_failed(pdf) : GP_OK;
    }
    const uint8_t *p = data;
    while (n > 0) {
        /* zlib counts in uInt: feed at most 1 GiB at a time */
        uInt chunk = n > (1u << 30) ? (1u << 30) : (uInt)n;
        pdf->z.next_in = (Bytef *)(uintptr_t)p;
        pdf->z.avail_in = chunk;
        gp_status st = deflate_out(pdf, Z_NO_FLUSH);
        if (st != GP_OK)
            return st;
        p += chunk;
        n -= chunk;
    }
    return GP_OK;
}

gp_status
gp__pdf_stream_end(gp__pdf *pdf, uint64_t *length)
{
    gp_status st = GP_OK;
    if (pdf->flate) {
        pdf->z.next_in = NULL;
        pdf->z.avail_in = 0;
        st = deflate_out(pdf, Z_FINISH);
        deflateEnd(&pdf->z);
    }
    pdf->in_stream = false;
    *length = pdf->pos - pdf->stream_start;
    gp__pdf_printf(pdf, "\nendstream");
    if (st == GP_OK && pdf->failed)
        st = write_failed(pdf);
    return st;
}

gp_status
gp__pdf_small_stream(gp__pdf *pdf, int num, const char *dict, const void *data, size_t n)
{
    gp__pdf_obj_begin(pdf, num);
    gp__pdf_printf(pdf, "<< %s /Length %zu >>", dict, n);
    gp_status st = gp__pdf_stream_begin(pdf, 0);
    if (st == GP_OK)
        st = gp__pdf_stream_write(pdf, data, n);
    uint64_t len;
    if (st == GP_OK)
        st = gp__pdf_stream_end(pdf, &len);
    gp__pdf_obj_end(pdf);
    return st;
}

gp_status
gp__pdf_finish(gp__pdf *pdf, int root, int info, const uint8_t id[16])
{
    for (int i = 1; i <= pdf->objects; i++)
        if (pdf->offset[i] == 0)
            return gp__fail(pdf->ctx, GP_ERR_IO, pdf->path, "PDF: object %d was never written", i);
    /* Offsets take 10 digits in the table (section 3.4.3). */
    if (pdf->pos >= 10000000000ull)
        return gp__fail(pdf->ctx, GP_ERR_LIMIT, pdf->path,
                        "PDF of %llu bytes: the cross-reference table holds up to 10^10",
                        (unsigned long long)pdf->pos);
    uint64_t xref = pdf->pos;
    gp__pdf_printf(pdf, "xref\n0 %d\n0000000000 65535 f \n", pdf->objects + 1);
    for (int i = 1; i <= pdf->objects; i++)
        gp__pdf_printf(pdf, "%010llu 00000 n \n", (unsigned long long)pdf->offset[i]);
    char hex[33];
    for (int i = 0; i < 16; i++)
        snprintf(hex + 2 * i, 3, "%02X", id[i]);
    gp__pdf_printf(pdf, "trailer\n<< /Size %d /Root %d 0 R /Info %d 0 R /ID [<%s> <%s>] >>\n",
                   pdf->objects + 1, root, info, hex, hex);
    gp__pdf_printf(pdf, "startxref\n%llu\n%%%%EOF\n", (unsigned long long)xref);
    return pdf->failed ? write_failed(pdf) : GP_OK;
}
