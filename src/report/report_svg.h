/* SPDX-License-Identifier: MIT */
/*
 * The report's plots as inline SVG (report_svg.c).
 */
#ifndef GP_REPORT_REPORT_SVG_H
#define GP_REPORT_REPORT_SVG_H

#include "internal.h"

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

#endif /* GP_REPORT_REPORT_SVG_H */
