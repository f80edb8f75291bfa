/* SPDX-License-Identifier: MIT */
/*
 * The HTML report: one self-contained file (images as PNG data URIs, plots as inline SVG, the
 * viewer's data as base64 in a JSON block, the viewer's script from src/report/webgl_viewer.js),
 * which a print shop can send to a client. Nothing in it is fetched: no external script, style,
 * font or image.
 */
#include "core/index_table.h"
#include "webgl_viewer_js.h"
#include "checked.h"
#include "core/atomic.h"
#include "formats/fmt_png.h"
#include "image/color.h"
#include "report/report_html.h"
#include "report/report_svg.h"
#include "report/webgl_tables.h"
#include "image/image.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* Longest side of the thumbnails (the input and the ink map's channels). */
#define THUMB_MAX 480
/* The viewer's longest side by default. */
#define VIEWER_MAX 1024
/* The viewer's gamut textures hold at most 1024 x 4096 samples (WebGL2 guarantees 4096). */
#define VIEWER_MAX_SAMPLES (1024u * 4096u)
/* Quantiles of the HDR luminance whose pixels get appearance curves (Dong 2012, Fig. 5c/f). */
static const double curve_quantiles[] = {0.05, 0.5, 0.95};
static const char *const palette[] = {"#1f77b4", "#d62728", "#2ca02c",
                                      "#9467bd", "#ff7f0e", "#8c564b"};

/* ---- buffers, PNG in memory, base64 ---- */

gp_status
gp__buffer_append(gp_ctx *ctx, gp__buffer *b, const void *data, size_t n)
{
    size_t need;
    if (!gp__size_add(b->size, n, &need))
        return gp__fail(ctx, GP_ERR_LIMIT, NULL, "buffer of %zu + %zu bytes overflows", b->size, n);
    if (need > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < need)
            if (!gp__size_mul(cap, 2, &cap))
                return gp__fail(ctx, GP_ERR_LIMIT, NULL, "buffer of %zu bytes overflows", need);
        uint8_t *p = gp__alloc(ctx, cap);
        if (!p)
            return ctx->last_status;
        if (b->size)
            memcpy(p, b->data, b->size);
        gp__free(ctx, b->data);
        b->data = p;
        b->cap = cap;
    }
    if (n)
        memcpy(b->data + b->size, data, n);
    b->size = need;
    return GP_OK;
}

void
gp__buffer_free(gp_ctx *ctx, gp__buffer *b)
{
    gp__free(ctx, b->data);
    memset(b, 0, sizeof *b);
}

gp_status
gp__png_encode(gp_ctx *ctx, int32_t width, int32_t height, int samples, const uint8_t *pixels,
               gp__buffer *out)
{
    memset(out, 0, sizeof *out);
    /* libpng writes to a FILE; a memory stream keeps the PNG off the disk. Its buffer belongs
     * to the C library, so the bytes are copied into the context's memory at once. */
    char *mem = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&mem, &len);
    if (!fp)
        return gp__fail(ctx, GP_ERR_NOMEM, "report", "cannot open a memory stream for a PNG");
    gp_status st = gp__png_write(ctx, "report", fp, width, height, samples, 8, pixels);
    if (fclose(fp) != 0 && st == GP_OK)
        st = gp__fail(ctx, GP_ERR_NOMEM, "report", "cannot finish a PNG in memory");
    if (st == GP_OK)
        st = gp__buffer_append(ctx, out, mem, len);
    free(mem);
    if (st != GP_OK)
        gp__buffer_free(ctx, out);
    return st;
}

void
gp__base64_write(FILE *fp, const void *data, size_t n)
{
    static const char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const uint8_t *p = data;
    char line[4096];
    size_t used = 0;
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)p[i] << 16;
        if (i + 1 < n)
            v |= (uint32_t)p[i + 1] << 8;
        if (i + 2 < n)
            v |= p[i + 2];
        line[used++] = digits[(v >> 18) & 63];
        line[used++] = digits[(v >> 12) & 63];
        line[used++] = i + 1 < n ? digits[(v >> 6) & 63] : '=';
        line[used++] = i + 2 < n ? digits[v & 63] : '=';
        if (used + 4 > sizeof line) {
            fwrite(line, 1, used, fp);
            used = 0;
        }
    }
    fwrite(line, 1, used, fp);
}

/* ---- images ---- */

/* Writes <img> with the pixels as a PNG data URI. */
static gp_status
write_img(gp_ctx *ctx, FILE *fp, int32_t w, int32_t h, int samples, const uint8_t *px,
          const char *alt, const char *extra)
{
    gp__buffer png;
    gp_status st = gp__png_encode(ctx, w, h, samples, px, &png);
    if (st != GP_OK)
        return st;
    fprintf(fp, "<img width=\"%d\" height=\"%d\" alt=\"", w, h);
    gp__html_text(fp, alt);
    fprintf(fp, "\" %s src=\"data:image/png;base64,", extra ? extra : "");
    gp__base64_write(fp, png.data, png.size);
    fputs("\">", fp);
    gp__buffer_free(ctx, &png);
    return GP_OK;
}

/* A size of at most `max` on the longest side with the same aspect ratio, never enlarged. */
static void
fit(int32_t w, int32_t h, int32_t max, int32_t *ow, int32_t *oh)
{
    if (w <= max && h <= max) {
        *ow = w;
        *oh = h;
        return;
    }
    double s = (double)max / (w > h ? w : h);
    *ow = (int32_t)fmax(1, round(w * s));
    *oh = (int32_t)fmax(1, round(h * s));
}

/* The input, tone-mapped for the eye: Reinhard's global operator at key 0.18 (it keeps the
 * colour ratios and shows the whole range at once, unlike any one exposure). */
