/* SPDX-License-Identifier: MIT */
/*
 * The chart's layout JSON (docs/calibration.md, "The layout"): written with the chart, read back
 * by the fit. The layout is a function of its configuration, so reading makes the chart again
 * from the recorded configuration and checks every recorded page against it: a layout edited
 * by hand or written by another version is refused rather than trusted.
 */
#include "calibration/chart_internal.h"
#include "core/atomic.h"
#include "core/json_file.h"
#include "core/json_string.h"

#include <json-c/json.h>
#include <math.h>
#include <string.h>

#define LAYOUT_FORMAT "glossprint chart layout"
/* 2: the markers' slots are 12 cells, a 2-cell white surround (version 1's were 10). */
#define LAYOUT_VERSION 2

static const char *
kind_name(gp_chart_reference_kind kind)
{
    return kind == GP_CHART_WHITE ? "white" : "metal";
}

static void
write_separation(FILE *fp, const gp_separate_config *s)
{
    fprintf(fp, ",\n  \"separation\": {\"press_profile\": ");
    gp__json_string(fp, s->press_profile ? s->press_profile : GP_SEPARATE_DEFAULT_PRESS_PROFILE);
    fprintf(fp, ", \"ink_profile\": ");
    if (s->ink_profile)
        gp__json_string(fp, s->ink_profile);
    else
        fprintf(fp, "\"sRGB (built in)\"");
    fprintf(fp, ", \"intent\": %d, \"black_point_compensation\": %s, \"tac_percent\": %.17g",
            s->intent, s->black_point_compensation ? "true" : "false", s->tac_percent);
    fprintf(fp, ", \"bits\": %d, \"dpi\": %.17g, \"white_name\": ", s->bits, s->dpi);
    gp__json_string(fp, s->white_name ? s->white_name : "White");
    fprintf(fp, "}");
}

static void
write_page(FILE *fp, const gp_chart *chart, int p, const char *file)
{
    const double mm = 25.4 / chart->config.dpi;
    int32_t w, h;
    gp_chart_page_size(chart, p, &w, &h);
    const gp_chart_grid *g = gp_chart_page_grid(chart, p);
    fprintf(fp, "    {\"page\": %d, \"file\": ", p);
    if (file)
        gp__json_string(fp, file);
    else
        fprintf(fp, "null");
    fprintf(fp, ", \"width_px\": %d, \"height_px\": %d,\n", (int)w, (int)h);
    fprintf(fp,
            "     \"grid\": {\"x_px\": %d, \"y_px\": %d, \"x_mm\": %.6f, \"y_mm\": %.6f, "
            "\"columns\": %d, \"rows\": %d, \"first\": %zu, \"count\": %zu},\n",
            (int)g->x, (int)g->y, g->x * mm, g->y * mm, (int)g->columns, (int)g->rows, g->first,
            g->count);
    size_t nm, nr;
    const gp_chart_marker *m = gp_chart_page_markers(chart, p, &nm);
    const gp_chart_reference *r = gp_chart_page_references(chart, p, &nr);
    fprintf(fp, "     \"markers\": [");
    for (size_t i = 0; i < nm; i++) {
        fprintf(
            fp,
            "%s\n      {\"id\": %d, \"x_px\": %d, \"y_px\": %d, \"cell_px\": %d, \"corners_px\": [",
            i ? "," : "", m[i].id, (int)m[i].x, (int)m[i].y, (int)m[i].cell_px);
        for (int c = 0; c < 4; c++)
            fprintf(fp, "%s[%.17g, %.17g]", c ? ", " : "", m[i].corners[c][0], m[i].corners[c][1]);
        fprintf(fp, "]}");
    }
    fprintf(fp, "],\n     \"references\": [");
    for (size_t i = 0; i < nr; i++)
        fprintf(fp,
                "%s\n      {\"kind\": \"%s\", \"x_px\": %d, \"y_px\": %d, \"width_px\": %d, "
                "\"height_px\": %d}",
                i ? "," : "", kind_name(r[i].kind), (int)r[i].x, (int)r[i].y, (int)r[i].width,
                (int)r[i].height);
    fprintf(fp, "]}");
}

