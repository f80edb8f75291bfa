/* SPDX-License-Identifier: MIT */
/*
 * The simulated print: an ink map seen under a viewing (the blend of the appearance table's
 * rows per pixel), target exposures, the side-by-side composition with its false-colour
 * difference and scale bar, contact sheets, and the small bitmap font that labels them.
 */
#include "internal.h"
#include "image/image.h"

#include <math.h>
#include <string.h>

/* Rendered values are normalized appearances in [0, 1]; a gain above this is surely a bug. */
#define GAIN_MAX 1e6
/* gp_render_auto_exposure's histogram: log2 of the largest channel, 1/32 stop per bin. */
#define AUTO_BINS_PER_STOP 32
#define AUTO_LOG2_MIN (-40)
#define AUTO_LOG2_MAX 8
#define AUTO_BINS ((AUTO_LOG2_MAX - AUTO_LOG2_MIN) * AUTO_BINS_PER_STOP)
/* The compositions' ground and text, linear. */
#define GROUND 0.03f
#define INK_TEXT 0.85f
/* Entries of the false-colour table of gp_render_compose. */
#define FALSE_COLOUR_STEPS 1024

/* ---- arguments ---- */

static gp_status
check_render_args(gp_ctx *ctx, const char *fn, const gp_gamut *gamut,
                  const gp_appearance *appearance, const void *inks)
{
    if (!gamut || !appearance || !inks)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "%s: gamut, appearance and ink map needed",
                        fn);
    if (gp_appearance_samples(appearance) != gp_gamut_sample_count(gamut))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "%s: the appearance table has %zu samples but the gamut %zu (a table of "
                        "another gamut)",
                        fn, gp_appearance_samples(appearance), gp_gamut_sample_count(gamut));
    if (gp_appearance_frames(appearance) < 1 || gp_appearance_frames(appearance) > GP_MAX_FRAMES)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "%s: %d frames, expected 1..%d", fn,
                        gp_appearance_frames(appearance), GP_MAX_FRAMES);
    return GP_OK;
}

static bool
gain_ok(double g)
{
    return isfinite(g) && g >= 0 && g <= GAIN_MAX;
}

/* The frame number and the gain of gp_render_frame and gp_render_frame_rows. */
static gp_status
check_frame(gp_ctx *ctx, const char *fn, const gp_appearance *appearance, int t, double gain)
{
    int frames = gp_appearance_frames(appearance);
    if (t < 0 || t >= frames)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "%s: frame %d is outside the viewing's 0..%d", fn, t, frames - 1);
    if (!gain_ok(gain))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "%s: gain %g is not in [0, %g]", fn, gain,
                        GAIN_MAX);
    return GP_OK;
}

/* ---- rendering ---- */

/*
 * Renders frames [0, T) of w x h inks (a whole map or a strip of one) into out[t] (those with
 * out[t] != NULL) with gains[t]. Each pixel's blend is found once and reused for every frame
 * and for runs of equal inks.
 */
static void
render_into(const gp_gamut *gamut, const gp_appearance *appearance, const uint8_t *inks, int32_t w,
            int32_t h, const double *gains, float *const *out, int threads)
{
    const int frames = gp_appearance_frames(appearance);
    const float *table = gp_appearance_table(appearance);
    const size_t row_stride = (size_t)frames * 3;
    /* Only the frames asked for are blended: one frame costs 3 sums per sample, not 3 T. */
    int t_lo = frames, t_hi = -1;
    for (int t = 0; t < frames; t++)
        if (out[t]) {
            t_lo = t < t_lo ? t : t_lo;
            t_hi = t;
        }
    if (t_hi < 0)
        return;
    const size_t i_lo = (size_t)t_lo * 3, i_hi = (size_t)(t_hi + 1) * 3;
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads)
    for (int32_t y = 0; y < h; y++) {
        gp_blend blend;
        uint32_t last = 0;
        bool have_last = false;
        double acc[GP_MAX_FRAMES * 3];
        for (int32_t x = 0; x < w; x++) {
            size_t p = (size_t)y * (size_t)w + (size_t)x;
            const uint8_t *c = inks + p * 4;
            uint32_t key =
                (uint32_t)c[0] | (uint32_t)c[1] << 8 | (uint32_t)c[2] << 16 | (uint32_t)c[3] << 24;
            if (!have_last || key != last) {
                float ink[4] = {c[0], c[1], c[2], c[3]};
                gp_gamut_blend(gamut, ink, &blend);
                /* A(c)[t][ch] = sum_j w_j A[k_j][t][ch]: linear in the BRDF (docs/design.md). */
                memset(acc + i_lo, 0, (i_hi - i_lo) * sizeof acc[0]);
                for (int j = 0; j < blend.count; j++) {
                    const float *row = table + (size_t)blend.index[j] * row_stride;
                    double wj = blend.weight[j];
                    for (size_t i = i_lo; i < i_hi; i++)
                        acc[i] += wj * row[i];
                }
                last = key;
                have_last = true;
            }
            for (int t = t_lo; t <= t_hi; t++) {
                if (!out[t])
                    continue;
                double g = gains ? gains[t] : 1.0;
                /* the display clips at 1 (glare), before any exposure of the render */
                for (int ch = 0; ch < 3; ch++) {
                    double v = acc[(size_t)t * 3 + (size_t)ch];
                    out[t][p * 3 + (size_t)ch] = (float)(g * (v < 1 ? v : 1));
                }
            }
        }
    }
}

