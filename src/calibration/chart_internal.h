/* SPDX-License-Identifier: MIT */
/* The calibration chart's private parts, shared by its layout (chart.c) and its JSON
 * (chart_json.c). */
#ifndef GP_CALIBRATION_CHART_INTERNAL_H
#define GP_CALIBRATION_CHART_INTERNAL_H

#include "internal.h"

/* A page's geometry, the same on every page: pixels. */
typedef struct gp__chart_geometry {
    int32_t width, height; /* the sheet */
    int32_t cell_px,
        slot_px; /* a marker cell; a slot of the ring (12 cells: a marker and its white surround) */
    int32_t nx, ny;            /* the ring's slots across and down */
    int32_t frame_x, frame_y;  /* the ring's top-left pixel */
    int32_t grid_x, grid_y;    /* the patches' top-left pixel */
    int32_t columns, rows_max; /* the patches a page holds */
    size_t markers_per_page, refs_per_page;
} gp__chart_geometry;

struct gp_chart {
    gp_ctx *ctx;
    gp_chart_config config; /* every default filled in */
    gp__chart_geometry geometry;
    size_t combinations;
    int pages;
    gp_chart_grid *grids;     /* one per page */
    gp_chart_marker *markers; /* markers_per_page per page */
    gp_chart_reference *refs; /* refs_per_page per page */
    char *separation;         /* the separation a layout read back recorded, as JSON (NULL:
                                 none, or a chart made by gp_chart_create) */
};

/* The separation the chart's layout recorded, as one line of JSON; NULL: none. Borrowed. */
const char *gp__chart_separation(const gp_chart *chart);

#endif
