/* SPDX-License-Identifier: MIT */
/*
 * The reports: the report JSON beside an ink map (docs/report.md), written by gp_report_write
 * and read back by gp_report_read, and the self-contained HTML report with its WebGL viewer.
 * Included by glossprint.h; do not include on its own.
 */
#ifndef GLOSSPRINT_REPORT_H
#define GLOSSPRINT_REPORT_H

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------- */
/* The report JSON                                                                           */
/* ---------------------------------------------------------------------------------------- */

/** What the report says about where the solution came from. Initialize with
 * GP_REPORT_SOURCE_INIT. Every pointer is borrowed for the call. */
typedef struct gp_report_source {
    size_t size;               /**< sizeof(gp_report_source) */
    const char *input_path;    /**< the HDR image's path */
    const gp_image *image;     /**< the image optimized (after any resize); NULL: the
                                    solution's own size (a print in rows) */
    const char *gamut_path;    /**< the gamut's CSV; NULL: the virtual press */
    const gp_gamut *gamut;     /**< the gamut */
    const gp_viewing *viewing; /**< the viewing */
    const char *inkmap_path;   /**< the ink map written or scored; may be NULL */
    double read_s;             /**< seconds spent reading inputs (reported under timing_s) */
    double appearance_s;       /**< seconds spent on the gamut and the appearance table */
    const char *inkmap_sha256; /**< the ink map's SHA-256 (gp_file_sha256); NULL: none */
} gp_report_source;

#define GP_REPORT_SOURCE_INIT                                                                      \
    {                                                                                              \
        .size = sizeof(gp_report_source)                                                           \
    }

/** The versioned form of GP_REPORT_SOURCE_INIT, for a language without C's initializers or a
 * program that wants the library's defaults: sets the first `size` bytes of *x to the defaults and
 * its size to `size`. Pass sizeof *x, the layout the program was built with. GP_ERR_INVALID_ARG for
 * NULL or a size that covers no field or exceeds this library's. */
GP_API gp_status gp_report_source_init(gp_report_source *x, size_t size);

/**
 * Writes the report JSON, atomically ("-": standard output). Its top level has exactly the keys
 * input (path, width, height, key, image_range_stops), gamut, viewing, method, iterations
 * (objective, rmse, exposures each), exposures, metrics (rmse, rmse_per_frame,
 * exposure_span_stops, inversion_rate) and timing_s (per stage and total), and after input the
 * key inkmap (path, sha256) when the source names the ink map or its digest. Numbers are written
 * with 17 significant digits, so they read back exactly; no NaN is ever written.
 * Errors: GP_ERR_INVALID_ARG, GP_ERR_IO, GP_ERR_NOMEM.
 */
GP_API gp_status gp_report_write(gp_ctx *ctx, const char *path, const gp_report_source *source,
                                 const gp_solution *solution);

/**
 * Reads exposures from a JSON file: a report's top-level "exposures" array, or a bare array of
 * numbers. Up to `max` values go into `exposures`; *count gets the number found.
 * Errors: GP_ERR_IO, GP_ERR_BAD_INPUT (not JSON, no such array, a non-finite or non-number
 * value, more than max values; the message names the file and what was wrong).
 */
GP_API gp_status gp_report_read_exposures(gp_ctx *ctx, const char *path, double *exposures, int max,
                                          int *count);

/**
 * What a report JSON says about the print it describes, as gp_report_read reads it back.
 * Initialize with GP_REPORT_INFO_INIT; free what it holds with gp_report_info_clear.
 */
typedef struct gp_report_info {
    size_t size;                /**< sizeof(gp_report_info), set by GP_REPORT_INFO_INIT */
    gp_viewing_config *viewing; /**< where "viewing" goes (NULL: nowhere), over GP_VIEWING_INIT:
                                     a field the report lacks keeps its default. Borrowed; the
                                     fields its own size covers are written, and its probe_path
                                     is probe_path. Held by pointer so that each struct grows on
                                     its own. */
    char *probe_path;           /**< the viewing's light probe, found as below; NULL: none */
    char *gamut_path;           /**< "gamut.path", found as below; NULL: the virtual press */
    int gamut_levels;           /**< "gamut.levels" of the virtual press (four equal counts);
                                     16 if the report gives none */
    char *input_path;           /**< "input.path", found as below; NULL if the report has none */
    gp_init_rule init;          /**< "method.init": GP_INIT_MINMAX (also when absent),
                                     GP_INIT_PERCENTILE or GP_INIT_SWEEP */
    double percentile;          /**< "method.percentile"; 1 if absent */
    int exposure_count;         /**< how many "exposures"; 0 if the report has none */
    double exposures[GP_MAX_FRAMES]; /**< the print's exposures in stops */
    char *inkmap_path; /**< "inkmap.path", found as below; NULL if the report has none */
    char inkmap_sha256[GP_SHA256_HEX_SIZE]; /**< "inkmap.sha256" (64 lowercase hexadecimal
                                                 digits); "" if the report has none */
} gp_report_info;

#define GP_REPORT_INFO_INIT                                                                        \
    {                                                                                              \
        .size = sizeof(gp_report_info), .gamut_levels = 16, .init = GP_INIT_MINMAX,                \
        .percentile = 1.0                                                                          \
    }