/* ---- the bitmap font: 3 x 5 glyphs for numbers, drawn at any integer scale ---- */

static const char font_chars[] = "0123456789.-";
/* Five rows of three bits (MSB left) per glyph, in font_chars' order. */
static const uint8_t font_rows[][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7},
                                       {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7},
                                       {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7},
                                       {7, 5, 7, 1, 7}, {0, 0, 0, 0, 2}, {0, 0, 7, 0, 0}};

/* The width in pixels of `text` at `scale` (glyphs 3 wide with 1 between). */
static int32_t
text_width(const char *text, int32_t scale)
{
    size_t n = strlen(text);
    return n ? (int32_t)(n * 4 - 1) * scale : 0;
}

static void
fill_rect(gp_image *img, int32_t x0, int32_t y0, int32_t w, int32_t h, const float rgb[3])
{
    for (int32_t y = y0 < 0 ? 0 : y0; y < y0 + h && y < img->height; y++)
        for (int32_t x = x0 < 0 ? 0 : x0; x < x0 + w && x < img->width; x++)
            memcpy(img->rgb + ((size_t)y * (size_t)img->width + (size_t)x) * 3, rgb,
                   3 * sizeof(float));
}

/* Draws `text` with its top-left corner at (x, y); unknown characters are left blank. */
static void
draw_text(gp_image *img, int32_t x, int32_t y, int32_t scale, const char *text, const float rgb[3])
{
    for (const char *s = text; *s; s++, x += 4 * scale) {
        const char *at = strchr(font_chars, *s);
        if (!at || !*s)
            continue;
        const uint8_t *rows = font_rows[at - font_chars];
        for (int r = 0; r < 5; r++)
            for (int col = 0; col < 3; col++)
                if (rows[r] & (4 >> col))
                    fill_rect(img, x + col * scale, y + r * scale, scale, scale, rgb);
    }
}

/* Prints a scale value with as few digits as it needs: 0.25, 0.1, 1. */
static void
format_value(char *buf, size_t n, double v)
{
    snprintf(buf, n, "%.3g", v);
}

static void
paste(gp_image *dst, const gp_image *src, int32_t x0, int32_t y0, double scale)
{
    float s = (float)scale;
    for (int32_t y = 0; y < src->height; y++) {
        float *d = dst->rgb + ((size_t)(y0 + y) * (size_t)dst->width + (size_t)x0) * 3;
        const float *p = src->rgb + (size_t)y * (size_t)src->width * 3;
        for (size_t i = 0; i < (size_t)src->width * 3; i++)
            d[i] = p[i] * s;
    }
}

static gp_status
new_ground(gp_ctx *ctx, int64_t w, int64_t h, gp_image **out)
{
    gp_status st = gp__image_new(ctx, NULL, w, h, out);
    if (st != GP_OK)
        return st;
    size_t n = (size_t)w * (size_t)h * 3;
    for (size_t i = 0; i < n; i++)
        (*out)->rgb[i] = GROUND;
    return GP_OK;
}

/* ---- the public functions, in header order ---- */

