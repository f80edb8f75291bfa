/* SPDX-License-Identifier: MIT */
/*
 * The measures of a print as a viewer sees it (docs/seen.md): frame by frame, the simulated
 * print after the viewer adapts to it (one gain per frame, the least-squares one, capped so that
 * adapting never clips more than 1% of the print), against the frame's target (Dong 2012,
 * Eq. 3), both as displayed (sRGB encoding of the clamped linear values). This file holds what
 * is not per pixel: the gain and which frames show anything, judged over the colour table (each
 * colour at its mean, weighted by its pixels: the gain is then exact but for the few colours
 * whose cell straddles white), and the summary. The pixels' measures are in measure.c.
 */
#include "measure/seen.h"
#include "measure/display_encode.h"
#include "image/colors.h"

#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <stdlib.h>
#include <string.h>

/* Adapting may push at most this share of the print's pixels past display white. */
#define CLIP_SHARE 0.01

typedef struct ink_luma {
    float y;
    double count;
} ink_luma;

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

static void
swap_luma(ink_luma *a, ink_luma *b)
{
    ink_luma t = *a;
    *a = *b;
    *b = t;
}

/* The luminance below which all but CLIP_SHARE of the pixels lie, over the inks' luminances
 * weighted by their pixel counts: the first ink, in order of luminance, at which the counts so
 * far reach (1 - CLIP_SHARE) pixels. Found by selection (l is reordered), not by sorting: the
 * counts are whole numbers, so their sums, and the ink found, are those of the sorted scan. */
static double
clip_luminance(ink_luma *l, size_t inks, double pixels)
{
    if (inks == 0)
        return 0;
    double need = (1.0 - CLIP_SHARE) * pixels;
    size_t lo = 0, hi = inks;
    while (hi - lo > 1) {
        /* three ways about the middle ink's luminance: [lo, lt) below, [lt, gt) equal,
         * [gt, hi) above */
        const float pivot = l[lo + (hi - lo) / 2].y;
        size_t lt = lo, i = lo, gt = hi;
        double below = 0, equal = 0;
        while (i < gt) {
            if (l[i].y < pivot) {
                below += l[i].count;
                swap_luma(&l[lt++], &l[i++]);
            } else if (l[i].y > pivot) {
                swap_luma(&l[i], &l[--gt]);
            } else {
                equal += l[i].count;
                i++;
            }
        }
        if (need <= below && lt > lo) {
            hi = lt;
        } else if (need <= below + equal || gt == hi) {
            return pivot;
        } else {
            need -= below + equal;
            lo = gt;
        }
    }
    return l[lo].y;
}

void
gp__seen_schedule(const double *s, int frames, gp_seen *out)
{
    int distinct = 1, up = 0, down = 0;
    for (int t = 0; t + 1 < frames; t++) {
        double d = s[t + 1] - s[t];
        distinct += fabs(d) >= GP__DISTINCT_STOPS;
        up += d > 0;
        down += d < 0;
    }
    out->distinct_exposures = distinct;
    out->monotone = frames < 2 || up == frames - 1 || down == frames - 1;
}

/* Frame t's gain cap: the gain that takes the luminance below which all but CLIP_SHARE of the
 * print's pixels lie to white, over the colours' printed appearances real (luma: the colours'
 * room, reordered). */
static double
frame_gain_cap(const gp__colors *colors, const float *real, int frames, int t, ink_luma *luma)
{
    const size_t count = colors->count, dims = 3 * (size_t)frames;
    for (size_t k = 0; k < count; k++) {
        luma[k].y = (float)gp_luminance(real + k * dims + (size_t)t * 3);
        luma[k].count = colors->weight[k];
    }
    const double top = clip_luminance(luma, count, (double)colors->pixels);
    return top > 0 ? 1.0 / top : HUGE_VAL;
}

/* Frame t's viewer gain (least squares over the colours, capped by gain_cap) and informative
 * flag, into out. */
static void
frame_adapt(const gp__colors *colors, const float *real, int frames, int t, double exposure,
            double key, const gp__encode_table *tab, double gain_cap, gp_seen *out)
{
    const size_t count = colors->count, dims = 3 * (size_t)frames;
    /* the targets as the pixels' own are taken (measure.c): a colour of one pixel is exact */
    const float u = (float)(exp2(exposure) / key);
    double pt = 0, pp = 0, middle = 0;
    for (size_t k = 0; k < count; k++) {
        const float *a = real + k * dims + (size_t)t * 3;
        float y[3];
        for (int c = 0; c < 3; c++) {
            float v = u * colors->mean[k * 3 + (size_t)c];
            y[c] = v < 1.0f ? v : 1.0f;
        }
        double w = colors->weight[k];
        pt += w * ((double)a[0] * y[0] + (double)a[1] * y[1] + (double)a[2] * y[2]);
        pp += w * ((double)a[0] * a[0] + (double)a[1] * a[1] + (double)a[2] * a[2]);
        float yt = gp__display_luminance(tab, y);
        middle += yt > GP__INFORMATIVE_DARK && yt < GP__INFORMATIVE_LIGHT ? w : 0;
    }
    const double gain = gp__viewer_gain(pp > 0 && pt > 0 ? pt / pp : 1.0, gain_cap);
    out->gain_stops_per_frame[t] = log2(gain);
    out->informative_per_frame[t] = middle >= GP__INFORMATIVE_SHARE * (double)colors->pixels;
}

/* With out NULL, the gain caps only (gp__seen_gain_caps). */
gp_status
gp__seen_adapt(gp_ctx *ctx, const gp__colors *colors, const float *real, int frames,
               const double *exposures, double key, const gp__encode_table *tab, gp_seen *out,
               double *gain_cap)
{
    const size_t count = colors->count;
    /* the frames are independent: each thread reorders its own copy of the inks' luminances */
    const int threads = gp__threads(ctx) < frames ? gp__threads(ctx) : frames;
    ink_luma *lumas = gp__alloc_array(ctx, (count ? count : 1) * (size_t)threads, sizeof *lumas);
    if (!lumas)
        return ctx->last_status;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int t = 0; t < frames; t++) {
#ifdef _OPENMP
        ink_luma *luma = lumas + (size_t)omp_get_thread_num() * (count ? count : 1);
#else
        ink_luma *luma = lumas;
#endif
        gain_cap[t] = frame_gain_cap(colors, real, frames, t, luma);
        if (out)
            frame_adapt(colors, real, frames, t, exposures[t], key, tab, gain_cap[t], out);
    }
    gp__free(ctx, lumas);
    return GP_OK;
}

gp_status
gp__seen_gain_caps(gp_ctx *ctx, const gp__colors *colors, const float *real, int frames,
                   double *gain_cap)
{
    return gp__seen_adapt(ctx, colors, real, frames, NULL, 0, NULL, NULL, gain_cap);
}

void
gp__seen_finish(const double *exposures, int frames, double covered, double pixels, gp_seen *out)
{
    double ssim_inf[GP__MAX_FRAMES], de_inf[GP__MAX_FRAMES];
    int informative = 0;
    for (int t = 0; t < frames; t++) {
        if (!out->informative_per_frame[t])
            continue;
        ssim_inf[informative] = out->ssim_per_frame[t];
        de_inf[informative] = out->de2000_per_frame[t];
        informative++;
    }
    out->coverage = pixels > 0 ? covered / pixels : 0;
    out->informative_frames = informative;
    out->median_ssim = median(ssim_inf, informative);
    out->median_de2000 = median(de_inf, informative);
    gp__seen_schedule(exposures, frames, out);
}