static gp_status
write_thumbnail(gp_ctx *ctx, FILE *fp, const gp_image *hdr, double key, const int32_t marks[][2],
                int nmarks)
{
    int32_t tw, th;
    fit(hdr->width, hdr->height, THUMB_MAX, &tw, &th);
    gp_image *small = NULL;
    gp_status st = gp_image_resize(ctx, hdr, tw, th, &small);
    if (st != GP_OK)
        return st;
    uint8_t *px = gp__alloc_array(ctx, (size_t)tw * (size_t)th, 3);
    if (!px) {
        gp_image_destroy(small);
        return ctx->last_status;
    }
    const size_t n = (size_t)tw * (size_t)th;
    for (size_t i = 0; i < n; i++) {
        float *p = small->rgb + i * 3;
        double y = gp_luminance(p) * 0.18 / key;
        double s = y > 0 ? (y / (1 + y)) / y * 0.18 / key : 0;
        for (int c = 0; c < 3; c++)
            p[c] = (float)(p[c] * s);
    }
    gp__encode_srgb(small->rgb, n, 1.0, 8, px);
    gp_image_destroy(small);
    gp__buffer png;
    st = gp__png_encode(ctx, tw, th, 3, px, &png);
    gp__free(ctx, px);
    if (st != GP_OK)
        return st;
    /* An SVG holds the image and circles at the pixels whose curves are plotted. */
    fprintf(fp,
            "<svg class=\"thumb\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 %d %d\" "
            "width=\"%d\" height=\"%d\" role=\"img\" aria-label=\"the input, tone-mapped\">"
            "<image width=\"%d\" height=\"%d\" href=\"data:image/png;base64,",
            tw, th, tw, th, tw, th);
    gp__base64_write(fp, png.data, png.size);
    fputs("\"/>", fp);
    gp__buffer_free(ctx, &png);
    double sx = (double)tw / hdr->width, sy = (double)th / hdr->height;
    for (int i = 0; i < nmarks; i++)
        fprintf(fp,
                "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"7\" fill=\"none\" stroke=\"%s\" "
                "stroke-width=\"2.5\"/><circle cx=\"%.1f\" cy=\"%.1f\" r=\"8.5\" fill=\"none\" "
                "stroke=\"#fff\" stroke-width=\"1\"/>",
                (marks[i][0] + 0.5) * sx, (marks[i][1] + 0.5) * sy, palette[i],
                (marks[i][0] + 0.5) * sx, (marks[i][1] + 0.5) * sy);
    fputs("</svg>", fp);
    return GP_OK;
}

/* The ink map's channels: RGB as it is sent to the press, and the white ink as grey. */
static gp_status
write_ink_channels(gp_ctx *ctx, FILE *fp, const gp_inkmap *inkmap)
{
    const int32_t w = gp_inkmap_width(inkmap), h = gp_inkmap_height(inkmap);
    int32_t tw, th;
    fit(w, h, THUMB_MAX, &tw, &th);
    uint8_t *rgb = gp__alloc_array(ctx, (size_t)tw * (size_t)th, 3);
    uint8_t *white = gp__alloc_array(ctx, (size_t)tw * (size_t)th, 3);
    gp_status st = rgb && white ? GP_OK : ctx->last_status;
    const uint8_t *inks = gp_inkmap_data_const(inkmap);
    for (int32_t y = 0; st == GP_OK && y < th; y++)
        for (int32_t x = 0; x < tw; x++) {
            size_t sx = (size_t)((x + 0.5) * w / tw), sy = (size_t)((y + 0.5) * h / th);
            const uint8_t *c = inks + (sy * (size_t)w + sx) * 4;
            uint8_t *o = rgb + ((size_t)y * (size_t)tw + (size_t)x) * 3;
            uint8_t *q = white + ((size_t)y * (size_t)tw + (size_t)x) * 3;
            o[0] = c[0];
            o[1] = c[1];
            o[2] = c[2];
            q[0] = q[1] = q[2] = c[3];
        }
    if (st == GP_OK) {
        fputs("<figure>", fp);
        st = write_img(ctx, fp, tw, th, 3, rgb, "the ink map's RGB channels", NULL);
        fputs("<figcaption>colour inks (RGB, before the press driver's CMYK)</figcaption>"
              "</figure>\n<figure>",
              fp);
    }
    if (st == GP_OK) {
        st = write_img(ctx, fp, tw, th, 3, white, "the ink map's white ink", NULL);
        fputs("<figcaption>white ink (black: none, white: full)</figcaption></figure>\n", fp);
    }
    gp__free(ctx, rgb);
    gp__free(ctx, white);
    return st;
}

/* ---- plots ---- */

static double
frame_angle(const gp_viewing *viewing, int t)
{
    return gp_viewing_half_angle_deg(viewing, t);
}

static void
plot_exposures(FILE *fp, const gp_report_html_source *src, const double *angles)
{
    const int T = gp_viewing_frames(src->viewing);
    gp__series s[3];
    int n = 0;
    if (src->exposures)
        s[n++] = (gp__series){"optimized", palette[0], 0, 0, T, angles, src->exposures};
    if (src->metrics)
        s[n++] =
            (gp__series){"shown (what each frame looks like)",       palette[2], 0, 0, T, angles,
                         src->metrics->seen.shown_exposure_per_frame};
    if (src->initial_exposures)
        s[n++] = (gp__series){"initial", palette[1], 1, 0, T, angles, src->initial_exposures};
    gp__plot p = {"exposures",
                  "Exposure schedule s(t)",
                  "half angle (degrees)",
                  "exposure (stops)",
                  0,
                  0,
                  0,
                  0,
                  n,
                  s};
    gp__svg_plot(fp, &p);
}

