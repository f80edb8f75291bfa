/* SPDX-License-Identifier: MIT */
/*
 * Private to the renderer and the report (render.c, webgl_tables.c, report_html.c, report_svg.c):
 * the tables the report's WebGL viewer evaluates, so that C tests can check them against the
 * appearance table, and the in-memory PNG and base64 helpers of the report.
 */
#ifndef GP_REPORT_INTERNAL_H
#define GP_REPORT_INTERNAL_H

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

/* A growing byte buffer in the context's memory. */
typedef struct gp__buffer {
    uint8_t *data;
    size_t size;
    size_t cap;
} gp__buffer;

/* Appends n bytes; on failure (reported) the buffer is unchanged. */
gp_status gp__buffer_append(gp_ctx *ctx, gp__buffer *b, const void *data, size_t n);
void gp__buffer_free(gp_ctx *ctx, gp__buffer *b);
/* Encodes 8-bit samples (3 or 4 per pixel) as a PNG in memory. */
gp_status gp__png_encode(gp_ctx *ctx, int32_t width, int32_t height, int samples,
                         const uint8_t *pixels, gp__buffer *out);
/* Writes `n` bytes as base64 to `fp`. */
void gp__base64_write(FILE *fp, const void *data, size_t n);

/* ---- inline SVG plots (report_svg.c) ---- */

/* One line or scatter series of a plot; x and y are borrowed. */
typedef struct gp__series {
    const char *name;   /* in the legend; NULL: not listed */
    const char *colour; /* an SVG colour such as "#1f77b4" */
    int dashed;         /* 1: a dashed line (targets, initial values) */
    int points;         /* 1: dots instead of a line */
    int n;
    const double *x;
    const double *y;
} gp__series;

/* A plot: x0 >= x1 (or y0 >= y1) takes that axis's range from the data. */
typedef struct gp__plot {
    const char *id; /* unique in the page, [a-z0-9-] */
    const char *title;
    const char *xlabel;
    const char *ylabel;
    double x0, x1, y0, y1;
    int nseries;
    const gp__series *series;
} gp__plot;

/* Writes the plot as one <svg> element. */
void gp__svg_plot(FILE *fp, const gp__plot *plot);
/* Writes text escaped for HTML content and attribute values. */
void gp__html_text(FILE *fp, const char *s);

#endif /* GP_REPORT_INTERNAL_H */
