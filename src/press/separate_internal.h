/* SPDX-License-Identifier: MIT */
/*
 * What the separation's files share (separate.c, sep_color.c, sep_pdf.c, sep_tiff.c,
 * pdf_writer.c): the colour transform, the job every writer is given, and the writers, each of
 * which takes rows of five samples per pixel (C, M, Y, K and the spot, 0 = no ink, 8 bits or
 * native 16 bits) strip by strip.
 */
#ifndef GP_SEPARATE_INTERNAL_H
#define GP_SEPARATE_INTERNAL_H

#include "internal.h"

/* Rows converted at once: small enough that a 48 MP job stays far under its memory budget,
 * large enough to keep the threads busy. */
#define GP_SEP_STRIP_ROWS 64

/* ---- the colour transform (sep_color.c) ---- */

typedef struct gp__sep_color gp__sep_color;

/* Opens the profiles of `cfg` (whose defaults are already filled in), checks that the ink
 * profile is RGB and the press profile CMYK and usable for the intent, creates the transform
 * and fills the profile and limit fields of `info`. */
gp_status gp__sep_color_open(gp_ctx *ctx, const gp_separate_config *cfg, gp_separation_info *info,
                             gp__sep_color **out);
void gp__sep_color_close(gp__sep_color *color);
/* The press profile's bytes, as read from its file. Borrowed. */
const uint8_t *gp__sep_color_press_icc(const gp__sep_color *color, size_t *size);
/* Converts n pixels of r, g, b, w (8 bits) into c, m, y, k, s samples of `bits` bits, s = w
 * (or full - w with `silver`), and applies the coverage limit; adds the pixels it limited to
 * *limited and raises *max_coverage (percent) to the highest C+M+Y+K written. Thread-safe on
 * one transform (made with cmsFLAGS_NOCACHE) when each thread has its own counters. */
void gp__sep_color_convert(const gp__sep_color *color, const uint8_t *rgbw, size_t n, void *out,
                           uint64_t *limited, double *max_coverage);

/* ---- the job every writer is given ---- */

typedef struct gp__sep_job {
    gp_ctx *ctx;
    const char *path;     /* the final path, for messages */
    const char *tmp_path; /* the atomic temporary file */
    FILE *fp;             /* open on tmp_path (the PDF writer writes here; TIFF reopens) */
    const gp_separate_config *cfg;
    gp_separation_info *info;
    const uint8_t *icc; /* the press profile, embedded byte for byte */
    size_t icc_size;
    int32_t width, height; /* the image without bleed */
    int32_t bleed_px;      /* edge pixels repeated on each side (PDF) */
    uint8_t doc_id[16];    /* the document's id (PDF trailer, XMP) */
} gp__sep_job;

/* ---- PDF/X-4 (sep_pdf.c) ---- */

typedef struct gp__sep_pdf gp__sep_pdf;
gp_status gp__sep_pdf_begin(const gp__sep_job *job, gp__sep_pdf **out);
/* Appends `rows` rows of width * 5 samples. */
gp_status gp__sep_pdf_rows(gp__sep_pdf *w, const void *samples, int32_t rows);
/* Writes the rest of the file; the job's FILE stays open for the atomic commit. */
gp_status gp__sep_pdf_finish(gp__sep_pdf *w);
void gp__sep_pdf_destroy(gp__sep_pdf *w);

/* ---- separated TIFF (sep_tiff.c) ---- */

typedef struct gp__sep_tiff gp__sep_tiff;
gp_status gp__sep_tiff_begin(const gp__sep_job *job, gp__sep_tiff **out);
gp_status gp__sep_tiff_rows(gp__sep_tiff *w, const void *samples, int32_t rows);
gp_status gp__sep_tiff_finish(gp__sep_tiff *w);
void gp__sep_tiff_destroy(gp__sep_tiff *w);

/* ---- a small PDF object writer on zlib (pdf_writer.c) ---- */

/* The most objects a job's PDF has. */
#define GP_PDF_MAX_OBJECTS 32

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
/* Writes the cross-reference table and the trailer (/Root, /Info, /ID from 16 bytes). */
gp_status gp__pdf_finish(gp__pdf *pdf, int root, int info, const uint8_t id[16]);

/* ---- the image's Flate stream on the threads (sep_flate.c) ---- */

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

/* ---- the proof (sep_proof.c) ---- */

/* The bare metal's reflectance in the proof, linear, relative to the white ink's (full white
 * is the press profile's paper): a mid grey (sRGB level 124), between the virtual press's
 * diffuse 0.02 and its mirror 0.88 (docs/press.md, "The proof"). */
#define GP_SEP_PROOF_METAL 0.2

typedef struct gp__sep_proof gp__sep_proof;
/* The intent of the proof's transform for a separation made with `intent`. */
int gp__sep_proof_intent(int intent);
/* Starts the proof PNG at `path` (atomic) for a job of width x height pixels whose samples
 * have `bits` bits, converted `strip_rows` rows at a time, with the transform from the press
 * profile `icc` (borrowed for the call) to sRGB under the separation's `intent`. */
gp_status gp__sep_proof_begin(gp_ctx *ctx, const char *path, const uint8_t *icc, size_t icc_size,
                              int intent, int bits, int32_t width, int32_t height,
                              int32_t strip_rows, gp__sep_proof **out);
/* Converts n pixels of the separation's samples (c, m, y, k, s) with their ink map pixels
 * (r, g, b, w) into the proof's strip, from pixel `first` of the strip on. Thread-safe for
 * disjoint pixels. */
void gp__sep_proof_convert(const gp__sep_proof *p, const void *samples, const uint8_t *rgbw,
                           size_t n, size_t first);
/* Writes the strip's first `rows` rows into the PNG. */
gp_status gp__sep_proof_rows(gp__sep_proof *p, int32_t rows);
/* Ends the PNG, once every row is written. */
gp_status gp__sep_proof_finish(gp__sep_proof *p);
/* Commits the finished PNG (or holds it, while the context holds outputs). */
gp_status gp__sep_proof_commit(gp__sep_proof *p);
/* Frees the proof; a file not committed is removed. NULL: nothing. */
void gp__sep_proof_close(gp__sep_proof *p);

/* ---- shared helpers (separate.c) ---- */

/* 16 bytes that name this job: a hash of the clock, the process and `seed`. Not secret. */
void gp__sep_unique_id(const char *seed, uint8_t id[16]);
/* Writes "uuid:xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx" (46 bytes with the terminator). */
void gp__sep_uuid(const uint8_t id[16], char out[46]);

#endif /* GP_SEPARATE_INTERNAL_H */