gp_status
gp_render_frame(gp_ctx *ctx, const gp_gamut *gamut, const gp_appearance *appearance,
                const gp_inkmap *inkmap, int t, double gain, gp_image **out)
{
    if (!ctx || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_render_frame: out is NULL")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    gp_status st = check_render_args(ctx, "gp_render_frame", gamut, appearance, inkmap);
    if (st == GP_OK)
        st = check_frame(ctx, "gp_render_frame", appearance, t, gain);
    if (st != GP_OK)
        return st;
    gp_image *img;
    st = gp__image_new(ctx, NULL, gp_inkmap_width(inkmap), gp_inkmap_height(inkmap), &img);
    if (st != GP_OK)
        return st;
    float *planes[GP_MAX_FRAMES] = {NULL};
    double gains[GP_MAX_FRAMES] = {0};
    planes[t] = img->rgb;
    gains[t] = gain;
    render_into(gamut, appearance, gp_inkmap_data_const(inkmap), img->width, img->height, gains,
                planes, gp__threads(ctx));
    *out = img;
    return GP_OK;
}

gp_status
gp_render_frame_rows(gp_ctx *ctx, const gp_gamut *gamut, const gp_appearance *appearance,
                     int32_t width, int32_t rows, const uint8_t *inks, int t, double gain,
                     float *rgb)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    gp_status st = check_render_args(ctx, "gp_render_frame_rows", gamut, appearance, inks);
    if (st == GP_OK)
        st = check_frame(ctx, "gp_render_frame_rows", appearance, t, gain);
    if (st != GP_OK)
        return st;
    if (width <= 0 || rows <= 0 || !rgb)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_render_frame_rows: %d x %d pixels into %s", (int)width, (int)rows,
                        rgb ? "a buffer" : "no buffer");
    float *planes[GP_MAX_FRAMES] = {NULL};
    double gains[GP_MAX_FRAMES] = {0};
    planes[t] = rgb;
    gains[t] = gain;
    render_into(gamut, appearance, inks, width, rows, gains, planes, gp__threads(ctx));
    return GP_OK;
}

gp_status
gp_render_frames(gp_ctx *ctx, const gp_gamut *gamut, const gp_appearance *appearance,
                 const gp_inkmap *inkmap, const double *gains, gp_image **frames)
{
    if (!ctx || !frames)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_render_frames: frames is NULL")
                   : GP_ERR_INVALID_ARG;
    gp_status st = check_render_args(ctx, "gp_render_frames", gamut, appearance, inkmap);
    if (st != GP_OK)
        return st;
    int count = gp_appearance_frames(appearance);
    for (int t = 0; t < count; t++)
        frames[t] = NULL;
    for (int t = 0; gains && t < count; t++)
        if (!gain_ok(gains[t]))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                            "gp_render_frames: gain %g of frame %d is not in [0, %g]", gains[t], t,
                            GAIN_MAX);
    float *planes[GP_MAX_FRAMES] = {NULL};
    for (int t = 0; t < count; t++) {
        st =
            gp__image_new(ctx, NULL, gp_inkmap_width(inkmap), gp_inkmap_height(inkmap), &frames[t]);
        if (st != GP_OK) {
            for (int i = 0; i < t; i++) {
                gp_image_destroy(frames[i]);
                frames[i] = NULL;
            }
            return st;
        }
        planes[t] = frames[t]->rgb;
    }
    render_into(gamut, appearance, gp_inkmap_data_const(inkmap), gp_inkmap_width(inkmap),
                gp_inkmap_height(inkmap), gains, planes, gp__threads(ctx));
    return GP_OK;
}

double
gp_render_gain(const gp_appearance *appearance, int t, const gp_appearance *reference,
               gp_normalize normalize)
{
    if (normalize != GP_NORMALIZE_GLOBAL)
        return 1.0;
    double ref = gp_appearance_normalizer(reference, 0);
    return ref > 0 ? gp_appearance_normalizer(appearance, t) / ref : 1.0;
}

gp_status
gp_render_target(gp_ctx *ctx, const gp_image *hdr, double key, double stops, gp_image **out)
{
    if (!ctx || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_render_target: out is NULL")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    if (!hdr || !(key > 0) || !isfinite(key) || !isfinite(stops) || fabs(stops) > 200)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_render_target: needs an image, a key > 0 (got %g) and finite stops "
                        "(got %g)",
                        key, stops);
    gp_image *img;
    gp_status st = gp__image_new(ctx, NULL, hdr->width, hdr->height, &img);
    if (st != GP_OK)
        return st;
    /* Dong 2012, Eq. 3: I_s = min(2^s I_h / key, 1). */
    const double scale = exp2(stops) / key;
    const size_t n = (size_t)hdr->width * (size_t)hdr->height * 3;
    for (size_t i = 0; i < n; i++) {
        double v = scale * hdr->rgb[i];
        img->rgb[i] = (float)(v < 1 ? v : 1);
    }
    *out = img;
    return GP_OK;
}

