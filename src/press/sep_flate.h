/* SPDX-License-Identifier: MIT */
/*
 * The image's Flate stream, compressed on the threads (sep_flate.c).
 */
#ifndef GP_PRESS_SEP_FLATE_H
#define GP_PRESS_SEP_FLATE_H

#include "internal.h"
#include "press/pdf_writer.h"

typedef struct gp__sep_flate gp__sep_flate;

/* For rows of `row_bytes` bytes, compressed on the context's threads into one zlib stream. */
gp_status gp__sep_flate_create(gp_ctx *ctx, size_t row_bytes, gp__sep_flate **out);
void gp__sep_flate_destroy(gp__sep_flate *f);

/* Writes the zlib header into pdf's open (unfiltered) stream. */
gp_status gp__sep_flate_begin(gp__sep_flate *f, gp__pdf *pdf);

/* Takes one row (copied); every so many rows, encodes them and writes them to the stream. */
gp_status gp__sep_flate_row(gp__sep_flate *f, gp__pdf *pdf, const uint8_t *row);

/* Encodes the rows left and ends the zlib stream (final block, Adler-32). */
gp_status gp__sep_flate_finish(gp__sep_flate *f, gp__pdf *pdf);

#endif /* GP_PRESS_SEP_FLATE_H */