gp_status
gp_chart_layout_write(gp_ctx *ctx, const gp_chart *chart, const char *const *page_files,
                      const gp_separate_config *separation, const char *path)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!chart || !path)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_chart_layout_write: bad arguments");
    gp__atomic a;
    gp_status st = gp__atomic_begin(ctx, path, &a);
    if (st != GP_OK)
        return st;
    FILE *fp = a.fp;
    const gp_chart_config *c = &chart->config;
    fprintf(fp, "{\n  \"format\": \"%s\", \"version\": %d,\n", LAYOUT_FORMAT, LAYOUT_VERSION);
    fprintf(fp,
            "  \"config\": {\"levels\": %d, \"patch_px\": %d, \"dpi\": %.17g, \"sheet_mm\": "
            "[%.17g, %.17g], \"margin_mm\": %.17g, \"marker_mm\": %.17g},\n",
            c->levels, c->patch_px, c->dpi, c->sheet_w_mm, c->sheet_h_mm, c->margin_mm,
            c->marker_mm);
    fprintf(fp, "  \"level_values\": [");
    for (int i = 0; i < c->levels; i++)
        fprintf(fp, "%s%d", i ? ", " : "", gp_chart_level_value(chart, i));
    fprintf(fp, "],\n  \"combinations\": %zu,\n", chart->combinations);
    fprintf(fp, "  \"combination_order\": \"k = ((ir * levels + ig) * levels + ib) * levels + "
                "iw\",\n");
    fprintf(fp, "  \"marker_family\": \"tag36h11\", \"patch_px\": %d, \"mm_per_px\": %.17g,\n",
            c->patch_px, 25.4 / c->dpi);
    fprintf(fp, "  \"inks\": {\"marker\": [0, 0, 0, 255], \"white\": [255, 255, 255, 255], "
                "\"metal\": [255, 255, 255, 0]}");
    if (separation)
        write_separation(fp, separation);
    fprintf(fp, ",\n  \"pages\": [\n");
    for (int p = 0; p < chart->pages; p++) {
        write_page(fp, chart, p, page_files ? page_files[p] : NULL);
        fprintf(fp, "%s\n", p + 1 < chart->pages ? "," : "");
    }
    fprintf(fp, "  ]\n}\n");
    return gp__atomic_commit(ctx, &a);
}

/* ---- reading ---- */

static bool
number_at(json_object *o, const char *key, double *out)
{
    json_object *v;
    if (!json_object_object_get_ex(o, key, &v) ||
        !(json_object_is_type(v, json_type_double) || json_object_is_type(v, json_type_int)))
        return false;
    *out = json_object_get_double(v);
    return isfinite(*out);
}

static bool
int_at(json_object *o, const char *key, int64_t *out)
{
    json_object *v;
    if (!json_object_object_get_ex(o, key, &v) || !json_object_is_type(v, json_type_int))
        return false;
    *out = json_object_get_int64(v);
    return true;
}

/* The configuration recorded in the layout; false where a field is missing or not a number. */
static bool
read_config(json_object *root, gp_chart_config *c)
{
    json_object *cfg, *sheet;
    int64_t levels, patch;
    double w, h;
    if (!json_object_object_get_ex(root, "config", &cfg) || !int_at(cfg, "levels", &levels) ||
        !int_at(cfg, "patch_px", &patch) || !number_at(cfg, "dpi", &c->dpi) ||
        !number_at(cfg, "margin_mm", &c->margin_mm) ||
        !number_at(cfg, "marker_mm", &c->marker_mm) ||
        !json_object_object_get_ex(cfg, "sheet_mm", &sheet) ||
        !json_object_is_type(sheet, json_type_array) || json_object_array_length(sheet) != 2)
        return false;
    json_object *sw = json_object_array_get_idx(sheet, 0),
                *sh = json_object_array_get_idx(sheet, 1);
    if (json_object_is_type(sw, json_type_string) || json_object_is_type(sh, json_type_string))
        return false;
    w = json_object_get_double(sw);
    h = json_object_get_double(sh);
    if (levels < 2 || levels > GP_CHART_MAX_LEVELS || patch < 1 || patch > 4096)
        return false;
    c->levels = (int)levels;
    c->patch_px = (int)patch;
    c->sheet_w_mm = w;
    c->sheet_h_mm = h;
    return true;
}

