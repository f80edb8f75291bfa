/* SPDX-License-Identifier: MIT */
/*
 * The calibration chart (docs/calibration.md): every combination of N levels per ink as a
 * square patch, laid out on one or more pages of a sheet, each page framed by AprilTag markers
 * (family tag36h11, black ink on full white ink, so that their contrast holds at every angle:
 * bare metal's inverts at the mirror) and by reference blocks of full white ink and of bare
 * metal, which a fit uses to tie the photographs' exposures together. A chart is printed exactly
 * as a print is (the same separation), photographed under known light and camera directions,
 * and fitted back into a gamut (Dong et al. 2012, Sec. 3.1, measured the same chart with a
 * linear light source rig). Included by glossprint.h; do not include on its own.
 *
 * Coordinates are in pixels of the page's ink map, x to the right and y down, the origin at the
 * page's top-left corner; millimetres are pixels times 25.4 / dpi.
 *
 * Thread safety: a gp_chart is immutable once made; it may be read from any number of threads.
 */
#ifndef GLOSSPRINT_CHART_H
#define GLOSSPRINT_CHART_H

#ifdef __cplusplus
extern "C" {
#endif

/** The most levels per ink a chart holds (16^4 = 65,536 patches, the paper's chart). */
#define GP_CHART_MAX_LEVELS 16

/**
 * What chart to make. Initialize with GP_CHART_INIT (or gp_chart_config_init), then change
 * fields.
 */
typedef struct gp_chart_config {
    size_t size;       /**< sizeof(gp_chart_config), set by GP_CHART_INIT */
    int levels;        /**< levels per ink, 2 to GP_CHART_MAX_LEVELS (default 16), evenly
                            spaced over 0-255 */
    int patch_px;      /**< a patch's side in pixels, 4 or more (default 20, as the paper) */
    double dpi;        /**< pixels per inch (default 700, as the paper) */
    double sheet_w_mm; /**< the sheet (default A4 portrait: 210 x 297 mm) */
    double sheet_h_mm;
    double margin_mm; /**< bare metal around each page's frame (default 3) */
    double marker_mm; /**< a marker's side, its white quiet zone included (default 8); its ring
                           slot is 1.2 times that, a cell more of white ink around it */
} gp_chart_config;

#define GP_CHART_INIT                                                                              \
    {                                                                                              \
        sizeof(gp_chart_config), 16, 20, 700.0, 210.0, 297.0, 3.0, 8.0                             \
    }

/** Sets *config to the defaults of GP_CHART_INIT (for bindings that cannot use the macro). */
GP_API void gp_chart_config_init(gp_chart_config *config);

/** A chart's layout. */
typedef struct gp_chart gp_chart;

/** Where one page's patches are: combination first + j is at column j % columns and row
 * j / columns of the grid, its top-left pixel (x + column patch_px, y + row patch_px). */
typedef struct gp_chart_grid {
    int32_t x, y;          /**< the grid's top-left pixel */
    int32_t columns, rows; /**< the grid's shape (the last row may be partly filled) */
    size_t first, count;   /**< the combinations on this page: first .. first + count - 1 */
} gp_chart_grid;

/** One AprilTag marker (tag36h11) on a page. */
typedef struct gp_chart_marker {
    int id;          /**< the tag's id, unique over the chart's pages */
    int32_t x, y;    /**< the top-left pixel of the marker, its quiet zone included */
    int32_t cell_px; /**< one of its 10 x 10 cells (8 x 8 inside the quiet zone) */
    /** The corners of the tag's black border square, in the order AprilTag's detector reports
     * them (apriltag_detection_t.p): (x + c, y + 9c), (x + 9c, y + 9c), (x + 9c, y + c),
     * (x + c, y + c) for c = cell_px, each a pixel's edge (not its centre). */
    double corners[4][2];
} gp_chart_marker;

/** Kinds of reference block. */
typedef enum gp_chart_reference_kind {
    GP_CHART_WHITE = 0, /**< full white ink under no colour: ink (255, 255, 255, 255) */
    GP_CHART_METAL = 1  /**< bare metal: ink (255, 255, 255, 0) */
} gp_chart_reference_kind;

/** A reference block: a rectangle of one known ink. */
typedef struct gp_chart_reference {
    gp_chart_reference_kind kind;
    int32_t x, y, width, height;
} gp_chart_reference;

/**
 * Lays out a chart. Pages as many as the combinations need. Errors: GP_ERR_INVALID_ARG (a
 * field out of range, a sheet too small for one row of patches inside its frame, with the
 * reason), GP_ERR_LIMIT (a page past the context's pixel limit), GP_ERR_NOMEM. Owned:
 * gp_chart_destroy.
 */
GP_API gp_status gp_chart_create(gp_ctx *ctx, const gp_chart_config *config, gp_chart **out);
/** Destroys a chart. NULL is a no-op. */
GP_API void gp_chart_destroy(gp_chart *chart);

/** The configuration the chart was made from (every default filled in). Borrowed. */
GP_API const gp_chart_config *gp_chart_get_config(const gp_chart *chart);
/** The levels per ink and their values: value[i] = round(255 i / (levels - 1)). */
GP_API int gp_chart_levels(const gp_chart *chart);
GP_API uint8_t gp_chart_level_value(const gp_chart *chart, int i);
/** The number of combinations: levels^4, combination k in the order of gamut samples
 * (docs/gamut-csv.md): k = ((ir levels + ig) levels + ib) levels + iw. */
GP_API size_t gp_chart_combinations(const gp_chart *chart);
/** The ink of combination k (r, g, b, w). */
GP_API void gp_chart_combination_ink(const gp_chart *chart, size_t k, uint8_t ink[4]);

GP_API int gp_chart_pages(const gp_chart *chart);
/** A page's size in pixels. */
GP_API void gp_chart_page_size(const gp_chart *chart, int page, int32_t *width, int32_t *height);
/** A page's patch grid. Borrowed. */
GP_API const gp_chart_grid *gp_chart_page_grid(const gp_chart *chart, int page);
/** A page's markers: *count of them. Borrowed. */
GP_API const gp_chart_marker *gp_chart_page_markers(const gp_chart *chart, int page, size_t *count);
/** A page's reference blocks: *count of them. Borrowed. */
GP_API const gp_chart_reference *gp_chart_page_references(const gp_chart *chart, int page,
                                                          size_t *count);
/** Where combination k is: its page and its patch's top-left pixel (the side is patch_px). */
GP_API void gp_chart_combination_place(const gp_chart *chart, size_t k, int *page, int32_t *x,
                                       int32_t *y);

/**
 * Draws page `page` as an ink map: bare metal in the margin, the markers, the references and
 * the patches (the grid's unused cells bare metal). Errors: GP_ERR_INVALID_ARG, GP_ERR_LIMIT,
 * GP_ERR_NOMEM. Owned: gp_inkmap_destroy.
 */
GP_API gp_status gp_chart_page_inkmap(gp_ctx *ctx, const gp_chart *chart, int page,
                                      gp_inkmap **out);

/**
 * Writes the layout as JSON (docs/calibration.md, "The layout"): the configuration, the levels,
 * and per page its file name (page_files[page], borrowed, may be NULL), size, grid, markers and
 * references, in pixels and millimetres; `separation`, if not NULL, is recorded as the chart's
 * press file settings (the same settings must print the images the gamut is fitted for).
 * Atomic like every output. Errors: GP_ERR_INVALID_ARG, GP_ERR_IO, GP_ERR_NOMEM.
 */
GP_API gp_status gp_chart_layout_write(gp_ctx *ctx, const gp_chart *chart,
                                       const char *const *page_files,
                                       const gp_separate_config *separation, const char *path);

/**
 * Reads a layout JSON written by gp_chart_layout_write back into a chart (the same layout, bit
 * for bit: it is made again from the recorded configuration and checked against the recorded
 * pages). Errors: GP_ERR_IO, GP_ERR_BAD_INPUT (not a chart layout, or one that does not match
 * its configuration, with the reason), GP_ERR_NOMEM. Owned: gp_chart_destroy.
 */
GP_API gp_status gp_chart_layout_read(gp_ctx *ctx, const char *path, gp_chart **out);

#ifdef __cplusplus
}
#endif

#endif
