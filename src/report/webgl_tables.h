/* SPDX-License-Identifier: MIT */
/*
 * The tables the report's WebGL viewer evaluates (webgl_tables.c), so that C tests can check them
 * against the appearance table.
 */
#ifndef GP_REPORT_WEBGL_TABLES_H
#define GP_REPORT_WEBGL_TABLES_H

#include "internal.h"

/* The viewer's most frames along the sweep, and its roughness nodes. */
#define GP__VIEWER_MAX_FRAMES 2048
#define GP__VIEWER_ALPHAS 256

/*
 * What the viewer needs to evaluate any gamut sample at any half angle h of the viewing's sweep:
 * since the appearance is linear in rho_d and rho_s, A(h) = rho_d D(h) + rho_s S(alpha, h) per
 * channel, with D and S already divided by the normalizer that the print's render uses at h.
 * D and S are tabulated on a dense grid of half angles that holds every frame of the viewing,
 * S on nodes uniform in log(alpha) over the gamut's roughness; both come from
 * gp_appearance_of_ward, so the viewer follows the C model whatever the lighting (a probe too).
 */
typedef struct gp__viewer_tables {
    int frames;        /* dense frames, 1..GP__VIEWER_MAX_FRAMES */
    int per_frame;     /* dense frames per frame of the viewing: frame t is t * per_frame,
                          the steps between two frames even (the frames need not be) */
    double *half_deg;  /* frames: each dense frame's half angle, rising */
    int alphas;        /* GP__VIEWER_ALPHAS */
    double log_a0;     /* log(alpha) of node 0 */
    double log_step;   /* between nodes */
    float *diffuse;    /* frames * 3: D(h) */
    float *spec;       /* frames * alphas * 3: S(alpha_i, h), index (f * alphas + i) * 3 + ch */
    double *light_deg; /* frames: the light's polar angle in the print's frame */
    double *view_deg;  /* frames: the view's */
} gp__viewer_tables;

/* Computes the tables for `gamut` under `viewing`, whose table is `appearance`. */
gp_status gp__viewer_tables_compute(gp_ctx *ctx, const gp_gamut *gamut, const gp_viewing *viewing,
                                    const gp_appearance *appearance, gp__viewer_tables *out);

/* Frees the tables; safe on a zeroed struct. */
void gp__viewer_tables_free(gp_ctx *ctx, gp__viewer_tables *tables);

/* The shader's formula in C: sample `ward` at dense frame f, 3 values. */
void gp__viewer_eval(const gp__viewer_tables *tables, const gp_ward *ward, int f, float out[3]);

#endif /* GP_REPORT_WEBGL_TABLES_H */
