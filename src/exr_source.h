/* SPDX-License-Identifier: MIT */
/* What the OpenEXR reader (fmt_exr.c) and writer (fmt_exr_write.c) share: the state the
 * library's callbacks reach, and its messages routed into our context. */
#ifndef GP_EXR_SOURCE_H
#define GP_EXR_SOURCE_H

#include "internal.h"

#include <openexr.h>

/* What the library's callbacks reach through its user-data pointer: the bytes (reading), and
 * the first error message it sent since the last reset. */
typedef struct gp__exr_source {
    const uint8_t *data;
    size_t size;
    int has_error;
    char error[512];
} gp__exr_source;

/* The library's error callback: keeps its first message, made printable, in the stream. */
void gp__exr_on_error(exr_const_context_t e, exr_result_t code, const char *msg);
/* Reports a failed library call: what we were doing, then the library's own reason. */
gp_status gp__exr_fail(gp_ctx *ctx, const char *path, gp__exr_source *s, exr_result_t rv,
                       const char *doing);

#endif /* GP_EXR_SOURCE_H */
