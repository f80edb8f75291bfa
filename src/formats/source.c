/* SPDX-License-Identifier: MIT */
/* The bytes of an input, read in place from a regular file with pread or from memory, and a
 * cursor with a read-ahead window over them (decoder.h). */
#include "formats/source.h"

#include <errno.h>
#include <string.h>
#include <unistd.h>

bool
gp__source_pread(const gp__source *src, uint64_t offset, void *buf, size_t n, size_t *got)
{
    *got = 0;
    if (offset >= src->size)
        return true;
    if ((uint64_t)n > src->size - offset)
        n = (size_t)(src->size - offset);
    if (src->fd < 0) {
        memcpy(buf, src->data + offset, n);
        *got = n;
        return true;
    }
    uint8_t *p = buf;
    while (*got < n) {
        ssize_t r = pread(src->fd, p + *got, n - *got, (off_t)(offset + *got));
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            return false;
        if (r == 0)
            break; /* the file shrank since it was opened */
        *got += (size_t)r;
    }
    return true;
}

/* The first min(size, max) bytes of a source, as gp__source_header keeps them. */
static gp_status
source_prefix(gp_ctx *ctx, const char *path, const gp__source *src, size_t max, uint8_t *stack,
              size_t stack_size, const uint8_t **data, size_t *len, uint8_t **owned)
{
    gp__free(ctx, *owned);
    *owned = NULL;
    size_t want = src->size < (uint64_t)max ? (size_t)src->size : max;
    if (src->fd < 0) {
        *data = src->data;
        *len = want;
        return GP_OK;
    }
    uint8_t *buf = stack;
    if (want > stack_size) {
        buf = *owned = gp__alloc(ctx, want);
        if (!buf)
            return ctx->last_status;
    }
    size_t got;
    if (!gp__source_pread(src, 0, buf, want, &got))
        return gp__fail(ctx, GP_ERR_IO, path, "cannot read: %s", strerror(errno));
    *data = buf;
    *len = got;
    return GP_OK;
}

gp_status
gp__source_header(gp_ctx *ctx, const char *path, const gp__source *src, size_t max_header,
                  gp__header_complete_fn complete, uint8_t *stack, size_t stack_size,
                  const uint8_t **data, size_t *len, uint8_t **owned)
{
    gp_status st = GP_OK;
    for (size_t max = stack_size;; max *= 4) {
        st = source_prefix(ctx, path, src, max, stack, stack_size, data, len, owned);
        if (st != GP_OK || *len == src->size || max >= max_header || complete(*data, *len))
            return st;
    }
}

gp_status
gp__cursor_init(gp_ctx *ctx, gp__cursor *c, const gp__source *src, uint64_t offset, size_t cap)
{
    memset(c, 0, sizeof *c);
    c->src = src;
    if (src->fd < 0) {
        c->at = src->data;
        c->len = (size_t)src->size;
        c->pos = offset < src->size ? (size_t)offset : (size_t)src->size;
        return GP_OK;
    }
    c->buf = gp__alloc(ctx, cap);
    if (!c->buf)
        return ctx->last_status;
    c->cap = cap;
    c->at = c->buf;
    c->base = offset;
    return GP_OK;
}

void
gp__cursor_free(gp_ctx *ctx, gp__cursor *c)
{
    gp__free(ctx, c->buf);
    c->buf = NULL;
}

void
gp__cursor_seek(gp__cursor *c, uint64_t offset)
{
    if (!c->buf) {
        c->pos = offset < c->src->size ? (size_t)offset : (size_t)c->src->size;
        return;
    }
    /* Within the window already read: no read needed. */
    if (offset >= c->base && offset <= c->base + c->len) {
        c->pos = (size_t)(offset - c->base);
        return;
    }
    c->base = offset;
    c->len = c->pos = 0;
}

const uint8_t *
gp__cursor_peek(gp__cursor *c, size_t n)
{
    if (c->len - c->pos >= n)
        return c->at + c->pos;
    if (!c->buf || n > c->cap)
        return NULL;
    /* Keep the unread bytes, then fill the rest of the window from the file. */
    size_t keep = c->len - c->pos;
    memmove(c->buf, c->buf + c->pos, keep);
    c->base += c->pos;
    c->pos = 0;
    c->len = keep;
    size_t got;
    if (!gp__source_pread(c->src, c->base + keep, c->buf + keep, c->cap - keep, &got)) {
        c->failed = true;
        return NULL;
    }
    c->len += got;
    return c->len >= n ? c->buf : NULL;
}
