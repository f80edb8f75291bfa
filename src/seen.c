/* SPDX-License-Identifier: MIT */
/*
 * The measures of a print as a viewer sees it (docs/seen.md): frame by frame, the simulated
 * print after the viewer adapts to it (one gain per frame, the least-squares one, capped so that
 * adapting never clips more than 1% of the print), against the frame's target (Dong 2012,
 * Eq. 3), both as displayed (sRGB encoding of the clamped linear values): SSIM of the display
 * luminance, mean CIEDE2000, which frames show anything, how many distinct exposures the
 * schedule has, and the share of the image that some frame shows well.
 */
#include "optimize_internal.h"
#include "perceptual.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A frame is informative when at least this share of its target's pixels has a display
 * luminance strictly between DARK and LIGHT. */
#define INFORMATIVE_SHARE 0.05
#define INFORMATIVE_DARK 0.04
#define INFORMATIVE_LIGHT 0.96
/* A pixel is shown well where its target's display luminance is in [WELL_LO, WELL_HI] and the
 * local SSIM at least WELL_SSIM. */
#define WELL_LO 0.1
#define WELL_HI 0.9
#define WELL_SSIM 0.8
/* Consecutive exposures this far apart (stops) count as distinct. */
#define DISTINCT_STOPS 0.25
/* The most pixels a frame whose CIEDE2000 is averaged (a regular lattice beyond). */
#define DE_SAMPLES 32768.0
/* Adapting may push at most this share of the print's pixels past display white. */
#define CLIP_SHARE 0.01

typedef struct ink_luma {
    float y;
    uint32_t count;
} ink_luma;

static int
by_luma(const void *a, const void *b)
{
    float x = ((const ink_luma *)a)->y, y = ((const ink_luma *)b)->y;
    return (x > y) - (x < y);
}

