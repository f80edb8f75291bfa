/* SPDX-License-Identifier: MIT */
/*
 * The realized model (model.c): an appearance table over its gamut's grid, evaluated at any
 * ink. Private to the library; never installed.
 */
#ifndef GP_MODEL_H
#define GP_MODEL_H

#include "internal.h"

/* An appearance table over its gamut's grid: how any ink, between samples too, looks. */
typedef struct gp__model {
    const float *table;     /* rows * dims: sample k's row r at r * dims + t * 3 + ch */
    const uint32_t *row_of; /* sample k's row r (only the rows of some samples: appearance's
                               gp__appearance_rows), or NULL: r = k */
    size_t samples;
    int frames;
    int dims; /* 3 T */
    int count[4];
    const float *level[4];
    size_t stride[4];
    float lo[4], hi[4]; /* the ink box of the grid */
    int qlo[4], qhi[4]; /* the 8-bit inks inside it */
} gp__model;

/* The model of a gamut and its appearance table (both borrowed: they must outlive it); refuses a
 * table that is not the gamut's, or a grid with no 8-bit ink inside a channel's levels. */
gp_status gp__model_init(gp_ctx *ctx, const gp_gamut *gamut, const gp_appearance *appearance,
                         gp__model *model);
/* The appearance of a (clamped) ink: the multilinear blend of the 16 surrounding samples'
 * rows, dims floats into out; with jac != NULL also d out / d ink, jac[i * dims + d]. */
void gp__model_eval(const gp__model *model, const float ink[4], float *out, float *jac);
void gp__model_eval_u8(const gp__model *model, const uint8_t ink[4], float *out);
/* Sets needed[k] (one byte per gamut sample) for the 16 samples gp__model_eval_u8 blends for
 * the ink: the rows of the table it reads. The table may be absent (model->table unused). */
void gp__model_mark_u8(const gp__model *model, const uint8_t ink[4], uint8_t *needed);
/* The appearances of the 16 8-bit inks with channel c at lo[c] or hi[c] (lo[c] <= hi[c] <=
 * lo[c] + 1): corner k (channel c at hi where bit c of k is set) in out[k * dims ..], as
 * gp__model_eval_u8 of each but from one shared blend. scratch: 16 * dims floats. */
void gp__model_eval_box(const gp__model *model, const int lo[4], const int hi[4], float *out,
                        float *scratch);

#endif /* GP_MODEL_H */
