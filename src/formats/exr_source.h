/* SPDX-License-Identifier: MIT */
/* What the OpenEXR reader (fmt_exr.c, exr_select.c, exr_dwa.c) and writer (fmt_exr_write.c)
 * share: the state the library's callbacks reach, its messages routed into our context, and
 * the choice of part and channels. */
#ifndef GP_EXR_SOURCE_H
#define GP_EXR_SOURCE_H

#include "formats/decoder.h"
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

/* The library's error callback: keeps its first message, made printable, in the stream. */
void gp__exr_on_error(exr_const_context_t e, exr_result_t code, const char *msg);
/* How a context reads the file through `s`: our error, read and size callbacks, the
 * context's image limits and our tile limit. */
exr_context_initializer_t gp__exr_read_initializer(gp_ctx *ctx, gp__exr_source *s);
/* Reports a failed library call: what we were doing, then the library's own reason. */
gp_status gp__exr_fail(gp_ctx *ctx, const char *path, gp__exr_source *s, exr_result_t rv,
                       const char *doing);

/* ---- the part and channels read (exr_select.c) ---- */

/* Which channels of which part are read, and how. */
typedef enum pixel_model { MODEL_RGB, MODEL_YC, MODEL_Y } pixel_model;

typedef struct exr_selection {
    int part;
    pixel_model model;
    int index[3];   /* channel indices: R, G, B or Y, RY, BY (-1: absent) */
    char layer[64]; /* the prefix before ".R" etc., "" for none */
} exr_selection;

/* Finds the first non-deep part with RGB or Y channels; `view` gets its default view's name
 * ("" for none). */
gp_status gp__exr_choose_part(gp_ctx *ctx, const char *path, exr_context_t e, gp__exr_source *s,
                              int parts, exr_selection *sel, const exr_attr_chlist_t **chlist,
                              char *view, size_t view_size);
/* Records what was read in the info; notes which part, view or layer when there was a choice. */
void gp__exr_describe(gp_ctx *ctx, const char *path, exr_context_t e, const exr_attr_chlist_t *ch,
                      const exr_selection *sel, int parts, const char *view, gp_image_info *info);
/* Chromaticities: recorded in the info and returned (Rec.709 when absent). */
void gp__exr_read_chromaticities(exr_context_t e, int part, gp_image_info *info, float chroma[8]);
/* Appends "; text" (or "text") to the info's note. */
void gp__exr_note_append(gp_image_info *info, const char *text);
/* "none", "rle", "zip", ..., "dwab". Borrowed. */
const char *gp__exr_compression_name(exr_compression_t c);

/* ---- DWAA/DWAB through the C++ RGBA interface (exr_dwa.c) ---- */

typedef struct gp__exr_dwa gp__exr_dwa;
/* Opens the file for the C++ reader: a regular file in place, memory through a temporary file.
 * `width` sizes the decoder's headroom check. */
gp_status gp__exr_dwa_open(gp_ctx *ctx, const char *path, gp__exr_source *s, int64_t width,
                           gp__exr_dwa **out);
/* Decodes rows [y0, y0 + rows) of the data window (from its top, 0-based) into rgb, RGB
 * interleaved, `width` pixels a row; the data window starts at (min_x, min_y). */
gp_status gp__exr_dwa_read(gp__exr_dwa *dwa, const char *path, int32_t min_x, int32_t min_y,
                           int64_t width, int64_t y0, int64_t rows, float *rgb);
void gp__exr_dwa_close(gp__exr_dwa *dwa);

#endif /* GP_EXR_SOURCE_H */
