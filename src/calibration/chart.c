/* SPDX-License-Identifier: MIT */
/*
 * The calibration chart's layout and its pages as ink maps (include/glossprint/chart.h,
 * docs/calibration.md). Each page is a ring of square slots inside a bare-metal margin: AprilTag
 * markers (each in a 2-cell surround of white ink) at the corners and at every third slot between,
 * full-white and bare-metal reference blocks in the other slots, so that markers and references are
 * spread over the whole page (a camera sees the light fall off across it); the patches fill the
 * inside, one cell of bare metal away from the ring.
 */
#include "calibration/chart_internal.h"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>
#include <math.h>
#include <string.h>

/* tag36h11: 10 x 10 cells with the white quiet zone, 587 ids */
#define MARKER_CELLS 10
#define MARKER_IDS 587
/* A ring slot's side in marker cells: the marker and one more cell of white ink around it, so
 * that 2 cells of white part its black border from the bare metal. AprilTag thresholds each
 * pixel between the darkest and brightest of its neighbourhood; a one-cell quiet zone next to a
 * metal glinting at the mirror put the marker's white and black both below that threshold (the
 * fit retried its grey copy at lower tops to find them). */
#define SLOT_CELLS 12
/* The white cells between a slot's edge and its marker's quiet zone. */
#define SURROUND_CELLS ((SLOT_CELLS - MARKER_CELLS) / 2)
/* every MARKER_EVERY-th slot of the ring is a marker (and each corner) */
#define MARKER_EVERY 3

static const uint8_t INK_WHITE[4] = {255, 255, 255, 255};
static const uint8_t INK_METAL[4] = {255, 255, 255, 0};
static const uint8_t INK_BLACK_ON_WHITE[4] = {0, 0, 0, 255};

void
gp_chart_config_init(gp_chart_config *config)
{
    if (config)
        *config = (gp_chart_config)GP_CHART_INIT;
}

static int32_t
mm_to_px(double mm, double dpi)
{
    return (int32_t)floor(mm * dpi / 25.4 + 0.5);
}

static gp_status
check_config(gp_ctx *ctx, const gp_chart_config *c)
{
    if (c->levels < 2 || c->levels > GP_CHART_MAX_LEVELS)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "chart levels %d is outside 2-%d", c->levels,
                        GP_CHART_MAX_LEVELS);
    if (c->patch_px < 4 || c->patch_px > 4096)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "chart patch of %d pixels is outside 4-4096",
                        c->patch_px);
    if (!(c->dpi >= 50 && c->dpi <= 4800))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "chart resolution %g dpi is outside 50-4800",
                        c->dpi);
    if (!(c->sheet_w_mm >= 20 && c->sheet_w_mm <= 5000 && c->sheet_h_mm >= 20 &&
          c->sheet_h_mm <= 5000))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "chart sheet %g x %g mm is outside 20-5000 mm a side", c->sheet_w_mm,
                        c->sheet_h_mm);
    if (!(c->margin_mm >= 0 && c->margin_mm <= 100))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "chart margin %g mm is outside 0-100",
                        c->margin_mm);
    if (!(c->marker_mm >= 2 && c->marker_mm <= 200))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "chart marker %g mm is outside 2-200",
                        c->marker_mm);
    return GP_OK;
}

/* The ring's slots of one page, in order around it: the top row left to right, the right
 * column down, the bottom row right to left, the left column up. */
static size_t
ring_slots(int32_t nx, int32_t ny)
{
    return 2 * (size_t)nx + 2 * (size_t)(ny - 2);
}

static void
ring_slot(int32_t nx, int32_t ny, size_t s, int32_t *i, int32_t *j)
{
    const size_t top = (size_t)nx, right = top + (size_t)(ny - 2), bottom = right + (size_t)nx;
    if (s < top) {
        *i = (int32_t)s;
        *j = 0;
    } else if (s < right) {
        *i = nx - 1;
        *j = (int32_t)(s - top) + 1;
    } else if (s < bottom) {
        *i = nx - 1 - (int32_t)(s - right);
        *j = ny - 1;
    } else {
        *i = 0;
        *j = ny - 2 - (int32_t)(s - bottom);
    }
}

static bool
is_corner(int32_t nx, int32_t ny, int32_t i, int32_t j)
{
    return (i == 0 || i == nx - 1) && (j == 0 || j == ny - 1);
}

