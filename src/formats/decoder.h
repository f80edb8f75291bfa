/* SPDX-License-Identifier: MIT */
/*
 * The interface through which a format decoder (fmt_exr.c, fmt_rgbe.c, fmt_pfm.c) serves rows
 * to the row reader (image_reader.c).
 */
#ifndef GP_FORMATS_DECODER_H
#define GP_FORMATS_DECODER_H

#include "internal.h"

/*
 * What a format decoder hands the row reader once the header is read: the size, the info, the
 * colour conversion to apply to decoded rows, and its row function. `read` decodes rows
 * [y0, y0 + rows) into out (rows * width * 3 floats, top to bottom) as the file stores them,
 * before conversion and repair; any row, in any order. `close` frees the state.
 */
typedef struct gp__decoder {
    int32_t width, height;
    gp_image_info info;
    bool convert;        /* apply `matrix` to every pixel (file primaries or XYZ to Rec.709) */
    double matrix[3][3]; /* the conversion, as gp__color_matrix gives it */
    void *state;         /* the decoder's */
    gp_status (*read)(void *state, int32_t y0, int32_t rows, float *out);
    void (*close)(void *state);
} gp__decoder;

/* Ends a decoder's open: when `st` is GP_OK the rows take the image's size, `state` and its
 * callbacks (from now on `close` frees it); otherwise the state is closed. Returns st. */
static inline gp_status
gp__decoder_take(gp__decoder *out, gp_status st, int32_t width, int32_t height, void *state,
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

#endif /* GP_FORMATS_DECODER_H */
