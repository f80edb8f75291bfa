/* SPDX-License-Identifier: MIT */
/* Opening a TIFF through libtiff with per-handle message handlers, so that libtiff never prints
 * (libtiff >= 4.5), and reading the tags that say how its samples lie: the ink map's reader and
 * writer, the separation's reader of ink maps and the separated TIFF share them. */
#ifndef GP_TIFF_OPEN_H
#define GP_TIFF_OPEN_H

#include <stdbool.h>
#include <stdint.h>
#include <tiffio.h>

/* libtiff's first error message for one open file; its warnings (unknown tags and the like)
 * are not worth a message. */
typedef struct gp__tiff_messages {
    char reason[512];
} gp__tiff_messages;

/* TIFFOpenExt of `file` in `mode` with its messages going to `msg` (cleared first); NULL on
 * failure, also when libtiff is out of memory. */
TIFF *gp__tiff_open(gp__tiff_messages *msg, const char *file, const char *mode);
/* The first error message, or "unknown error". */
const char *gp__tiff_reason(const gp__tiff_messages *msg);
/* Rows per strip of about 64 KiB, at least one. */
uint32_t gp__tiff_rows_per_strip(size_t row_bytes);
/* Sets the tags every TIFF we write has: its size, `samples` contiguous unsigned samples of
 * `bits` bits in `photometric`, top-left, LZW or Deflate (level 1) with the horizontal predictor,
 * strips of about 64 KiB (of rows of `row_bytes`), and our name. False when libtiff refuses one. */
bool gp__tiff_set_common_tags(TIFF *tif, uint32_t width, uint32_t height, uint16_t samples,
                              uint16_t bits, uint16_t photometric, bool lzw, size_t row_bytes);
/* Writes the directory of a file written row by row and closes it (*tif is NULL after, either
 * way); false when the directory could not be written (the reason is in its messages). */
bool gp__tiff_finish(TIFF **tif);

/* How a file's samples lie, as its tags say. */
typedef struct gp__tiff_fields {
    uint32_t width, height;                 /* 0 when the tag is missing */
    uint16_t samples, bits, planar, format; /* libtiff's defaults when missing */
    uint16_t photometric;                   /* PHOTOMETRIC_RGB when missing */
} gp__tiff_fields;

/* NULL if the fields are an ink map's colour model (RGB, or no photometric tag); else what the
 * photometric interpretation says the file is ("CMYK", "greyscale", ...), for a message. */
const char *gp__tiff_not_rgb(const gp__tiff_fields *f);

/* Reads the fields of the open file's current directory. */
void gp__tiff_get_fields(TIFF *tif, gp__tiff_fields *f);

#endif /* GP_TIFF_OPEN_H */