/* Lays out one page's ring (markers from id `first_id`) and grid shape; counts only when the
 * arrays are NULL. */
static void
layout_ring(const gp__chart_geometry *g, int first_id, gp_chart_marker *markers,
            size_t *marker_count, gp_chart_reference *refs, size_t *ref_count)
{
    const size_t slots = ring_slots(g->nx, g->ny);
    size_t nm = 0, nr = 0;
    for (size_t s = 0; s < slots; s++) {
        int32_t i, j;
        ring_slot(g->nx, g->ny, s, &i, &j);
        const int32_t x = g->frame_x + i * g->slot_px, y = g->frame_y + j * g->slot_px;
        const bool marker = is_corner(g->nx, g->ny, i, j) || s % MARKER_EVERY == 0;
        if (marker) {
            if (markers) {
                gp_chart_marker *m = &markers[nm];
                const double c = g->cell_px;
                m->id = first_id + (int)nm;
                m->x = x + SURROUND_CELLS * g->cell_px;
                m->y = y + SURROUND_CELLS * g->cell_px;
                m->cell_px = g->cell_px;
                const double mx = m->x, my = m->y;
                const double corners[4][2] = {{mx + c, my + 9 * c},
                                              {mx + 9 * c, my + 9 * c},
                                              {mx + 9 * c, my + c},
                                              {mx + c, my + c}};
                memcpy(m->corners, corners, sizeof corners);
            }
            nm++;
        } else {
            if (refs)
                refs[nr] = (gp_chart_reference){nr % 2 == 0 ? GP_CHART_WHITE : GP_CHART_METAL, x, y,
                                                g->slot_px, g->slot_px};
            nr++;
        }
    }
    *marker_count = nm;
    *ref_count = nr;
}

static gp_status
geometry_of(gp_ctx *ctx, const gp_chart_config *c, gp__chart_geometry *g)
{
    memset(g, 0, sizeof *g);
    g->width = mm_to_px(c->sheet_w_mm, c->dpi);
    g->height = mm_to_px(c->sheet_h_mm, c->dpi);
    gp_status st = gp__ctx_check_image(ctx, NULL, g->width, g->height);
    if (st != GP_OK)
        return st;
    const int32_t margin = mm_to_px(c->margin_mm, c->dpi);
    g->cell_px = mm_to_px(c->marker_mm / MARKER_CELLS, c->dpi);
    if (g->cell_px < 1)
        g->cell_px = 1;
    g->slot_px = SLOT_CELLS * g->cell_px;
    g->nx = (g->width - 2 * margin) / g->slot_px;
    g->ny = (g->height - 2 * margin) / g->slot_px;
    if (g->nx < 3 || g->ny < 3)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "a %g x %g mm sheet cannot hold a frame of %g mm markers inside a %g mm "
                        "margin",
                        c->sheet_w_mm, c->sheet_h_mm, c->marker_mm, c->margin_mm);
    g->frame_x = (g->width - g->nx * g->slot_px) / 2;
    g->frame_y = (g->height - g->ny * g->slot_px) / 2;
    /* the patches inside the ring, one marker cell of bare metal away from it */
    const int32_t inner_w = (g->nx - 2) * g->slot_px - 2 * g->cell_px;
    const int32_t inner_h = (g->ny - 2) * g->slot_px - 2 * g->cell_px;
    g->columns = inner_w / c->patch_px;
    g->rows_max = inner_h / c->patch_px;
    if (g->columns < 1 || g->rows_max < 1)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "a %g x %g mm sheet has no room for a %d-pixel patch inside its frame",
                        c->sheet_w_mm, c->sheet_h_mm, c->patch_px);
    g->grid_x = g->frame_x + g->slot_px + g->cell_px + (inner_w - g->columns * c->patch_px) / 2;
    g->grid_y = g->frame_y + g->slot_px + g->cell_px;
    layout_ring(g, 0, NULL, &g->markers_per_page, NULL, &g->refs_per_page);
    return GP_OK;
}

void
gp_chart_destroy(gp_chart *chart)
{
    if (!chart)
        return;
    gp_ctx *ctx = chart->ctx;
    gp__free(ctx, chart->grids);
    gp__free(ctx, chart->markers);
    gp__free(ctx, chart->refs);
    gp__free(ctx, chart->separation);
    gp__free(ctx, chart);
}