static int
by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double
median(double *v, int n)
{
    if (n == 0)
        return 0;
    qsort(v, (size_t)n, sizeof *v, by_value);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The luminance below which all but CLIP_SHARE of the pixels lie, over the inks' luminances
 * (sorted in place) weighted by their pixel counts. */
static double
clip_luminance(ink_luma *l, size_t inks, size_t pixels)
{
    qsort(l, inks, sizeof *l, by_luma);
    double need = (1.0 - CLIP_SHARE) * (double)pixels, seen = 0;
    for (size_t i = 0; i < inks; i++) {
        seen += l[i].count;
        if (seen >= need)
            return l[i].y;
    }
    return inks ? l[inks - 1].y : 0;
}

/* The sRGB encoding above its linear toe, tabulated on the float's exponent and top 7 mantissa
 * bits and interpolated linearly in the rest (within an octave a float is linear in its
 * mantissa): a relative error below 2e-6, against a powf per pixel and frame otherwise. */
#define ENCODE_LOW_BITS 16
#define ENCODE_FIRST (0x3B000000u >> ENCODE_LOW_BITS) /* 2^-9, below the toe's 0.0031308 */
#define ENCODE_LAST (0x3F800000u >> ENCODE_LOW_BITS)  /* 1 */
#define ENCODE_SIZE (ENCODE_LAST - ENCODE_FIRST + 2)

typedef struct encode_table {
    float v[ENCODE_SIZE];
} encode_table;

static uint32_t
float_bits(float x)
{
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

static void
encode_table_init(encode_table *tab)
{
    for (uint32_t i = 0; i < ENCODE_SIZE; i++) {
        uint32_t b = (ENCODE_FIRST + i) << ENCODE_LOW_BITS;
        float x;
        memcpy(&x, &b, sizeof x);
        tab->v[i] = gp_srgb_encode(x < 1 ? x : 1);
    }
}

static inline float
encode(const encode_table *tab, float x)
{
    if (!(x > 0.0031308f))
        return x > 0 ? 12.92f * x : 0;
    if (x >= 1)
        return 1;
    uint32_t b = float_bits(x), i = (b >> ENCODE_LOW_BITS) - ENCODE_FIRST;
    float f = (float)(b & ((1u << ENCODE_LOW_BITS) - 1)) * (1.0f / (1u << ENCODE_LOW_BITS));
    return tab->v[i] + f * (tab->v[i + 1] - tab->v[i]);
}

static inline float
display_luminance(const encode_table *tab, const float rgb[3])
{
    float c[3];
    for (int i = 0; i < 3; i++)
        c[i] = rgb[i] < 0 ? 0 : (rgb[i] > 1 ? 1 : rgb[i]);
    /* Rec. 709 luminance, as gp_luminance */
    return encode(tab, 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]);
}

void
gp__seen_schedule(const double *s, int frames, gp_seen *out)
{
    int distinct = 1, up = 0, down = 0;
    for (int t = 0; t + 1 < frames; t++) {
        double d = s[t + 1] - s[t];
        distinct += fabs(d) >= DISTINCT_STOPS;
        up += d > 0;
        down += d < 0;
    }
    out->distinct_exposures = distinct;
    out->monotone = frames < 2 || up == frames - 1 || down == frames - 1;
}

gp_status
gp__seen_compute(gp_ctx *ctx, const gp_image *image, double key, const double *exposures,
                 const uint32_t *pix, const float *real, size_t inks, int frames, gp_seen *out)
{
    memset(out, 0, sizeof *out);
    const int32_t width = image->width, height = image->height;
    const size_t n = (size_t)width * (size_t)height;
    const int dims = 3 * frames, threads = gp__threads(ctx);
    /* CIEDE2000 is costly (two arc tangents, three sines, an exponential per pixel): its mean
     * is taken over every stride-th row and column, at most DE_SAMPLES pixels a frame. */
    int32_t stride = 1;
    while (((double)width / stride) * ((double)height / stride) > DE_SAMPLES)
        stride++;
    float *yt = gp__alloc_array(ctx, n, sizeof(float));
    float *yp = gp__alloc_array(ctx, n, sizeof(float));
    float *map = gp__alloc_array(ctx, n, sizeof(float));
    uint8_t *well = gp__calloc_array(ctx, n, 1);
    ink_luma *luma = gp__alloc_array(ctx, inks, sizeof *luma);
    uint32_t *count = gp__calloc_array(ctx, inks, sizeof *count);
    double *ink_lab = gp__alloc_array(ctx, inks, 3 * sizeof(double));
    float *ink_shown = gp__alloc_array(ctx, inks, sizeof(float));
    encode_table tab;
    encode_table_init(&tab);
    gp__ssim_scratch ssim = {0, 0, NULL, NULL};
    gp_status st = gp__ssim_scratch_create(ctx, width, height, &ssim);
    if (st == GP_OK && (!yt || !yp || !map || !well || !luma || !count || !ink_lab || !ink_shown))
        st = ctx->last_status;
    for (size_t i = 0; st == GP_OK && i < n; i++)
        count[pix[i]]++;
    double ssim_inf[GP__MAX_FRAMES], de_inf[GP__MAX_FRAMES];
    int informative = 0;
    const float *rgb = image->rgb;
    const int64_t np = (int64_t)n, ni = (int64_t)inks;
    for (int t = 0; st == GP_OK && t < frames; t++) {
        const float u = (float)(exp2(exposures[t]) / key);
        /* the viewer's gain: least squares, capped so that at most CLIP_SHARE pass white */
        double pt = 0, pp = 0;
#pragma omp parallel for schedule(static) reduction(+ : pt) num_threads(threads)
        for (int64_t i = 0; i < np; i++) {
            const float *a = real + (size_t)pix[i] * (size_t)dims + (size_t)t * 3;
            const float *p = rgb + (size_t)i * 3;
            for (int c = 0; c < 3; c++) {
                float v = u * p[c];
                pt += (double)a[c] * (double)(v < 1 ? v : 1);
            }
        }
        for (size_t k = 0; k < inks; k++) {
            const float *a = real + k * (size_t)dims + (size_t)t * 3;
            pp += (double)count[k] *
                  ((double)a[0] * a[0] + (double)a[1] * a[1] + (double)a[2] * a[2]);
            luma[k].y = (float)gp_luminance(a);
            luma[k].count = count[k];
        }
        double gain = pp > 0 && pt > 0 ? pt / pp : 1.0;
        double top = clip_luminance(luma, inks, n);
        if (top > 0 && gain > 1.0 / top)
            gain = 1.0 / top;
        out->gain_stops_per_frame[t] = log2(gain);
        const float g = (float)gain;
        /* the print's display luminance and CIELAB depend on the ink alone */
#pragma omp parallel for schedule(static) num_threads(threads)
        for (int64_t k = 0; k < ni; k++) {
            const float *a = real + (size_t)k * (size_t)dims + (size_t)t * 3;
            float shown[3] = {g * a[0], g * a[1], g * a[2]};
            gp__lab_from_linear(shown, ink_lab + (size_t)k * 3);
            ink_shown[k] = display_luminance(&tab, shown);
        }
        double de = 0;
        int64_t middle = 0, de_count = 0;
#pragma omp parallel for schedule(static) reduction(+ : de, middle, de_count) num_threads(threads)
        for (int32_t y = 0; y < height; y++) {
            for (int32_t x = 0; x < width; x++) {
                size_t i = (size_t)y * (size_t)width + (size_t)x;
                const float *p = rgb + i * 3;
                float target[3];
                for (int c = 0; c < 3; c++) {
                    float v = u * p[c];
                    target[c] = v < 1 ? v : 1;
                }
                yt[i] = display_luminance(&tab, target);
                yp[i] = ink_shown[pix[i]];
                middle += yt[i] > INFORMATIVE_DARK && yt[i] < INFORMATIVE_LIGHT;
                if (y % stride || x % stride)
                    continue;
                double lab[3];
                gp__lab_from_linear(target, lab);
                de += gp__ciede2000(lab, ink_lab + (size_t)pix[i] * 3);
                de_count++;
            }
        }
        out->de2000_per_frame[t] = de_count ? de / (double)de_count : 0;
        out->ssim_per_frame[t] = gp__ssim_with(&ssim, yt, yp, width, height, map);
        bool shows = (double)middle >= INFORMATIVE_SHARE * (double)n;
        out->informative_per_frame[t] = shows;
        if (!shows)
            continue;
        ssim_inf[informative] = out->ssim_per_frame[t];
        de_inf[informative] = out->de2000_per_frame[t];
        informative++;
#pragma omp parallel for schedule(static) num_threads(threads)
        for (int64_t i = 0; i < np; i++)
            if (yt[i] >= WELL_LO && yt[i] <= WELL_HI && map[i] >= WELL_SSIM)
                well[i] = 1;
    }
    if (st == GP_OK) {
        size_t covered = 0;
        for (size_t i = 0; i < n; i++)
            covered += well[i];
        out->coverage = n ? (double)covered / (double)n : 0;
        out->informative_frames = informative;
        out->median_ssim = median(ssim_inf, informative);
        out->median_de2000 = median(de_inf, informative);
        gp__seen_schedule(exposures, frames, out);
    }
    gp__free(ctx, yt);
    gp__free(ctx, yp);
    gp__free(ctx, map);
    gp__free(ctx, well);
    gp__free(ctx, luma);
    gp__free(ctx, count);
    gp__free(ctx, ink_lab);
    gp__free(ctx, ink_shown);
    gp__ssim_scratch_free(ctx, &ssim);
    return st;
}