double
gp_render_auto_exposure(const gp_image *image)
{
    if (!image || image->width <= 0 || image->height <= 0)
        return 0;
    uint64_t hist[AUTO_BINS];
    memset(hist, 0, sizeof hist);
    const size_t n = (size_t)image->width * (size_t)image->height;
    uint64_t lit = 0;
    for (size_t i = 0; i < n; i++) {
        const float *p = image->rgb + i * 3;
        float m = fmaxf(p[0], fmaxf(p[1], p[2]));
        if (!(m > 0))
            continue;
        double b = (log2(m) - AUTO_LOG2_MIN) * AUTO_BINS_PER_STOP;
        int bin = b < 0 ? 0 : (b >= AUTO_BINS ? AUTO_BINS - 1 : (int)b);
        hist[bin]++;
        lit++;
    }
    if (lit == 0)
        return 0;
    /* The 99.5th percentile over all pixels: black pixels count below every bin. */
    uint64_t rank = (uint64_t)ceil(0.995 * (double)n), seen = n - lit;
    int bin = 0;
    for (; bin < AUTO_BINS - 1 && seen + hist[bin] < rank; bin++)
        seen += hist[bin];
    double level = AUTO_LOG2_MIN + (bin + 1.0) / AUTO_BINS_PER_STOP;
    double stops = -level;
    return stops < -20 ? -20 : (stops > 20 ? 20 : stops);
}

gp_status
gp_render_compose(gp_ctx *ctx, const gp_image *target, const gp_image *print,
                  const gp_compose_options *options, gp_image **out)
{
    if (!ctx || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_render_compose: out is NULL")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    gp_compose_options o = GP_COMPOSE_INIT;
    if (options) {
        if (!gp__options_prefix(&o, options, sizeof o))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                            "gp_render_compose: options of size %zu, expected up to %zu",
                            options->size, sizeof o);
    }
    if (!target || !print || target->width != print->width || target->height != print->height)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_render_compose: the target (%dx%d) and the print (%dx%d) must have "
                        "one size",
                        target ? target->width : 0, target ? target->height : 0,
                        print ? print->width : 0, print ? print->height : 0);
    if (!(o.diff_max > 0) || !isfinite(o.diff_max) || !isfinite(o.print_stops) ||
        fabs(o.print_stops) > 100)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_render_compose: diff_max %g must be > 0 and print_stops %g finite",
                        o.diff_max, o.print_stops);
    const int32_t w = target->width, h = target->height;
    /* Gaps, bar and labels grow with the panel so they stay legible on large prints. */
    const int32_t gap = w / 64 > 2 ? w / 64 : 2;
    const int32_t scale = h / 120 > 1 ? h / 120 : 1;
    const int32_t bar = h / 24 > 4 ? h / 24 : 4;
    const int64_t width = (int64_t)gap + 3 * ((int64_t)w + gap);
    const int64_t height = (int64_t)gap + h + gap + bar + gap + 5 * scale + gap;
    gp_image *img;
    gp_status st = new_ground(ctx, width, height, &img);
    if (st != GP_OK)
        return st;
    paste(img, target, gap, gap, 1.0);
    paste(img, print, gap + (w + gap), gap, exp2(o.print_stops));
    const int32_t dx = gap + 2 * (w + gap);
    /* The scale tabulated once: three powf per pixel would cost more than the rest. */
    float lut[FALSE_COLOUR_STEPS + 1][3];
    for (int i = 0; i <= FALSE_COLOUR_STEPS; i++)
        gp_render_false_colour((double)i / FALSE_COLOUR_STEPS, lut[i]);
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++) {
            size_t p = ((size_t)y * (size_t)w + (size_t)x) * 3;
            double e = 0;
            for (int ch = 0; ch < 3; ch++) {
                double d = (double)print->rgb[p + (size_t)ch] - target->rgb[p + (size_t)ch];
                e += d * d;
            }
            float *q = img->rgb + ((size_t)(gap + y) * (size_t)width + (size_t)(dx + x)) * 3;
            double u = sqrt(e / 3) / o.diff_max * FALSE_COLOUR_STEPS;
            u = u < 0 ? 0 : (u > FALSE_COLOUR_STEPS ? FALSE_COLOUR_STEPS : u);
            int i = (int)u < FALSE_COLOUR_STEPS ? (int)u : FALSE_COLOUR_STEPS - 1;
            float f = (float)(u - i);
            for (int ch = 0; ch < 3; ch++)
                q[ch] = lut[i][ch] * (1 - f) + lut[i + 1][ch] * f;
        }
    /* The scale bar under the difference: 0 at the left, diff_max at the right. */
    const int32_t by = gap + h + gap;
    for (int32_t x = 0; x < w; x++) {
        float rgb[3];
        gp_render_false_colour(w > 1 ? (double)x / (w - 1) : 0, rgb);
        fill_rect(img, dx + x, by, 1, bar, rgb);
    }
    const float text[3] = {INK_TEXT, INK_TEXT, INK_TEXT};
    char label[32];
    draw_text(img, dx, by + bar + gap, scale, "0", text);
    format_value(label, sizeof label, o.diff_max);
    draw_text(img, dx + w - text_width(label, scale), by + bar + gap, scale, label, text);
    *out = img;
    return GP_OK;
}