gp_status
gp_chart_create(gp_ctx *ctx, const gp_chart_config *config, gp_chart **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!out || !config)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_chart_create: bad arguments");
    *out = NULL;
    gp_chart_config c = GP_CHART_INIT;
    if (!gp__options_prefix(&c, config, sizeof c))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_chart_create: the config's size %zu is not one this library knows",
                        config->size);
    gp_status st = check_config(ctx, &c);
    gp__chart_geometry g;
    if (st == GP_OK)
        st = geometry_of(ctx, &c, &g);
    if (st != GP_OK)
        return st;
    const size_t levels = (size_t)c.levels;
    const size_t combinations = levels * levels * levels * levels;
    const size_t per_page = (size_t)g.columns * (size_t)g.rows_max;
    const size_t pages = (combinations + per_page - 1) / per_page;
    if (pages * g.markers_per_page > MARKER_IDS)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "the chart needs %zu pages of %zu markers, more than the %d ids of "
                        "tag36h11: use a larger sheet or smaller patches",
                        pages, g.markers_per_page, MARKER_IDS);
    gp_chart *chart = gp__calloc_array(ctx, 1, sizeof *chart);
    if (!chart)
        return ctx->last_status;
    chart->ctx = ctx;
    chart->config = c;
    chart->geometry = g;
    chart->combinations = combinations;
    chart->pages = (int)pages;
    chart->grids = gp__calloc_array(ctx, pages, sizeof *chart->grids);
    chart->markers = gp__calloc_array(ctx, pages * g.markers_per_page, sizeof *chart->markers);
    chart->refs = gp__calloc_array(ctx, pages * g.refs_per_page, sizeof *chart->refs);
    if (!chart->grids || !chart->markers || !chart->refs) {
        gp_chart_destroy(chart);
        return ctx->last_status;
    }
    for (size_t p = 0; p < pages; p++) {
        gp_chart_grid *grid = &chart->grids[p];
        grid->x = g.grid_x;
        grid->y = g.grid_y;
        grid->columns = g.columns;
        grid->first = p * per_page;
        grid->count = combinations - grid->first < per_page ? combinations - grid->first : per_page;
        grid->rows = (int32_t)((grid->count + (size_t)g.columns - 1) / (size_t)g.columns);
        size_t nm, nr;
        layout_ring(&g, (int)(p * g.markers_per_page), chart->markers + p * g.markers_per_page, &nm,
                    chart->refs + p * g.refs_per_page, &nr);
    }
    *out = chart;
    return GP_OK;
}

const gp_chart_config *
gp_chart_get_config(const gp_chart *chart)
{
    return chart ? &chart->config : NULL;
}

int
gp_chart_levels(const gp_chart *chart)
{
    return chart ? chart->config.levels : 0;
}

uint8_t
gp_chart_level_value(const gp_chart *chart, int i)
{
    if (!chart || i < 0 || i >= chart->config.levels)
        return 0;
    return (uint8_t)((255 * i + (chart->config.levels - 1) / 2) / (chart->config.levels - 1));
}

size_t
gp_chart_combinations(const gp_chart *chart)
{
    return chart ? chart->combinations : 0;
}

void
gp_chart_combination_ink(const gp_chart *chart, size_t k, uint8_t ink[4])
{
    const size_t n = (size_t)chart->config.levels;
    for (int c = 3; c >= 0; c--) {
        ink[c] = gp_chart_level_value(chart, (int)(k % n));
        k /= n;
    }
}

int
gp_chart_pages(const gp_chart *chart)
{
    return chart ? chart->pages : 0;
}

void
gp_chart_page_size(const gp_chart *chart, int page, int32_t *width, int32_t *height)
{
    (void)page; /* every page is the sheet */
    *width = chart->geometry.width;
    *height = chart->geometry.height;
}

const gp_chart_grid *
gp_chart_page_grid(const gp_chart *chart, int page)
{
    return chart && page >= 0 && page < chart->pages ? &chart->grids[page] : NULL;
}

const gp_chart_marker *
gp_chart_page_markers(const gp_chart *chart, int page, size_t *count)
{
    *count = 0;
    if (!chart || page < 0 || page >= chart->pages)
        return NULL;
    *count = chart->geometry.markers_per_page;
    return chart->markers + (size_t)page * chart->geometry.markers_per_page;
}

