/* SPDX-License-Identifier: MIT */
/* A JSON string on a stream, for the files the library writes as JSON (the report, the
 * separation's report). */
#include "core/json_string.h"

/* The length of the well-formed UTF-8 sequence at `p` (Unicode 15, table 3-7: no overlong
 * forms, no surrogates, nothing past U+10FFFF), 0 if there is none. */
static size_t
utf8_length(const unsigned char *p)
{
    unsigned lo = 0x80, hi = 0xbf;
    size_t n;
    if (p[0] >= 0xc2 && p[0] <= 0xdf)
        n = 2;
    else if (p[0] >= 0xe0 && p[0] <= 0xef) {
        n = 3;
        lo = p[0] == 0xe0 ? 0xa0 : 0x80;
        hi = p[0] == 0xed ? 0x9f : 0xbf;
    } else if (p[0] >= 0xf0 && p[0] <= 0xf4) {
        n = 4;
        lo = p[0] == 0xf0 ? 0x90 : 0x80;
        hi = p[0] == 0xf4 ? 0x8f : 0xbf;
    } else
        return 0;
    if (p[1] < lo || p[1] > hi)
        return 0;
    for (size_t i = 2; i < n; i++)
        if (p[i] < 0x80 || p[i] > 0xbf)
            return 0;
    return n;
}

void
gp__json_string(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
        if (*p >= 0x80) {
            /* JSON text is UTF-8 (RFC 8259, 8.1), and a file name may hold any bytes: a byte
             * that does not start a well-formed sequence is written as U+FFFD. */
            size_t n = utf8_length(p);
            if (n == 0) {
                fputs("\\ufffd", fp);
            } else {
                fwrite(p, 1, n, fp);
                p += n - 1;
            }
        } else if (*p == '"' || *p == '\\')
            fprintf(fp, "\\%c", *p);
        else if (*p == '\n')
            fputs("\\n", fp);
        else if (*p == '\t')
            fputs("\\t", fp);
        else if (*p < 0x20 || *p == 0x7f)
            fprintf(fp, "\\u%04x", *p);
        else
            fputc(*p, fp);
    }
    fputc('"', fp);
}