static void
plot_rmse(FILE *fp, const gp_report_html_source *src, const double *angles)
{
    const int T = gp_viewing_frames(src->viewing);
    double flat[2] = {src->metrics->rmse, src->metrics->rmse}, ends[2] = {angles[0], angles[T - 1]};
    gp__series s[2] = {{"per frame", palette[0], 0, 0, T, angles, src->metrics->rmse_per_frame},
                       {"all frames", palette[1], 1, 0, 2, ends, flat}};
    double top = 0;
    for (int t = 0; t < T; t++)
        top = fmax(top, src->metrics->rmse_per_frame[t]);
    gp__plot p = {"rmse",
                  "RMS error per frame (print vs target)",
                  "half angle (degrees)",
                  "rmse (normalized linear units)",
                  0,
                  0,
                  0,
                  top > 0 ? top * 1.1 : 1,
                  2,
                  s};
    gp__svg_plot(fp, &p);
}

/* The headline: SSIM of each frame as seen (docs/seen.md), beside its median. */
static void
plot_seen(FILE *fp, const gp_report_html_source *src, const double *angles)
{
    const int T = gp_viewing_frames(src->viewing);
    const gp_seen *seen = &src->metrics->seen;
    double flat[2] = {seen->median_ssim, seen->median_ssim}, ends[2] = {angles[0], angles[T - 1]};
    gp__series s[2] = {{"per frame", palette[0], 0, 0, T, angles, seen->ssim_per_frame},
                       {"median", palette[1], 1, 0, 2, ends, flat}};
    gp__plot p = {"seen",
                  "SSIM per frame as a viewer sees it (adapted print vs target)",
                  "half angle (degrees)",
                  "SSIM of the display luminance",
                  0,
                  0,
                  0,
                  1,
                  2,
                  s};
    gp__svg_plot(fp, &p);
}

static int
compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The pixels at the luminance quantiles of the HDR image, for the curves and their marks. */
static gp_status
pick_pixels(gp_ctx *ctx, const gp_image *hdr, int32_t pick[][2], int count)
{
    const size_t n = (size_t)hdr->width * (size_t)hdr->height;
    double *y = gp__alloc_array(ctx, n, sizeof(double));
    if (!y)
        return ctx->last_status;
    for (size_t i = 0; i < n; i++)
        y[i] = gp_luminance(hdr->rgb + i * 3);
    double *sorted = gp__alloc_array(ctx, n, sizeof(double));
    if (!sorted) {
        gp__free(ctx, y);
        return ctx->last_status;
    }
    memcpy(sorted, y, n * sizeof(double));
    qsort(sorted, n, sizeof(double), compare_double);
    for (int q = 0; q < count; q++) {
        double want = sorted[(size_t)(curve_quantiles[q] * (double)(n - 1))];
        size_t at = 0;
        for (size_t i = 0; i < n; i++)
            if (y[i] == want) {
                at = i;
                break;
            }
        pick[q][0] = (int32_t)(at % (size_t)hdr->width);
        pick[q][1] = (int32_t)(at / (size_t)hdr->width);
    }
    gp__free(ctx, sorted);
    gp__free(ctx, y);
    return GP_OK;
}

/* The luminance of a pixel's printed ink in every frame (the blend of the table's rows). */
static void
realized_curve(const gp_report_html_source *src, int32_t x, int32_t y, double *out)
{
    const int T = gp_appearance_frames(src->appearance);
    const float *table = gp_appearance_table(src->appearance);
    const uint8_t *c = gp_inkmap_data_const(src->inkmap) +
                       ((size_t)y * (size_t)gp_inkmap_width(src->inkmap) + (size_t)x) * 4;
    float ink[4] = {c[0], c[1], c[2], c[3]};
    gp_blend b;
    gp_gamut_blend(src->gamut, ink, &b);
    for (int t = 0; t < T; t++) {
        float rgb[3] = {0, 0, 0};
        for (int j = 0; j < b.count; j++)
            for (int ch = 0; ch < 3; ch++)
                rgb[ch] += b.weight[j] *
                           table[((size_t)b.index[j] * (size_t)T + (size_t)t) * 3 + (size_t)ch];
        out[t] = gp_luminance(rgb);
    }
}

static void
plot_pixel_curves(FILE *fp, const gp_report_html_source *src, const double *angles,
                  const int32_t pick[][2], int count, double *work)
{
    const int T = gp_viewing_frames(src->viewing);
    gp__series s[6];
    char names[6][64];
    for (int q = 0; q < count; q++) {
        double *target = work + (size_t)(2 * q) * (size_t)T, *real = target + T;
        const float *p =
            src->hdr->rgb + ((size_t)pick[q][1] * (size_t)src->hdr->width + (size_t)pick[q][0]) * 3;
        for (int t = 0; t < T; t++) {
            double k = exp2(src->exposures[t]) / src->key;
            float v[3];
            for (int ch = 0; ch < 3; ch++)
                v[ch] = (float)fmin(1.0, k * p[ch]);
            target[t] = gp_luminance(v);
        }
        realized_curve(src, pick[q][0], pick[q][1], real);
        static const char *const which[3] = {"dark", "middle", "bright"};
        snprintf(names[2 * q], sizeof names[0], "pixel %d (%s)", q + 1, which[q]);
        s[2 * q] = (gp__series){names[2 * q], palette[q], 0, 0, T, angles, real};
        s[2 * q + 1] = (gp__series){NULL, palette[q], 1, 0, T, angles, target};
    }
    gp__plot pl = {"curves",
                   "Appearance of three pixels (solid) and their targets (dashed)",
                   "half angle (degrees)",
                   "luminance (normalized)",
                   0,
                   0,
                   0,
                   1.05,
                   2 * count,
                   s};
    gp__svg_plot(fp, &pl);
}

/* The gamut's red channel (Dong 2012, Fig. 3b): specular albedo against roughness, by white
 * ink; and the red appearance over the sweep of the samples without colour ink. */