const gp_chart_reference *
gp_chart_page_references(const gp_chart *chart, int page, size_t *count)
{
    *count = 0;
    if (!chart || page < 0 || page >= chart->pages)
        return NULL;
    *count = chart->geometry.refs_per_page;
    return chart->refs + (size_t)page * chart->geometry.refs_per_page;
}

void
gp_chart_combination_place(const gp_chart *chart, size_t k, int *page, int32_t *x, int32_t *y)
{
    const size_t per_page = (size_t)chart->geometry.columns * (size_t)chart->geometry.rows_max;
    const size_t p = k / per_page, j = k % per_page;
    const int32_t patch = chart->config.patch_px;
    *page = (int)p;
    *x = chart->geometry.grid_x + (int32_t)(j % (size_t)chart->geometry.columns) * patch;
    *y = chart->geometry.grid_y + (int32_t)(j / (size_t)chart->geometry.columns) * patch;
}

static void
fill(uint8_t *data, int32_t width, int32_t x, int32_t y, int32_t w, int32_t h, const uint8_t ink[4])
{
    for (int32_t r = y; r < y + h; r++)
        for (int32_t c = x; c < x + w; c++)
            memcpy(data + ((size_t)r * (size_t)width + (size_t)c) * 4, ink, 4);
}

gp_status
gp_chart_page_inkmap(gp_ctx *ctx, const gp_chart *chart, int page, gp_inkmap **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!chart || !out || page < 0 || page >= chart->pages)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_chart_page_inkmap: bad arguments");
    *out = NULL;
    const gp__chart_geometry *g = &chart->geometry;
    gp_inkmap *map;
    gp_status st = gp_inkmap_create(ctx, g->width, g->height, &map);
    if (st != GP_OK)
        return st;
    apriltag_family_t *family = tag36h11_create();
    if (!family) {
        gp_inkmap_destroy(map);
        return gp__fail(ctx, GP_ERR_NOMEM, NULL, "cannot create the tag36h11 family");
    }
    uint8_t *data = gp_inkmap_data(map);
    fill(data, g->width, 0, 0, g->width, g->height, INK_METAL);
    size_t nm, nr;
    const gp_chart_marker *markers = gp_chart_page_markers(chart, page, &nm);
    const gp_chart_reference *refs = gp_chart_page_references(chart, page, &nr);
    for (size_t i = 0; i < nm && st == GP_OK; i++) {
        image_u8_t *tag = apriltag_to_image(family, markers[i].id);
        if (!tag || tag->width != MARKER_CELLS || tag->height != MARKER_CELLS) {
            st = gp__fail(ctx, GP_ERR_NOMEM, NULL, "cannot draw marker %d", markers[i].id);
        } else {
            const int32_t c = markers[i].cell_px;
            /* The surround: the whole slot white ink, the marker inside it. */
            fill(data, g->width, markers[i].x - SURROUND_CELLS * c,
                 markers[i].y - SURROUND_CELLS * c, SLOT_CELLS * c, SLOT_CELLS * c, INK_WHITE);
            for (int32_t v = 0; v < MARKER_CELLS; v++)
                for (int32_t u = 0; u < MARKER_CELLS; u++) {
                    const bool white = tag->buf[v * tag->stride + u] != 0;
                    fill(data, g->width, markers[i].x + u * c, markers[i].y + v * c, c, c,
                         white ? INK_WHITE : INK_BLACK_ON_WHITE);
                }
        }
        if (tag)
            image_u8_destroy(tag);
    }
    tag36h11_destroy(family);
    for (size_t i = 0; i < nr; i++)
        fill(data, g->width, refs[i].x, refs[i].y, refs[i].width, refs[i].height,
             refs[i].kind == GP_CHART_WHITE ? INK_WHITE : INK_METAL);
    const gp_chart_grid *grid = &chart->grids[page];
    const int32_t patch = chart->config.patch_px;
    for (size_t j = 0; j < grid->count; j++) {
        uint8_t ink[4];
        gp_chart_combination_ink(chart, grid->first + j, ink);
        fill(data, g->width, grid->x + (int32_t)(j % (size_t)grid->columns) * patch,
             grid->y + (int32_t)(j / (size_t)grid->columns) * patch, patch, patch, ink);
    }
    if (st != GP_OK) {
        gp_inkmap_destroy(map);
        return st;
    }
    *out = map;
    return GP_OK;
}