void
gp_render_false_colour(double x, float rgb[3])
{
    /* matplotlib's viridis at 0, 0.1, ..., 1 (sRGB), interpolated in sRGB. */
    static const uint8_t stops[11][3] = {{0x44, 0x01, 0x54}, {0x48, 0x24, 0x75}, {0x41, 0x44, 0x87},
                                         {0x35, 0x5f, 0x8d}, {0x2a, 0x78, 0x8e}, {0x21, 0x91, 0x8c},
                                         {0x22, 0xa8, 0x84}, {0x44, 0xbf, 0x70}, {0x7a, 0xd1, 0x51},
                                         {0xbd, 0xdf, 0x26}, {0xfd, 0xe7, 0x25}};
    if (!(x > 0))
        x = 0;
    if (x > 1)
        x = 1;
    double f = x * 10;
    int i = (int)f;
    if (i > 9)
        i = 9;
    double u = f - i;
    for (int c = 0; c < 3; c++) {
        double s = ((1 - u) * stops[i][c] + u * stops[i + 1][c]) / 255.0;
        rgb[c] = gp_srgb_decode((float)s);
    }
}

gp_status
gp_render_contact_sheet(gp_ctx *ctx, const gp_image *const *frames, int count, const double *labels,
                        const double *stops, int columns, int32_t tile_width, gp_image **out)
{
    if (!ctx || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_render_contact_sheet: out is NULL")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    if (!frames || count < 1 || count > 65536 || columns < 0 || tile_width < 0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_render_contact_sheet: needs 1..65536 frames (got %d), columns >= 0 "
                        "and tile_width >= 0",
                        count);
    for (int i = 0; i < count; i++)
        if (!frames[i] || frames[i]->width != frames[0]->width ||
            frames[i]->height != frames[0]->height)
            return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                            "gp_render_contact_sheet: frame %d is missing or of another size", i);
    const int32_t fw = frames[0]->width, fh = frames[0]->height;
    int32_t tw = tile_width ? tile_width : 192;
    if (tw > fw)
        tw = fw;
    int32_t th = (int32_t)llround((double)fh * tw / fw);
    if (th < 1)
        th = 1;
    int cols = columns ? columns : (int)ceil(sqrt((double)count));
    if (cols > count)
        cols = count;
    const int rows = (count + cols - 1) / cols;
    const int32_t gap = tw / 24 > 2 ? tw / 24 : 2;
    const int32_t scale = tw / 96 > 1 ? tw / 96 : 1;
    const int32_t label_h = labels ? 5 * scale + gap : 0;
    const int64_t width = (int64_t)gap + (int64_t)cols * (tw + gap);
    const int64_t height = (int64_t)gap + (int64_t)rows * (th + label_h + gap);
    gp_image *sheet;
    gp_status st = new_ground(ctx, width, height, &sheet);
    if (st != GP_OK)
        return st;
    const float text[3] = {INK_TEXT, INK_TEXT, INK_TEXT};
    for (int i = 0; i < count; i++) {
        gp_image *tile = NULL;
        const gp_image *src = frames[i];
        if (tw != fw || th != fh) {
            st = gp_image_resize(ctx, frames[i], tw, th, &tile);
            if (st != GP_OK) {
                gp_image_destroy(sheet);
                return st;
            }
            src = tile;
        }
        int32_t x0 = gap + (i % cols) * (tw + gap), y0 = gap + (i / cols) * (th + label_h + gap);
        paste(sheet, src, x0, y0, stops ? exp2(stops[i]) : 1.0);
        gp_image_destroy(tile);
        if (labels) {
            char label[32];
            snprintf(label, sizeof label, "%.1f", labels[i]);
            draw_text(sheet, x0, y0 + th + gap / 2, scale, label, text);
        }
    }
    *out = sheet;
    return GP_OK;
}