static gp_status
plot_gamut(gp_ctx *ctx, FILE *fp, const gp_report_html_source *src, const gp__viewer_tables *vt)
{
    const gp_gamut_levels *lv = gp_gamut_get_levels(src->gamut);
    const gp_ward *w = gp_gamut_samples_const(src->gamut);
    const int nW = lv->count[3];
    int wl[4] = {0, (nW - 1) / 3, 2 * (nW - 1) / 3, nW - 1};
    int groups = nW >= 4 ? 4 : nW;
    if (groups < 4)
        for (int i = 0; i < groups; i++)
            wl[i] = i;
    /* At most ~1000 dots per white level: a stride over the colour levels. */
    int stride = 1;
    while ((size_t)((lv->count[0] + stride - 1) / stride) *
               (size_t)((lv->count[1] + stride - 1) / stride) *
               (size_t)((lv->count[2] + stride - 1) / stride) >
           1000)
        stride++;
    const size_t cap = 1000 + 64;
    double *xs = gp__alloc_array(ctx, (size_t)groups * cap, 2 * sizeof(double));
    const int F = vt->frames;
    double *curves = gp__alloc_array(ctx, (size_t)(groups + 1) * (size_t)F, sizeof(double));
    if (!xs || !curves) {
        gp__free(ctx, xs);
        gp__free(ctx, curves);
        return ctx->last_status;
    }
    gp__series s[4];
    char names[4][48];
    const size_t nG = (size_t)lv->count[1], nB = (size_t)lv->count[2];
    for (int g = 0; g < groups; g++) {
        double *x = xs + (size_t)g * cap * 2, *y = x + cap;
        int n = 0;
        for (int ir = 0; ir < lv->count[0]; ir += stride)
            for (int ig = 0; ig < lv->count[1]; ig += stride)
                for (int ib = 0; ib < lv->count[2] && (size_t)n < cap; ib += stride) {
                    size_t k = (((size_t)ir * nG + (size_t)ig) * nB + (size_t)ib) * (size_t)nW +
                               (size_t)wl[g];
                    x[n] = w[k].alpha[0];
                    y[n] = w[k].rho_s[0];
                    n++;
                }
        snprintf(names[g], sizeof names[0], "white %g", (double)lv->value[3][wl[g]]);
        s[g] = (gp__series){names[g], palette[g], 0, 1, n, x, y};
    }
    gp__plot p = {"gamut",
                  "Gamut, red channel: specular albedo against roughness",
                  "roughness alpha",
                  "specular albedo rho_s",
                  0,
                  0,
                  0,
                  0,
                  groups,
                  s};
    gp__svg_plot(fp, &p);
    /* The curves: no colour ink (every colour channel at its top level), by white ink. */
    double *hx = curves + (size_t)groups * (size_t)F;
    for (int f = 0; f < F; f++)
        hx[f] = vt->half_deg[f];
    for (int g = 0; g < groups; g++) {
        size_t k = ((((size_t)lv->count[0] - 1) * nG + (nG - 1)) * nB + (nB - 1)) * (size_t)nW +
                   (size_t)wl[g];
        for (int f = 0; f < F; f++) {
            float a[3];
            gp__viewer_eval(vt, &w[k], f, a);
            curves[(size_t)g * (size_t)F + (size_t)f] = a[0];
        }
        s[g] = (gp__series){names[g], palette[g], 0, 0, F, hx, curves + (size_t)g * (size_t)F};
    }
    gp__plot q = {"gamut-curves",
                  "Red appearance of the inks without colour, by white ink",
                  "half angle (degrees)",
                  "appearance (normalized)",
                  0,
                  0,
                  0,
                  0,
                  groups,
                  s};
    gp__svg_plot(fp, &q);
    gp__free(ctx, xs);
    gp__free(ctx, curves);
    return GP_OK;
}

/* ---- tables ---- */

static void row(FILE *fp, const char *name, const char *fmt, ...) GP_PRINTF(3, 4);

