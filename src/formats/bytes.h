/* SPDX-License-Identifier: MIT */
/*
 * A bounds-checked byte cursor over a file in memory, for the parsers (fmt_rgbe.c, fmt_pfm.c).
 */
#ifndef GP_FORMATS_BYTES_H
#define GP_FORMATS_BYTES_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* A parser's cursor: it asks for N bytes before fetching them, so no header can make it read
 * past the end of the buffer (docs/style.md, item 12). */
typedef struct gp__bytes {
    const uint8_t *data;
    size_t size;
    size_t pos;
} gp__bytes;

/* The number of bytes left. */
static inline size_t
gp__bytes_left(const gp__bytes *r)
{
    return r->size - r->pos;
}

/* Borrows the next n bytes and moves past them; NULL (and no move) if fewer are left. */
static inline const uint8_t *
gp__bytes_take(gp__bytes *r, size_t n)
{
    if (r->size - r->pos < n)
        return NULL;
    const uint8_t *p = r->data + r->pos;
    r->pos += n;
    return p;
}

#endif /* GP_FORMATS_BYTES_H */
