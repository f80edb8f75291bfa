/* SPDX-License-Identifier: MIT */
/*
 * What the row reader (image_reader.c) and the format decoders (fmt_exr.c, fmt_rgbe.c, fmt_pfm.c)
 * share: where the bytes come from (a file read in place with pread, or memory), a buffered
 * cursor over them, and the interface through which a decoder serves rows.
 */
#ifndef GP_IMAGE_READER_H
#define GP_IMAGE_READER_H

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

/*
 * What a format decoder hands the row reader once the header is read: the size, the info, the
 * colour conversion to apply to decoded rows, and its row function. `read` decodes rows
 * [y0, y0 + rows) into out (rows * width * 3 floats, top to bottom) as the file stores them,
 * before conversion and repair; any row, in any order. `close` frees the state.
 */
typedef struct gp__rows {
    int32_t width, height;
    gp_image_info info;
    bool convert;        /* apply `matrix` to every pixel (file primaries or XYZ to Rec.709) */
    double matrix[3][3]; /* the conversion, as gp__color_matrix gives it */
    void *state;         /* the decoder's */
    gp_status (*read)(void *state, int32_t y0, int32_t rows, float *out);
    void (*close)(void *state);
} gp__rows;

/* Ends a decoder's open: when `st` is GP_OK the rows take the image's size, `state` and its
 * callbacks (from now on `close` frees it); otherwise the state is closed. Returns st. */
static inline gp_status
gp__rows_take(gp__rows *out, gp_status st, int32_t width, int32_t height, void *state,
              gp_status (*read)(void *state, int32_t y0, int32_t rows, float *out),
              void (*close)(void *state))
{
    if (st != GP_OK) {
        close(state);
        return st;
    }
    out->width = width;
    out->height = height;
    out->state = state;
    out->read = read;
    out->close = close;
    return GP_OK;
}

/* Each decoder reads its header from the source, checks it, and fills *out; the source must
 * outlive the rows. Errors are reported naming `path`. */
gp_status gp__exr_open(gp_ctx *ctx, const char *path, const gp__source *src, gp__rows *out);
gp_status gp__rgbe_open(gp_ctx *ctx, const char *path, const gp__source *src, gp__rows *out);
gp_status gp__pfm_open(gp_ctx *ctx, const char *path, const gp__source *src, gp__rows *out);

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

#endif /* GP_IMAGE_READER_H */