static void
row(FILE *fp, const char *name, const char *fmt, ...)
{
    char value[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(value, sizeof value, fmt, ap);
    va_end(ap);
    fputs("<tr><th>", fp);
    gp__html_text(fp, name);
    fputs("</th><td>", fp);
    gp__html_text(fp, value);
    fputs("</td></tr>\n", fp);
}

static void
write_gamut_table(FILE *fp, const gp_report_html_source *src)
{
    const gp_gamut_levels *lv = gp_gamut_get_levels(src->gamut);
    const gp_ward *w = gp_gamut_samples_const(src->gamut);
    size_t n = gp_gamut_sample_count(src->gamut);
    double amin = HUGE_VAL, amax = 0, smax = 0, dmax = 0;
    for (size_t k = 0; k < n; k++)
        for (int ch = 0; ch < 3; ch++) {
            amin = fmin(amin, w[k].alpha[ch]);
            amax = fmax(amax, w[k].alpha[ch]);
            smax = fmax(smax, w[k].rho_s[ch]);
            dmax = fmax(dmax, w[k].rho_d[ch]);
        }
    fputs("<table>\n", fp);
    row(fp, "source", "%s", src->gamut_name ? src->gamut_name : "(not named)");
    row(fp, "levels (r, g, b, w)", "%d x %d x %d x %d = %zu samples", lv->count[0], lv->count[1],
        lv->count[2], lv->count[3], n);
    static const char *const names[4] = {"r levels", "g levels", "b levels", "w levels"};
    for (int c = 0; c < 4; c++) {
        char buf[400];
        size_t used = 0;
        for (int i = 0; i < lv->count[c] && used + 16 < sizeof buf; i++)
            used += (size_t)snprintf(buf + used, sizeof buf - used, "%s%g", i ? " " : "",
                                     (double)lv->value[c][i]);
        row(fp, names[c], "%s", buf);
    }
    row(fp, "roughness alpha", "%.4g to %.4g", amin, amax);
    row(fp, "largest rho_s / rho_d", "%.4g / %.4g", smax, dmax);
    fputs("</table>\n", fp);
}

static void
write_viewing_table(FILE *fp, const gp_report_html_source *src)
{
    const gp_viewing_config *c = gp_viewing_get_config(src->viewing);
    const int T = gp_viewing_frames(src->viewing);
    fputs("<table>\n", fp);
    row(fp, "scenario", "%s",
        c->scenario == GP_SCENARIO_LIGHT ? "light: the print is fixed, the light moves"
                                         : "tilt: light and view are fixed, the print turns");
    row(fp, "frames", "%d, half angle %g to %g degrees", T, frame_angle(src->viewing, 0),
        frame_angle(src->viewing, T - 1));
    if (c->scenario == GP_SCENARIO_LIGHT)
        row(fp, "view angle", "%g degrees", c->view_angle_deg);
    else
        row(fp, "light-view separation", "%g degrees", c->separation_deg);
    row(fp, "light colour", "%g, %g, %g", c->light_rgb[0], c->light_rgb[1], c->light_rgb[2]);
    row(fp, "ambient", "%g of the light (1:%g), colour %g, %g, %g", c->ambient_ratio,
        c->ambient_ratio > 0 ? 1 / c->ambient_ratio : 0, c->ambient_rgb[0], c->ambient_rgb[1],
        c->ambient_rgb[2]);
    if (c->probe_path)
        row(fp, "light probe", "%s (turned %g degrees)", c->probe_path, c->probe_rotate_deg);
    row(fp, "normalization", "%s",
        c->normalize == GP_NORMALIZE_GLOBAL
            ? "global: one exposure for every frame (the paper's photographs)"
            : (c->normalize == GP_NORMALIZE_WHITE
                   ? "white: per frame the print's white, brighter inks clip as glare"
                   : "per frame"));
    fputs("</table>\n", fp);
}

static void
write_measures_table(FILE *fp, const gp_report_html_source *src)
{
    const gp_metrics *m = src->metrics;
    const gp_seen *seen = &m->seen;
    fputs("<table>\n", fp);
    row(fp, "frames shown",
        "%d of %d frames show their own exposure (within 0.5 stop); %d "
        "distinct, over %.2f stops",
        seen->frames_shown, m->frames, seen->shown_distinct, seen->shown_span_stops);
    row(fp, "coverage (as seen)", "%.3f of the pixels shown well by some frame", seen->coverage);
    row(fp, "median SSIM (as seen)", "%.3f over %d informative frames of %d", seen->median_ssim,
        seen->informative_frames, m->frames);
    row(fp, "median CIEDE2000 (as seen)", "%.2f", seen->median_de2000);
    row(fp, "distinct exposures asked", "%d of %d frames, %s", seen->distinct_exposures, m->frames,
        seen->monotone ? "strictly monotone" : "not monotone");
    row(fp, "rmse (all pixels, frames, channels)", "%.5f", m->rmse);
    row(fp, "exposure span", "%.2f stops (the image spans %.2f)", m->exposure_span_stops,
        m->image_range_stops);
    row(fp, "inversion rate", "%.4f%% of 4-neighbour pairs", 100 * m->inversion_rate);
    double worst = 0;
    int at = 0;
    for (int t = 0; t < m->frames; t++)
        if (m->rmse_per_frame[t] > worst) {
            worst = m->rmse_per_frame[t];
            at = t;
        }
    row(fp, "worst frame", "%d (half angle %g degrees): rmse %.5f", at,
        frame_angle(src->viewing, at), worst);
    fputs("</table>\n", fp);
}

/* ---- the viewer ---- */

static void
json_floats(FILE *fp, const char *key, const float *v, size_t n)
{
    fprintf(fp, ",\"%s\":\"", key);
    gp__base64_write(fp, v, n * sizeof(float));
    fputc('"', fp);
}

static void
json_doubles(FILE *fp, const char *key, const double *v, size_t n)
{
    fprintf(fp, ",\"%s\":[", key);
    for (size_t i = 0; i < n; i++)
        fprintf(fp, "%s%.9g", i ? "," : "", v[i]);
    fputc(']', fp);
}

/* What the viewer is sent of the ink map: its distinct inks, each pixel's index among them,
 * and the gamut samples their blends use. A print repeats its inks (the bundled photograph's
 * 1024 x 512 print has 588, blending 75 of the 65,536 samples), so this is far smaller than
 * the raw map and the whole gamut. */
typedef struct viewer_inks {
    int32_t width, height, subsample;
    uint32_t *list; /* distinct inks, r | g << 8 | b << 16 | w << 24 (RGBA bytes, LE) */
    size_t distinct;
    uint32_t *index; /* width * height */
    uint32_t *ids;   /* the samples used, ascending */
    size_t used;
} viewer_inks;

static void
viewer_inks_free(gp_ctx *ctx, viewer_inks *v)
{
    void *owned[] = {v->list, v->index, v->ids};
    gp__free_each(ctx, owned, sizeof owned / sizeof owned[0]);
    memset(v, 0, sizeof *v);
}

static gp_status
viewer_inks_make(gp_ctx *ctx, const gp_report_html_source *src, int32_t max, viewer_inks *v)
{
    memset(v, 0, sizeof *v);
    const int32_t w = gp_inkmap_width(src->inkmap), h = gp_inkmap_height(src->inkmap);
    int32_t f = 1;
    while ((w + f - 1) / f > max || (h + f - 1) / f > max)
        f++;
    v->subsample = f;
    v->width = (w + f - 1) / f;
    v->height = (h + f - 1) / f;
    const size_t npx = (size_t)v->width * (size_t)v->height, K = gp_gamut_sample_count(src->gamut);
    v->list = gp__alloc_array(ctx, npx, sizeof(uint32_t));
    v->index = gp__alloc_array(ctx, npx, sizeof(uint32_t));
    uint8_t *used = gp__calloc_array(ctx, K, 1);
    gp__map ids = {0};
    gp_status st = v->list && v->index && used ? gp__map_init(ctx, &ids, npx) : ctx->last_status;
    if (st == GP_OK) {
        const uint8_t *inks = gp_inkmap_data_const(src->inkmap);
        for (size_t i = 0; i < npx && st == GP_OK; i++) {
            size_t x = i % (size_t)v->width, y = i / (size_t)v->width;
            const uint8_t *c = inks + (y * (size_t)f * (size_t)w + x * (size_t)f) * 4;
            uint32_t key =
                (uint32_t)c[0] | (uint32_t)c[1] << 8 | (uint32_t)c[2] << 16 | (uint32_t)c[3] << 24;
            bool fresh;
            const uint32_t *id = gp__map_upsert(ctx, &ids, key, (uint32_t)v->distinct, &fresh);
            if (!id) {
                st = ctx->last_status;
                break;
            }
            if (fresh) {
                v->list[v->distinct++] = key;
                float ink[4] = {c[0], c[1], c[2], c[3]};
                gp_blend b;
                gp_gamut_blend(src->gamut, ink, &b);
                for (int j = 0; j < b.count; j++)
                    used[b.index[j]] = 1;
            }
            v->index[i] = *id;
        }
    }
    if (st == GP_OK) {
        for (size_t k = 0; k < K; k++)
            v->used += used[k];
        v->ids = gp__alloc_array(ctx, v->used, sizeof(uint32_t));
        if (!v->ids)
            st = ctx->last_status;
        for (size_t k = 0, n = 0; st == GP_OK && k < K; k++)
            if (used[k])
                v->ids[n++] = (uint32_t)k;
    }
    gp__map_free(ctx, &ids);
    gp__free(ctx, used);
    if (st != GP_OK)
        viewer_inks_free(ctx, v);
    return st;
}

/* The viewer's data: the ink map as above (nearest-pixel subsampled to at most `max` a side),
 * the gamut's grid, the Ward parameters of the samples used, and webgl_tables.c's tables. */
static gp_status
write_viewer_data(gp_ctx *ctx, FILE *fp, const gp_report_html_source *src,
                  const gp__viewer_tables *vt, int32_t max)
{
    viewer_inks v;
    gp_status st = viewer_inks_make(ctx, src, max, &v);
    if (st != GP_OK)
        return st;
    const size_t npx = (size_t)v.width * (size_t)v.height;
    const bool narrow = v.distinct <= 65536;
    float *params = gp__alloc_array(ctx, v.used, 9 * sizeof(float));
    uint16_t *index16 = narrow ? gp__alloc_array(ctx, npx, sizeof(uint16_t)) : NULL;
    if (!params || (narrow && !index16)) {
        gp__free(ctx, params);
        gp__free(ctx, index16);
        viewer_inks_free(ctx, &v);
        return ctx->last_status;
    }
    const gp_ward *ws = gp_gamut_samples_const(src->gamut);
    for (size_t n = 0; n < v.used; n++)
        for (int ch = 0; ch < 3; ch++) {
            const gp_ward *wk = &ws[v.ids[n]];
            params[n * 9 + (size_t)ch] = wk->rho_d[ch];
            params[n * 9 + 3 + (size_t)ch] = wk->rho_s[ch];
            params[n * 9 + 6 + (size_t)ch] = wk->alpha[ch];
        }
    for (size_t i = 0; narrow && i < npx; i++)
        index16[i] = (uint16_t)v.index[i];
    const gp_viewing_config *c = gp_viewing_get_config(src->viewing);
    const int T = gp_viewing_frames(src->viewing);
    fprintf(fp,
            "<script type=\"application/json\" id=\"gp-viewer-data\">{\"width\":%d,\"height\":%d,"
            "\"subsample\":%d,\"scenario\":\"%s\",\"samples\":%zu,\"frames\":%d,"
            "\"per_frame\":%d,\"alphas\":%d,\"log_a0\":%.17g,"
            "\"log_step\":%.17g,\"levels\":[",
            v.width, v.height, v.subsample, c->scenario == GP_SCENARIO_TILT ? "tilt" : "light",
            gp_gamut_sample_count(src->gamut), vt->frames, vt->per_frame, vt->alphas, vt->log_a0,
            vt->log_step);
    const gp_gamut_levels *lv = gp_gamut_get_levels(src->gamut);
    for (int ch = 0; ch < 4; ch++) {
        fputs(ch ? ",[" : "[", fp);
        for (int i = 0; i < lv->count[ch]; i++)
            fprintf(fp, "%s%.9g", i ? "," : "", (double)lv->value[ch][i]);
        fputc(']', fp);
    }
    fputc(']', fp);
    double angles[GP_MAX_FRAMES];
    for (int t = 0; t < T; t++)
        angles[t] = frame_angle(src->viewing, t);
    json_doubles(fp, "viewing_half_angles", angles, (size_t)T);
    json_doubles(fp, "dense_half_angles", vt->half_deg, (size_t)vt->frames);
    json_doubles(fp, "light_deg", vt->light_deg, (size_t)vt->frames);
    json_doubles(fp, "view_deg", vt->view_deg, (size_t)vt->frames);
    json_floats(fp, "diffuse", vt->diffuse, (size_t)vt->frames * 3);
    json_floats(fp, "spec", vt->spec, (size_t)vt->frames * (size_t)vt->alphas * 3);
    fprintf(fp, ",\"used\":%zu,\"sample_ids\":\"", v.used);
    gp__base64_write(fp, v.ids, v.used * sizeof(uint32_t));
    fputc('"', fp);
    json_floats(fp, "params", params, v.used * 9);
    fprintf(fp, ",\"distinct\":%zu,\"ink_list\":\"", v.distinct);
    gp__base64_write(fp, v.list, v.distinct * sizeof(uint32_t));
    fprintf(fp, "\",\"index_bytes\":%d,\"ink_index\":\"", narrow ? 2 : 4);
    if (narrow)
        gp__base64_write(fp, index16, npx * sizeof(uint16_t));
    else
        gp__base64_write(fp, v.index, npx * sizeof(uint32_t));
    fputs("\"}</script>\n", fp);
    gp__free(ctx, params);
    gp__free(ctx, index16);
    viewer_inks_free(ctx, &v);
    return GP_OK;
}

static void
write_viewer_section(FILE *fp, const gp_report_html_source *src)
{
    const gp_viewing_config *c = gp_viewing_get_config(src->viewing);
    fprintf(fp,
            "<section id=\"gp-viewer\"><h2>The print, live</h2>\n"
            "<p>Drag across the print or move the slider: %s. The viewer evaluates the same "
            "model as <code>glossprint render</code> (WebGL2).</p>\n"
            "<div class=\"viewer\"><canvas id=\"gp-canvas\"></canvas>\n"
            "<svg id=\"gp-diagram\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 120 80\" "
            "width=\"180\" height=\"120\" role=\"img\" aria-label=\"light, view and print\">"
            "<g id=\"gp-diagram-print\"><line x1=\"20\" y1=\"64\" x2=\"100\" y2=\"64\" "
            "stroke=\"#888\" stroke-width=\"4\"/><line x1=\"60\" y1=\"64\" x2=\"60\" y2=\"24\" "
            "stroke=\"#bbb\" stroke-dasharray=\"2 2\"/></g>"
            "<line id=\"gp-diagram-light\" x1=\"60\" y1=\"64\" x2=\"60\" y2=\"16\" "
            "stroke=\"#f5b700\" stroke-width=\"2.5\"/>"
            "<line id=\"gp-diagram-view\" x1=\"60\" y1=\"64\" x2=\"60\" y2=\"16\" "
            "stroke=\"#4aa3ff\" stroke-width=\"2.5\"/>"
            "<text x=\"4\" y=\"76\" class=\"legend\" fill=\"#f5b700\">light</text>"
            "<text x=\"90\" y=\"76\" class=\"legend\" fill=\"#4aa3ff\">view</text></svg></div>\n"
            "<div class=\"controls\"><label>half angle <input id=\"gp-half-angle\" "
            "type=\"range\" min=\"0\" max=\"1000\" value=\"0\"></label>\n"
            "<label>exposure <input id=\"gp-exposure\" type=\"range\" min=\"-4\" max=\"4\" "
            "step=\"0.1\" value=\"0\"></label>\n<button id=\"gp-play\" type=\"button\">Play"
            "</button></div>\n<p id=\"gp-readout\"></p><p id=\"gp-viewer-status\">Starting "
            "the viewer&hellip;</p></section>\n",
            c->scenario == GP_SCENARIO_LIGHT ? "the light moves around the fixed print"
                                             : "the print turns under the fixed light");
}

static const char style[] =
    "body{font:15px/1.45 system-ui,sans-serif;margin:0 auto;max-width:1100px;padding:16px 24px;"
    "color:#222;background:#fafafa}h1{font-size:1.6em;margin:.2em 0}h2{font-size:1.2em;"
    "margin-top:1.6em;border-bottom:1px solid #ddd}table{border-collapse:collapse;margin:.5em 0}"
    "th,td{text-align:left;padding:2px 12px 2px 0;vertical-align:top}th{font-weight:600;"
    "color:#555}figure{display:inline-block;margin:0 16px 8px 0;vertical-align:top}"
    "figcaption{font-size:.85em;color:#555}img,svg.thumb{max-width:100%;height:auto;"
    "image-rendering:auto}.plots{display:flex;flex-wrap:wrap;gap:12px}svg.plot{width:520px;"
    "max-width:100%;background:#fff;border:1px solid #e4e4e4}svg.plot text{font-size:11px;"
    "fill:#333}svg.plot .title{font-size:13px;font-weight:600}svg.plot .grid{stroke:#eee}"
    "svg.plot .frame{fill:none;stroke:#999}.legend{font-size:11px}.viewer{display:flex;"
    "gap:16px;align-items:flex-start;flex-wrap:wrap}#gp-canvas{max-width:100%;"
    "background:#111;touch-action:none;cursor:ew-resize}.controls{display:flex;gap:24px;"
    "align-items:center;margin:.5em 0}.controls input[type=range]{width:260px}"
    "#gp-readout{font-variant-numeric:tabular-nums;color:#444}.gp-viewer-failed canvas"
    "{display:none}pre{background:#fff;border:1px solid #e4e4e4;padding:8px;overflow:auto;"
    "max-height:420px;font-size:12px}.note{color:#666;font-size:.9em}";

/* ---- the page ---- */

static gp_status
check_source(gp_ctx *ctx, const char *path, const gp_report_html_source *s)
{
    if (!s->gamut || !s->viewing || !s->appearance || !s->inkmap)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "report: the gamut, the viewing, the appearance table and the ink map "
                        "are needed");
    if (gp_appearance_samples(s->appearance) != gp_gamut_sample_count(s->gamut) ||
        gp_appearance_frames(s->appearance) != gp_viewing_frames(s->viewing))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "report: the appearance table is not of this gamut and viewing");
    if (s->hdr && (s->hdr->width != gp_inkmap_width(s->inkmap) ||
                   s->hdr->height != gp_inkmap_height(s->inkmap)))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "report: the image is %dx%d but the ink map %dx%d", s->hdr->width,
                        s->hdr->height, gp_inkmap_width(s->inkmap), gp_inkmap_height(s->inkmap));
    if (s->hdr && !(s->key > 0))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "report: the image's key %g is not > 0",
                        s->key);
    if (s->metrics && s->metrics->frames != gp_viewing_frames(s->viewing))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "report: the measures have %d frames, the viewing %d", s->metrics->frames,
                        gp_viewing_frames(s->viewing));
    if (gp_gamut_sample_count(s->gamut) > VIEWER_MAX_SAMPLES)
        return gp__fail(ctx, GP_ERR_LIMIT, path,
                        "report: the gamut's %zu samples exceed the viewer's limit of %u",
                        gp_gamut_sample_count(s->gamut), VIEWER_MAX_SAMPLES);
    if (s->viewer_max < 0 || s->viewer_max > 8192)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "report: viewer_max %d is not in 0..8192",
                        s->viewer_max);
    return GP_OK;
}

