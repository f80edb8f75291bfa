/* SPDX-License-Identifier: MIT */
/*
 * The bytes of an input (source.c): a regular file read in place or memory, a cursor with a
 * read-ahead window over them, and the prefix a decoder parses its header from.
 */
#ifndef GP_FORMATS_SOURCE_H
#define GP_FORMATS_SOURCE_H

#include "internal.h"

/* The bytes of an input: a regular file, read in place, or a block of memory (a stream read
 * whole, or the caller's buffer). */
typedef struct gp__source {
    int fd;              /* -1 for memory */
    const uint8_t *data; /* memory: the bytes */
    uint64_t size;       /* the file's or the memory's size */
} gp__source;

/* Copies up to n bytes at `offset` into buf; *got is fewer at the end of the input. Returns
 * false (errno set) only on a read error. Safe from several threads at once. */
bool gp__source_pread(const gp__source *src, uint64_t offset, void *buf, size_t n, size_t *got);

/* A cursor with a read-ahead window over a source: a parser asks for N bytes before it fetches
 * them, so no header makes it read past the end of the input. In memory, the window is the
 * whole input and nothing is copied. */
typedef struct gp__cursor {
    const gp__source *src;
    uint8_t *buf;      /* the window (NULL in memory) */
    size_t cap;        /* its size */
    const uint8_t *at; /* the window's bytes: buf, or the memory itself */
    uint64_t base;     /* the source offset of at[0] */
    size_t len, pos;   /* bytes in the window, and the cursor within it */
    bool failed;       /* a read error happened (errno was set) */
} gp__cursor;

/* Starts a cursor at `offset`, with a window of `cap` bytes for a file. */
gp_status gp__cursor_init(gp_ctx *ctx, gp__cursor *c, const gp__source *src, uint64_t offset,
                          size_t cap);
void gp__cursor_free(gp_ctx *ctx, gp__cursor *c);

/* Moves the cursor to a source offset. */
void gp__cursor_seek(gp__cursor *c, uint64_t offset);

/* The source offset of the cursor. */
static inline uint64_t
gp__cursor_tell(const gp__cursor *c)
{
    return c->base + c->pos;
}

/* The next n bytes (n <= the window), without moving; NULL if the input has fewer (or a read
 * failed: c->failed). */
const uint8_t *gp__cursor_peek(gp__cursor *c, size_t n);

/* As gp__cursor_peek, and moves past them. */
static inline const uint8_t *
gp__cursor_take(gp__cursor *c, size_t n)
{
    const uint8_t *p = c->len - c->pos >= n ? c->at + c->pos : gp__cursor_peek(c, n);
    if (p)
        c->pos += n;
    return p;
}

/* Whether data[0 .. len) holds a whole header (a format's own test). */
typedef bool (*gp__header_complete_fn)(const uint8_t *data, size_t len);

/* The first bytes of a source, enough for its header: stack_size bytes, then four times more
 * each time until `complete` finds the header's end, the source ends or `max_header` is
 * reached (the parser then reports the header that goes on). In memory the bytes themselves;
 * from a file, read into `stack` when they fit, else into *owned (gp__free; NULL first), so
 * that a bad header costs no allocation. */
gp_status gp__source_header(gp_ctx *ctx, const char *path, const gp__source *src, size_t max_header,
                            gp__header_complete_fn complete, uint8_t *stack, size_t stack_size,
                            const uint8_t **data, size_t *len, uint8_t **owned);

#endif /* GP_FORMATS_SOURCE_H */
