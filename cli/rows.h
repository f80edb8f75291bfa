/* SPDX-License-Identifier: MIT */
/* The row callbacks print and eval hand the library: a reader's rows, an image's in memory and
 * an ink map reader's. */
#ifndef GP_CLI_ROWS_H
#define GP_CLI_ROWS_H

#include "cli.h"

/* Rows [y0, y0 + rows) of a gp_image_reader and of a gp_image in memory (gp_read_rows_fn), and
 * of a gp_inkmap_reader (gp_read_inks_fn); `user` is the reader or the image. */
gp_status cli_reader_rows(void *reader, int32_t y0, int32_t rows, float *rgb);
gp_status cli_image_rows(void *image, int32_t y0, int32_t rows, float *rgb);
gp_status cli_ink_rows(void *reader, int32_t y0, int32_t rows, uint8_t *inks);

#endif /* GP_CLI_ROWS_H */
