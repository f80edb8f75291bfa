/* SPDX-License-Identifier: MIT */
/*
 * The job's sRGB proof through the press profile (sep_proof.c).
 */
#ifndef GP_PRESS_SEP_PROOF_H
#define GP_PRESS_SEP_PROOF_H

#include "internal.h"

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

#endif /* GP_PRESS_SEP_PROOF_H */
