/* SPDX-License-Identifier: MIT */
/* The row callbacks print and eval hand the library: a reader's rows, an image's in memory and
 * an ink map reader's. */
#include "rows.h"

#include <string.h>

gp_status
cli_reader_rows(void *reader, int32_t y0, int32_t rows, float *rgb)
{
    return gp_image_reader_read(reader, y0, rows, rgb);
}

gp_status
cli_image_rows(void *image, int32_t y0, int32_t rows, float *rgb)
{
    size_t row = (size_t)gp_image_width(image) * 3;
    memcpy(rgb, gp_image_pixels_const(image) + (size_t)y0 * row, (size_t)rows * row * sizeof *rgb);
    return GP_OK;
}

gp_status
cli_ink_rows(void *reader, int32_t y0, int32_t rows, uint8_t *inks)
{
    return gp_inkmap_reader_read(reader, y0, rows, inks);
}
