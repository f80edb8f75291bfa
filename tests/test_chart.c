/* SPDX-License-Identifier: MIT */
/*
 * The calibration chart: every combination placed once, inside its page and clear of the
 * markers and references; the pages' inks; AprilTag's own detector finding every marker where
 * the layout says, on the chart rendered by the virtual press at angles from the mirror's glare
 * to far from it; the layout JSON read back and a tampered one refused; the command.
 */
#include "gptest.h"
#include "internal.h"
#include "septest.h"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A small chart that still takes two pages: 5 levels (625 patches) on a 40 x 30 mm sheet. */
static gp_chart *
small_chart(gp_ctx *ctx)
{
    gp_chart_config c = GP_CHART_INIT;
    c.levels = 5;
    c.patch_px = 8;
    c.dpi = 300;
    c.sheet_w_mm = 48;
    c.sheet_h_mm = 36;
    c.marker_mm = 6;
    gp_chart *chart;
    GPT_OK(gp_chart_create(ctx, &c, &chart));
    return chart;
}

static bool
overlaps(int32_t ax, int32_t ay, int32_t aw, int32_t ah, int32_t bx, int32_t by, int32_t bw,
         int32_t bh)
{
    return ax < bx + bw && bx < ax + aw && ay < by + bh && by < ay + ah;
}

