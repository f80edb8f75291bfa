/* SPDX-License-Identifier: MIT */
/*
 * A small streaming PDF object writer on zlib (pdf_writer.c).
 */
#ifndef GP_PRESS_PDF_WRITER_H
#define GP_PRESS_PDF_WRITER_H

#include "internal.h"

/* The most objects a job's PDF has. */
#define GP_PDF_MAX_OBJECTS 128 /* the job's 15, and the slug's font: 71 glyphs, 2 more */

typedef struct gp__pdf gp__pdf;
gp_status gp__pdf_create(gp_ctx *ctx, const char *path, FILE *fp, gp__pdf **out);
void gp__pdf_destroy(gp__pdf *pdf);

/* A new object number (1, 2, ...), written later with gp__pdf_obj_begin. */
int gp__pdf_reserve(gp__pdf *pdf);

/* Starts object `num`: records its offset and writes "num 0 obj". */
void gp__pdf_obj_begin(gp__pdf *pdf, int num);
void gp__pdf_obj_end(gp__pdf *pdf);

/* Writes text into the file (outside streams). */
void gp__pdf_printf(gp__pdf *pdf, const char *fmt, ...) GP_PRINTF(2, 3);

/* Writes s as a PDF literal string, escaped (ASCII; other bytes as octal escapes). */
void gp__pdf_string(gp__pdf *pdf, const char *s);

/* Writes UTF-8 text as a PDF text string: literal when it is printable ASCII, else UTF-16BE. */
void gp__pdf_text(gp__pdf *pdf, const char *s);

/* Writes s as a PDF name, "/" and #xx escapes for anything outside the regular characters. */
void gp__pdf_name(gp__pdf *pdf, const char *s);

/* Starts a stream after its dictionary (which must hold /Length): Flate-compressed if `flate`. */
gp_status gp__pdf_stream_begin(gp__pdf *pdf, int flate);
gp_status gp__pdf_stream_write(gp__pdf *pdf, const void *data, size_t n);

/* Ends the stream; *length is its length in the file. */
gp_status gp__pdf_stream_end(gp__pdf *pdf, uint64_t *length);
/* Writes object `num` as a stream whose whole content is known, unfiltered, with a direct
 * /Length after the other entries of `dict` (may be ""). */
gp_status gp__pdf_small_stream(gp__pdf *pdf, int num, const char *dict, const void *data, size_t n);

/* Writes the cross-reference table and the trailer (/Root, /Info, /ID from 16 bytes). */
gp_status gp__pdf_finish(gp__pdf *pdf, int root, int info, const uint8_t id[16]);

#endif /* GP_PRESS_PDF_WRITER_H */