static gp_status
write_page(gp_ctx *ctx, FILE *fp, const gp_report_html_source *src, const gp__viewer_tables *vt)
{
    const int T = gp_viewing_frames(src->viewing);
    double angles[GP_MAX_FRAMES];
    for (int t = 0; t < T; t++)
        angles[t] = frame_angle(src->viewing, t);
    const char *title = src->title ? src->title : "glossprint report";
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
          "<meta name=\"generator\" content=\"glossprint " GP_VERSION_STRING "\">\n<title>",
          fp);
    gp__html_text(fp, title);
    fprintf(fp, "</title>\n<style>%s</style>\n</head><body>\n<h1>", style);
    gp__html_text(fp, title);
    fputs("</h1>\n<p class=\"note\">", fp);
    if (src->inkmap_path) {
        fputs("Ink map <code>", fp);
        gp__html_text(fp, src->inkmap_path);
        fputs("</code>", fp);
    }
    fprintf(fp, " &middot; %d &times; %d pixels", gp_inkmap_width(src->inkmap),
            gp_inkmap_height(src->inkmap));
    if (src->hdr_path) {
        fputs(" &middot; image <code>", fp);
        gp__html_text(fp, src->hdr_path);
        fputs("</code>", fp);
    }
    fputs(" &middot; glossprint " GP_VERSION_STRING "</p>\n", fp);
    write_viewer_section(fp, src);

    int32_t pick[3][2];
    const int npick = src->hdr && src->exposures ? 3 : 0;
    gp_status st = npick ? pick_pixels(ctx, src->hdr, pick, npick) : GP_OK;
    if (st != GP_OK)
        return st;
    fputs("<section><h2>Input and ink map</h2>\n", fp);
    if (src->hdr) {
        fputs("<figure>", fp);
        st = write_thumbnail(ctx, fp, src->hdr, src->key, (const int32_t(*)[2])pick, npick);
        if (st != GP_OK)
            return st;
        fputs("<figcaption>the input, tone-mapped (Reinhard); circles: the pixels plotted "
              "below</figcaption></figure>\n",
              fp);
    }
    st = write_ink_channels(ctx, fp, src->inkmap);
    if (st != GP_OK)
        return st;
    fputs("</section>\n<section><h2>Plots</h2><div class=\"plots\">\n", fp);
    if (src->exposures || src->initial_exposures)
        plot_exposures(fp, src, angles);
    if (src->metrics)
        plot_seen(fp, src, angles);
    if (src->metrics)
        plot_rmse(fp, src, angles);
    if (npick) {
        double *work = gp__alloc_array(ctx, (size_t)(2 * npick) * (size_t)T, sizeof(double));
        if (!work)
            return ctx->last_status;
        plot_pixel_curves(fp, src, angles, (const int32_t(*)[2])pick, npick, work);
        gp__free(ctx, work);
    }
    st = plot_gamut(ctx, fp, src, vt);
    if (st != GP_OK)
        return st;
    fputs("</div>\n", fp);
    if (!src->metrics || !src->exposures)
        fputs("<p class=\"note\">Give the HDR image (<code>--hdr</code>) and the print's "
              "exposures (its report JSON) for the error plots and the pixel curves.</p>\n",
              fp);
    fputs("</section>\n<section><h2>Gamut</h2>\n", fp);
    write_gamut_table(fp, src);
    fputs("</section>\n<section><h2>Viewing</h2>\n", fp);
    write_viewing_table(fp, src);
    fputs("</section>\n", fp);
    if (src->metrics) {
        fputs("<section><h2>Measures</h2>\n", fp);
        write_measures_table(fp, src);
        fputs("</section>\n", fp);
    }
    if (src->report_json) {
        fputs("<section><h2>Report JSON</h2><details><summary>the optimization's report, "
              "verbatim</summary><pre>",
              fp);
        gp__html_text(fp, src->report_json);
        fputs("</pre></details></section>\n", fp);
    }
    st = write_viewer_data(ctx, fp, src, vt, src->viewer_max ? src->viewer_max : VIEWER_MAX);
    if (st != GP_OK)
        return st;
    /* The script is ours and holds no "</script" (tests/test_render.c checks). */
    fprintf(fp, "<script>\n%s</script>\n</body></html>\n", webgl_viewer_js);
    return GP_OK;
}

gp_status
gp_report_html_write(gp_ctx *ctx, const char *path, const gp_report_html_source *source)
{
    if (!ctx || !path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_report_html_write: no path")
                   : GP_ERR_INVALID_ARG;
    gp_report_html_source full = GP_REPORT_HTML_INIT;
    if (!source || !gp__options_prefix(&full, source, sizeof full))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "gp_report_html_write: source of size %zu, expected up to %zu",
                        source ? source->size : 0, sizeof full);
    source = &full;
    gp_status st = check_source(ctx, path, source);
    if (st != GP_OK)
        return st;
    gp__viewer_tables vt;
    st = gp__viewer_tables_compute(ctx, source->gamut, source->viewing, source->appearance, &vt);
    if (st != GP_OK)
        return st;
    gp__atomic a;
    st = gp__atomic_begin(ctx, path, &a);
    if (st == GP_OK) {
        st = write_page(ctx, a.fp, source, &vt);
        if (st == GP_OK)
            st = gp__atomic_commit(ctx, &a);
        else
            gp__atomic_abort(ctx, &a);
    }
    gp__viewer_tables_free(ctx, &vt);
    return st;
}
