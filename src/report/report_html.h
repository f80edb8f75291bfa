/* SPDX-License-Identifier: MIT */
/*
 * The HTML report's helpers (report_html.c) the renderer shares: a growing buffer, in-memory PNG,
 * base64.
 */
#ifndef GP_REPORT_REPORT_HTML_H
#define GP_REPORT_REPORT_HTML_H

#include "internal.h"

/* A growing byte buffer in the context's memory. */
typedef struct gp__buffer {
    uint8_t *data;
    size_t size;
    size_t cap;
} gp__buffer;

/* Appends n bytes; on failure (reported) the buffer is unchanged. */
gp_status gp__buffer_append(gp_ctx *ctx, gp__buffer *b, const void *data, size_t n);
void gp__buffer_free(gp_ctx *ctx, gp__buffer *b);

/* Encodes 8-bit samples (3 or 4 per pixel) as a PNG in memory. */
gp_status gp__png_encode(gp_ctx *ctx, int32_t width, int32_t height, int samples,
                         const uint8_t *pixels, gp__buffer *out);

/* Writes `n` bytes as base64 to `fp`. */
void gp__base64_write(FILE *fp, const void *data, size_t n);

#endif /* GP_REPORT_REPORT_HTML_H */