GP_TEST(every_combination_once_clear_of_the_frame)
{
    gp_ctx *ctx = gpt_ctx();
    gp_chart *chart = small_chart(ctx);
    const int pages = gp_chart_pages(chart);
    GPT_CHECK_MSG(pages == 2, "%d pages", pages);
    const size_t n = gp_chart_combinations(chart);
    GPT_CHECK(n == 625);
    const int32_t patch = gp_chart_get_config(chart)->patch_px;
    bool *seen_ink = calloc(n, 1);
    GPT_REQUIRE(seen_ink);
    size_t on_pages = 0;
    bool ids[587] = {false};
    for (int p = 0; p < pages; p++) {
        int32_t w, h;
        gp_chart_page_size(chart, p, &w, &h);
        const gp_chart_grid *g = gp_chart_page_grid(chart, p);
        on_pages += g->count;
        size_t nm, nr;
        const gp_chart_marker *m = gp_chart_page_markers(chart, p, &nm);
        const gp_chart_reference *r = gp_chart_page_references(chart, p, &nr);
        GPT_CHECK(nm >= 4 && nr >= 2);
        size_t whites = 0;
        for (size_t i = 0; i < nr; i++)
            whites += r[i].kind == GP_CHART_WHITE;
        GPT_CHECK(whites >= 1 && whites < nr);
        for (size_t i = 0; i < nm; i++) {
            GPT_CHECK(m[i].id >= 0 && m[i].id < 587 && !ids[m[i].id]);
            ids[m[i].id] = true;
            GPT_CHECK(m[i].x >= 0 && m[i].y >= 0 && m[i].x + 10 * m[i].cell_px <= w &&
                      m[i].y + 10 * m[i].cell_px <= h);
        }
        for (size_t j = 0; j < g->count; j++) {
            const size_t k = g->first + j;
            int page;
            int32_t x, y;
            gp_chart_combination_place(chart, k, &page, &x, &y);
            GPT_CHECK(page == p && x >= 0 && y >= 0 && x + patch <= w && y + patch <= h);
            for (size_t i = 0; i < nm; i++)
                GPT_CHECK(!overlaps(x, y, patch, patch, m[i].x, m[i].y, 10 * m[i].cell_px,
                                    10 * m[i].cell_px));
            for (size_t i = 0; i < nr; i++)
                GPT_CHECK(!overlaps(x, y, patch, patch, r[i].x, r[i].y, r[i].width, r[i].height));
            GPT_CHECK(!seen_ink[k]);
            seen_ink[k] = true;
        }
    }
    GPT_CHECK(on_pages == n);
    /* the inks are the gamut's order: the last index is the white ink's */
    uint8_t ink[4];
    gp_chart_combination_ink(chart, 1, ink);
    GPT_CHECK(ink[0] == 0 && ink[1] == 0 && ink[2] == 0 && ink[3] == 64);
    gp_chart_combination_ink(chart, n - 1, ink);
    GPT_CHECK(ink[0] == 255 && ink[1] == 255 && ink[2] == 255 && ink[3] == 255);
    gp_chart_combination_ink(chart, 5 * 5 * 5 * 2, ink);
    GPT_CHECK(ink[0] == 128 && ink[1] == 0 && ink[2] == 0 && ink[3] == 0);
    free(seen_ink);
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

GP_TEST(page_inks)
{
    gp_ctx *ctx = gpt_ctx();
    gp_chart *chart = small_chart(ctx);
    for (int p = 0; p < gp_chart_pages(chart); p++) {
        gp_inkmap *map;
        GPT_OK(gp_chart_page_inkmap(ctx, chart, p, &map));
        const uint8_t *d = gp_inkmap_data_const(map);
        const int32_t w = gp_inkmap_width(map);
        const gp_chart_grid *g = gp_chart_page_grid(chart, p);
        const int32_t patch = gp_chart_get_config(chart)->patch_px;
        for (size_t j = 0; j < g->count; j++) {
            int page;
            int32_t x, y;
            gp_chart_combination_place(chart, g->first + j, &page, &x, &y);
            uint8_t ink[4];
            gp_chart_combination_ink(chart, g->first + j, ink);
            /* every pixel of the patch */
            for (int32_t v = y; v < y + patch; v++)
                for (int32_t u = x; u < x + patch; u++)
                    GPT_CHECK(memcmp(d + ((size_t)v * (size_t)w + (size_t)u) * 4, ink, 4) == 0);
        }
        size_t nr, nm;
        const gp_chart_reference *r = gp_chart_page_references(chart, p, &nr);
        for (size_t i = 0; i < nr; i++) {
            const uint8_t *px = d + ((size_t)(r[i].y + r[i].height / 2) * (size_t)w +
                                     (size_t)(r[i].x + r[i].width / 2)) *
                                        4;
            GPT_CHECK(px[0] == 255 && px[1] == 255 && px[2] == 255 &&
                      px[3] == (r[i].kind == GP_CHART_WHITE ? 255 : 0));
        }
        /* a marker's quiet zone is white ink, its border black ink on white */
        const gp_chart_marker *m = gp_chart_page_markers(chart, p, &nm);
        const uint8_t *quiet = d + ((size_t)m[0].y * (size_t)w + (size_t)m[0].x) * 4;
        const uint8_t *border =
            d + ((size_t)(m[0].y + m[0].cell_px) * (size_t)w + (size_t)(m[0].x + m[0].cell_px)) * 4;
        GPT_CHECK(quiet[0] == 255 && quiet[3] == 255);
        GPT_CHECK(border[0] == 0 && border[1] == 0 && border[2] == 0 && border[3] == 255);
        /* the margin is bare metal */
        GPT_CHECK(d[0] == 255 && d[3] == 0);
        gp_inkmap_destroy(map);
    }
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

/* Frame t of the page under `viewing` as an 8-bit grey image, exposed so that its brightest
 * pixel is white, as a camera's auto exposure would. */
static image_u8_t *
photograph(gp_ctx *ctx, const gp_gamut *gamut, const gp_appearance *app, const gp_inkmap *map,
           int t)
{
    gp_image *frame;
    GPT_OK(gp_render_frame(ctx, gamut, app, map, t, 1.0, &frame));
    const int32_t w = gp_image_width(frame), h = gp_image_height(frame);
    const float *rgb = gp_image_pixels(frame);
    double top = 0;
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
        top = fmax(top, gp_luminance(rgb + i * 3));
    image_u8_t *im = image_u8_create((unsigned)w, (unsigned)h);
    GPT_REQUIRE(im && top > 0);
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++) {
            double v = gp_luminance(rgb + ((size_t)y * (size_t)w + (size_t)x) * 3) / top;
            im->buf[y * im->stride + x] = (uint8_t)lround(255 * pow(v, 1 / 2.2));
        }
    gp_image_destroy(frame);
    return im;
}

GP_TEST(markers_found_at_every_angle)
{
    gp_ctx *ctx = gpt_ctx();
    gp_chart *chart = small_chart(ctx);
    gp_gamut *gamut;
    GPT_OK(gp_gamut_virtual(ctx, NULL, 4, &gamut));
    gp_viewing_config vc = GP_VIEWING_INIT;
    vc.half_angles_auto = 0;
    vc.half_angles_listed = 1;
    const double angles[5] = {0.5, 2, 5, 15, 40};
    memcpy(vc.half_angles_deg, angles, sizeof angles);
    vc.frames = 5;
    gp_viewing *viewing;
    GPT_OK(gp_viewing_create(ctx, &vc, &viewing));
    gp_appearance *app;
    GPT_OK(gp_appearance_compute(ctx, gamut, viewing, &app));
    apriltag_family_t *family = tag36h11_create();
    apriltag_detector_t *det = apriltag_detector_create();
    GPT_REQUIRE(family && det);
    apriltag_detector_add_family(det, family);
    det->nthreads = 1;
    for (int p = 0; p < gp_chart_pages(chart); p++) {
        gp_inkmap *map;
        GPT_OK(gp_chart_page_inkmap(ctx, chart, p, &map));
        size_t nm;
        const gp_chart_marker *m = gp_chart_page_markers(chart, p, &nm);
        for (int t = 0; t < 5; t++) {
            image_u8_t *im = photograph(ctx, gamut, app, map, t);
            zarray_t *found = apriltag_detector_detect(det, im);
            size_t matched = 0;
            for (int i = 0; i < zarray_size(found); i++) {
                apriltag_detection_t *d;
                zarray_get(found, i, &d);
                for (size_t k = 0; k < nm; k++) {
                    if (m[k].id != d->id)
                        continue;
                    double worst = 0;
                    for (int c = 0; c < 4; c++)
                        worst = fmax(worst, hypot(d->p[c][0] - m[k].corners[c][0],
                                                  d->p[c][1] - m[k].corners[c][1]));
                    GPT_CHECK_MSG(worst < 1.0, "page %d, %g deg: marker %d's corners %.2f px off",
                                  p, angles[t], d->id, worst);
                    matched++;
                }
            }
            GPT_CHECK_MSG(matched == nm, "page %d at %g degrees: %zu of %zu markers found", p,
                          angles[t], matched, nm);
            apriltag_detections_destroy(found);
            image_u8_destroy(im);
        }
        gp_inkmap_destroy(map);
    }
    apriltag_detector_destroy(det);
    tag36h11_destroy(family);
    gp_appearance_destroy(app);
    gp_viewing_destroy(viewing);
    gp_gamut_destroy(gamut);
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

GP_TEST(layout_round_trip_and_tampering)
{
    gp_ctx *ctx = gpt_ctx();
    gp_chart *chart = small_chart(ctx);
    const char *files[2] = {"c.tif", "c-p2.tif"};
    const char *path = gpt_tmp("c-layout.json");
    gp_separate_config sep = GP_SEPARATE_INIT;
    GPT_OK(gp_chart_layout_write(ctx, chart, files, &sep, path));
    gp_chart *back;
    GPT_OK(gp_chart_layout_read(ctx, path, &back));
    GPT_CHECK(gp_chart_pages(back) == gp_chart_pages(chart));
    GPT_CHECK(gp_chart_combinations(back) == gp_chart_combinations(chart));
    for (size_t k = 0; k < gp_chart_combinations(chart); k += 7) {
        int pa, pb;
        int32_t xa, ya, xb, yb;
        gp_chart_combination_place(chart, k, &pa, &xa, &ya);
        gp_chart_combination_place(back, k, &pb, &xb, &yb);
        GPT_CHECK(pa == pb && xa == xb && ya == yb);
    }
    gp_chart_destroy(back);
    /* a layout edited by hand: one marker moved */
    size_t size;
    char *text;
    GPT_OK(gp_file_read(ctx, path, 1 << 24, &text, &size));
    char *at = strstr(text, "\"x_px\": ");
    at = at ? strstr(at + 1, "\"id\": 1, \"x_px\": ") : NULL;
    GPT_REQUIRE(at);
    at += strlen("\"id\": 1, \"x_px\": ");
    *at = *at == '9' ? '8' : (char)(*at + 1);
    const char *edited = gpt_tmp("edited.json");
    gpt_write_file(edited, text, size);
    gp_file_free(ctx, text);
    GPT_CHECK(gp_chart_layout_read(ctx, edited, &back) == GP_ERR_BAD_INPUT && !back);
    GPT_CHECK_MSG(strstr(gpt_last_message(), "edited.json") &&
                      strstr(gpt_last_message(), "does not match"),
                  "%s", gpt_last_message());
    /* a print's report is not a layout */
    const char *report = gpt_tmp("report.json");
    gpt_write_file(report, "{\"exposures\": [0]}", 18);
    GPT_CHECK(gp_chart_layout_read(ctx, report, &back) == GP_ERR_BAD_INPUT);
    GPT_CHECK(strstr(gpt_last_message(), "not a chart layout") != NULL);
    gpt_write_file(report, "{\"exposures\"", 12);
    GPT_CHECK(gp_chart_layout_read(ctx, report, &back) == GP_ERR_BAD_INPUT);
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

GP_TEST(bad_configurations)
{
    gp_ctx *ctx = gpt_ctx();
    gp_chart *chart = NULL;
    gp_chart_config c = GP_CHART_INIT;
    c.levels = 1;
    GPT_CHECK(gp_chart_create(ctx, &c, &chart) == GP_ERR_INVALID_ARG && !chart);
    GPT_CHECK(strstr(gpt_last_message(), "levels 1") != NULL);
    c = (gp_chart_config)GP_CHART_INIT;
    c.sheet_w_mm = 20;
    c.sheet_h_mm = 20;
    c.marker_mm = 10;
    GPT_CHECK(gp_chart_create(ctx, &c, &chart) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gpt_last_message(), "cannot hold") != NULL);
    /* more pages than tag36h11 has ids for */
    c = (gp_chart_config)GP_CHART_INIT;
    c.sheet_w_mm = 36;
    c.sheet_h_mm = 36;
    c.marker_mm = 4;
    GPT_CHECK(gp_chart_create(ctx, &c, &chart) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gpt_last_message(), "ids of tag36h11") != NULL);
    /* an older caller's shorter struct gets the defaults after what it knows */
    gp_chart_config old = GP_CHART_INIT;
    old.size = offsetof(gp_chart_config, dpi);
    old.levels = 3;
    old.dpi = -1; /* beyond the caller's size: not read */
    GPT_OK(gp_chart_create(ctx, &old, &chart));
    GPT_CHECK(gp_chart_get_config(chart)->dpi == 700 && gp_chart_levels(chart) == 3);
    gp_chart_destroy(chart);
    gpt_ctx_destroy(ctx);
}

GP_TEST(command)
{
    char args[2048], out[512];
    snprintf(out, sizeof out, "%s", gpt_tmp("chart.tif"));
    snprintf(args, sizeof args,
             "chart -o %s --levels 5 --patch-px 8 --dpi 300 --sheet 48x36 --marker-mm 6 "
             "--separate %s",
             out, gpt_tmp("chart.pdf"));
    GPT_CHECK_MSG(gpt_cli(args) == 0, "%s", gpt_cli_stderr());
    GPT_CHECK(strstr(gpt_cli_stderr(), "625 combinations") && strstr(gpt_cli_stderr(), "2 pages"));
    GPT_CHECK(gpt_file_exists(gpt_tmp("chart-p2.tif")) && gpt_file_exists(gpt_tmp("chart-p2.pdf")));
    GPT_CHECK(gpt_file_exists(gpt_tmp("chart-layout.json")));
    /* the layout reads back; it records the press file's settings */
    gp_ctx *ctx = gpt_ctx();
    gp_chart *chart;
    GPT_OK(gp_chart_layout_read(ctx, gpt_tmp("chart-layout.json"), &chart));
    GPT_CHECK(gp_chart_pages(chart) == 2);
    size_t size;
    char *text;
    GPT_OK(gp_file_read(ctx, gpt_tmp("chart-layout.json"), 1 << 24, &text, &size));
    GPT_CHECK(strstr(text, "\"separation\"") && strstr(text, "\"intent\": 1"));
    gp_file_free(ctx, text);
    /* the page written is the library's page */
    gp_inkmap *written, *made;
    GPT_OK(gp_inkmap_read(ctx, gpt_tmp("chart-p2.tif"), &written));
    GPT_OK(gp_chart_page_inkmap(ctx, chart, 1, &made));
    GPT_CHECK(memcmp(gp_inkmap_data_const(written), gp_inkmap_data_const(made),
                     (size_t)gp_inkmap_width(made) * (size_t)gp_inkmap_height(made) * 4) == 0);
    gp_inkmap_destroy(written);
    gp_inkmap_destroy(made);
    gp_chart_destroy(chart);
    /* qpdf, the oracle of every press file here, finds the chart's PDF sound */
    snprintf(args, sizeof args, "qpdf --check %s >/dev/null 2>&1", gpt_tmp("chart.pdf"));
    GPT_CHECK(system(args) == 0);
    /* and Ghostscript's plates: the White plate is the chart's white ink, pixel for pixel */
    snprintf(args, sizeof args,
             "gs -q -dNOPAUSE -dBATCH -dSAFER -sDEVICE=tiffsep -r300 -dNOINTERPOLATE "
             "-sOutputFile='%s%%d.tif' '%s' >/dev/null 2>&1",
             gpt_tmp("plate"), gpt_tmp("chart.pdf"));
    GPT_CHECK(system(args) == 0);
    sep_tiff plate;
    sep_tiff_read(gpt_tmp("plate1(White).tif"), &plate);
    gp_inkmap *page;
    GPT_OK(gp_inkmap_read(ctx, out, &page));
    const int32_t w = gp_inkmap_width(page), h = gp_inkmap_height(page);
    GPT_REQUIRE(plate.width == (uint32_t)w && plate.height == (uint32_t)h && plate.spp == 1 &&
                plate.bits == 8);
    long differing = 0;
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
        differing += plate.px[i] != 255 - gp_inkmap_data_const(page)[i * 4 + 3];
    GPT_CHECK_MSG(differing == 0, "%ld pixels of the White plate differ", differing);
    sep_tiff_free(&plate);
    gp_inkmap_destroy(page);
    gpt_ctx_destroy(ctx);
    /* usage errors: exit 1, one line naming the option */
    GPT_CHECK(gpt_cli("chart -o x.tif --levels 17") == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "--levels") != NULL);
    GPT_CHECK(gpt_cli("chart -o x.tif --sheet 10x10") == 1);
    GPT_CHECK(gpt_cli("chart --levels 4") == 1);
    snprintf(args, sizeof args, "chart -o %s --layout %s", out, out);
    GPT_CHECK(gpt_cli(args) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "would overwrite") != NULL);
}

GP_TEST_MAIN(GPT_CASE(every_combination_once_clear_of_the_frame), GPT_CASE(page_inks),
             GPT_CASE(markers_found_at_every_angle), GPT_CASE(layout_round_trip_and_tampering),
             GPT_CASE(bad_configurations), GPT_CASE(command))
