/* SPDX-License-Identifier: MIT */
/* What the OpenEXR reader (fmt_exr.c, exr_select.c, exr_dwa.c) and writer (fmt_exr_write.c)
 * share (exr_source.c): the state the library's callbacks reach and its messages routed into
 * our context. */
#ifndef GP_FORMATS_EXR_SOURCE_H
#define GP_FORMATS_EXR_SOURCE_H

#include "formats/source.h"

#include <openexr.h>

/* What the library's callbacks reach through its user-data pointer: the bytes (reading), and
 * the first error message it sent since the last reset. */
typedef struct gp__exr_source {
    const gp__source *src; /* NULL when writing */
    uint64_t size;
    int has_error;
    char error[512];
} gp__exr_source;

/* Tile sides the library accepts; real files use 16 to 1024. */
#define GP__EXR_MAX_TILE_SIDE 65536

/* The library's error callback: keeps its first message, made printable, in the stream. */
void gp__exr_on_error(exr_const_context_t e, exr_result_t code, const char *msg);
/* How a context reads the file through `s`: our error, read and size callbacks, the
 * context's image limits and our tile limit. */
exr_context_initializer_t gp__exr_read_initializer(gp_ctx *ctx, gp__exr_source *s);
/* Reports a failed library call: what we were doing, then the library's own reason. */
gp_status gp__exr_fail(gp_ctx *ctx, const char *path, gp__exr_source *s, exr_result_t rv,
                       const char *doing);

#endif /* GP_FORMATS_EXR_SOURCE_H */
