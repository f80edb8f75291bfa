/* SPDX-License-Identifier: MIT */
/* Which part, view, layer and channels of an OpenEXR file are read (exr_select.c). */
#ifndef GP_FORMATS_EXR_SELECT_H
#define GP_FORMATS_EXR_SELECT_H

#include "formats/exr_source.h"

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

#endif /* GP_FORMATS_EXR_SELECT_H */