/* Whether the recorded page p agrees with the chart made from the configuration. */
static bool
page_matches(json_object *page, const gp_chart *chart, int p)
{
    int64_t w, h, x, y, columns, first, count;
    json_object *grid, *markers;
    int32_t pw, ph;
    gp_chart_page_size(chart, p, &pw, &ph);
    const gp_chart_grid *g = gp_chart_page_grid(chart, p);
    if (!int_at(page, "width_px", &w) || !int_at(page, "height_px", &h) || w != pw || h != ph ||
        !json_object_object_get_ex(page, "grid", &grid) || !int_at(grid, "x_px", &x) ||
        !int_at(grid, "y_px", &y) || !int_at(grid, "columns", &columns) ||
        !int_at(grid, "first", &first) || !int_at(grid, "count", &count) || x != g->x ||
        y != g->y || columns != g->columns || first != (int64_t)g->first ||
        count != (int64_t)g->count)
        return false;
    size_t nm;
    const gp_chart_marker *m = gp_chart_page_markers(chart, p, &nm);
    if (!json_object_object_get_ex(page, "markers", &markers) ||
        !json_object_is_type(markers, json_type_array) || json_object_array_length(markers) != nm)
        return false;
    for (size_t i = 0; i < nm; i++) {
        json_object *mk = json_object_array_get_idx(markers, i);
        int64_t id, mx, my;
        if (!int_at(mk, "id", &id) || !int_at(mk, "x_px", &mx) || !int_at(mk, "y_px", &my) ||
            id != m[i].id || mx != m[i].x || my != m[i].y)
            return false;
    }
    return true;
}

gp_status
gp_chart_layout_read(gp_ctx *ctx, const char *path, gp_chart **out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!path || !out)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_chart_layout_read: bad arguments");
    *out = NULL;
    json_object *root;
    gp_status st = gp__json_read_file(ctx, path, "a chart layout", false, &root);
    if (st != GP_OK)
        return st;
    json_object *format, *pages;
    int64_t version;
    gp_chart_config cfg = GP_CHART_INIT;
    if (!json_object_object_get_ex(root, "format", &format) ||
        strcmp(json_object_get_string(format), LAYOUT_FORMAT) != 0 ||
        !int_at(root, "version", &version)) {
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "not a chart layout (no \"format\": \"%s\")",
                      LAYOUT_FORMAT);
    } else if (version != LAYOUT_VERSION) {
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                      "chart layout version %lld, this build reads %d%s", (long long)version,
                      LAYOUT_VERSION,
                      version == 1 ? " (version 1 charts put a one-cell quiet zone around each "
                                     "marker: make and print the chart again)"
                                   : "");
    } else if (!read_config(root, &cfg)) {
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                      "the chart layout's \"config\" is missing a field or has a wrong one");
    }
    gp_chart *chart = NULL;
    if (st == GP_OK) {
        st = gp_chart_create(ctx, &cfg, &chart);
        if (st != GP_OK) {
            char why[GP_MESSAGE_MAX];
            snprintf(why, sizeof why, "%s", gp_ctx_last_error(ctx));
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "the chart layout's \"config\": %s", why);
        }
    }
    if (st == GP_OK) {
        if (!json_object_object_get_ex(root, "pages", &pages) ||
            !json_object_is_type(pages, json_type_array) ||
            json_object_array_length(pages) != (size_t)chart->pages) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                          "the chart layout should have %d pages for its configuration",
                          chart->pages);
        } else {
            for (int p = 0; p < chart->pages && st == GP_OK; p++)
                if (!page_matches(json_object_array_get_idx(pages, (size_t)p), chart, p))
                    st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                                  "page %d of the chart layout does not match its configuration",
                                  p + 1);
        }
    }
    /* The separation the chart was printed through, kept for the fit's report. */
    json_object *sep;
    if (st == GP_OK && json_object_object_get_ex(root, "separation", &sep) &&
        json_object_is_type(sep, json_type_object) &&
        !(chart->separation =
              gp__strdup(ctx, json_object_to_json_string_ext(sep, JSON_C_TO_STRING_PLAIN))))
        st = gp__fail(ctx, GP_ERR_NOMEM, path, "no memory for the chart layout's separation");
    json_object_put(root);
    if (st != GP_OK) {
        gp_chart_destroy(chart);
        return st;
    }
    *out = chart;
    return GP_OK;
}

const char *
gp__chart_separation(const gp_chart *chart)
{
    return chart ? chart->separation : NULL;
}