/** The versioned form of GP_REPORT_INFO_INIT, for a language without C's initializers or a program
 * that wants the library's defaults: sets the first `size` bytes of *x to the defaults
 * and its size to `size`. Pass sizeof *x, the layout the program was built with.
 * GP_ERR_INVALID_ARG for NULL or a size that covers no field or exceeds this library's. */
GP_API gp_status gp_report_info_init(gp_report_info *x, size_t size);

/**
 * Reads a report JSON (gp_report_write's; "-": standard input): its viewing, gamut, input,
 * method and exposures. A value that is present must be right: a wrong type, a number out of
 * range or an unknown word fails with GP_ERR_BAD_INPUT and a message "path: key: reason"; only
 * a missing value keeps its default. A path the report names is taken as written if it exists
 * from here, else beside the report (print writes paths as given on its command line, relative
 * to the folder it ran in), else as written. `info` is filled only on success (the fields its
 * size covers). Errors: GP_ERR_INVALID_ARG, GP_ERR_IO, GP_ERR_LIMIT, GP_ERR_BAD_INPUT (not a
 * JSON object, text after it, a bad value), GP_ERR_NOMEM. Owned: gp_report_info_clear.
 */
GP_API gp_status gp_report_read(gp_ctx *ctx, const char *path, gp_report_info *info);
/** Frees the paths `info` holds and sets them to NULL. NULL is a no-op. */
GP_API void gp_report_info_clear(gp_ctx *ctx, gp_report_info *info);

/* ---------------------------------------------------------------------------------------- */
/* The HTML report                                                                           */
/* ---------------------------------------------------------------------------------------- */

/**
 * What goes into the report. Initialize with GP_REPORT_HTML_INIT; every pointer is borrowed for
 * the call and only `gamut`, `viewing`, `appearance` and `inkmap` are required.
 */
typedef struct gp_report_html_source {
    size_t size;                     /**< sizeof(gp_report_html_source) */
    const char *title;               /**< NULL: "glossprint report" */
    const char *inkmap_path;         /**< shown; may be NULL */
    const gp_inkmap *inkmap;         /**< the ink map */
    const char *gamut_name;          /**< e.g. the CSV's path or "virtual press, 16 levels" */
    const gp_gamut *gamut;           /**< the gamut the ink map was made for */
    const gp_viewing *viewing;       /**< the print's viewing */
    const gp_appearance *appearance; /**< of `gamut` under `viewing` */
    const char *hdr_path;            /**< shown; may be NULL */
    const gp_image *hdr;             /**< the HDR image at the ink map's size; NULL: no
                                          thumbnail, targets, errors or pixel curves */
    double key;                      /**< the HDR image's key (needed with `hdr`) */
    const double *exposures;         /**< the print's exposures, T values; NULL: none */
    const double *initial_exposures; /**< the initial schedule, T values; NULL: none */
    const gp_metrics *metrics;       /**< the measures (gp_metrics_compute); NULL: none */
    const char *report_json;         /**< the report JSON's text, shown verbatim; NULL: none */
    int32_t viewer_max;              /**< the viewer's longest side in pixels (nearest-pixel
                                          subsampling above it); 0: 1024 */
} gp_report_html_source;

#define GP_REPORT_HTML_INIT                                                                        \
    {                                                                                              \
        .size = sizeof(gp_report_html_source)                                                      \
    }

/** The versioned form of GP_REPORT_HTML_INIT, for a language without C's initializers or a program
 * that wants the library's defaults: sets the first `size` bytes of *x to the defaults
 * and its size to `size`. Pass sizeof *x, the layout the program was built with.
 * GP_ERR_INVALID_ARG for NULL or a size that covers no field or exceeds this library's. */
GP_API gp_status gp_report_html_source_init(gp_report_html_source *x, size_t size);

/**
 * Writes one self-contained HTML file (everything embedded, nothing fetched): the input as a
 * tone-mapped thumbnail, the ink map's channels (RGB and white) as PNG data URIs, the gamut,
 * the viewing and the measures; inline SVG plots of the exposure schedule (initial and
 * optimized), the rmse per frame, the appearance curves of a few pixels against their targets
 * (Dong 2012, Fig. 5c/f) and the gamut (Fig. 3b); and a WebGL2 viewer that renders the print
 * from the ink map and the gamut as the user drags the light or tilts the print. The viewer's
 * shader evaluates the same model as gp_render_frame: per gamut sample
 * rho_d D(h) + rho_s S(alpha, h) with D and S tabulated by gp_appearance_of_ward over a dense
 * sweep of half angles h (S over log alpha), then the 16-sample multilinear blend of the ink
 * (docs/report.md states the agreement). Written atomically.
 * Errors: GP_ERR_INVALID_ARG (missing or mismatched inputs), GP_ERR_IO, GP_ERR_LIMIT,
 * GP_ERR_NOMEM.
 */
GP_API gp_status gp_report_html_write(gp_ctx *ctx, const char *path,
                                      const gp_report_html_source *source);

#ifdef __cplusplus
}
#endif

#endif /* GLOSSPRINT_REPORT_H */
