/* SPDX-License-Identifier: MIT */
/* The image's statistics (gp_image_stats: the key of Dong 2012, Eq. 3, the luminance range and
 * the mean colour) and the luminance histogram the initial exposures' percentiles come from.
 * One accumulator and one per-pixel arithmetic for every caller. The passes sum each row alone
 * and then the rows in row order, so pass 1 over a stream (gather.c, rows in parallel) and an
 * image in memory (targets.c) give the same bits whatever the threads or the strips;
 * gp_image_compute_stats keeps its own order (see there). */
#include "image/image_stats.h"

#include "image/image.h"

#include <math.h>
#include <string.h>

void
gp__stats_init(gp__stats_acc *acc)
{
    memset(acc, 0, sizeof *acc);
    acc->ymin = HUGE_VAL;
}

/* One pixel's terms: the one arithmetic of both summation orders below. */
static inline void
add_pixel(gp__stats_acc *acc, const float *p)
{
    double y = gp_luminance(p);
    acc->log_sum += log(1e-5 + (y > 0 ? y : 0));
    if (y > acc->ymax)
        acc->ymax = y;
    if (y > 0 && y < acc->ymin)
        acc->ymin = y;
    for (int c = 0; c < 3; c++)
        acc->sum[c] += p[c];
}

void
gp__stats_row(const float *p, int32_t width, gp__stats_acc *row)
{
    gp__stats_init(row);
    for (int32_t x = 0; x < width; x++, p += 3)
        add_pixel(row, p);
    row->pixels = (uint64_t)width;
}

void
gp__stats_merge(gp__stats_acc *acc, const gp__stats_acc *row)
{
    acc->log_sum += row->log_sum;
    acc->ymax = row->ymax > acc->ymax ? row->ymax : acc->ymax;
    acc->ymin = row->ymin < acc->ymin ? row->ymin : acc->ymin;
    for (int c = 0; c < 3; c++)
        acc->sum[c] += row->sum[c];
    acc->pixels += row->pixels;
}

void
gp__stats_add_rows(gp__stats_acc *acc, const float *rgb, int32_t width, int32_t rows)
{
    for (int32_t r = 0; r < rows; r++) {
        gp__stats_acc row;
        gp__stats_row(rgb + (size_t)r * (size_t)width * 3, width, &row);
        gp__stats_merge(acc, &row);
    }
}

void
gp__stats_finish(const gp__stats_acc *acc, gp_image_stats *out)
{
    double n = acc->pixels ? (double)acc->pixels : 1;
    out->key = exp(acc->log_sum / n);
    out->y_max = acc->ymax;
    out->y_min_nonzero = acc->ymin == HUGE_VAL ? 0 : acc->ymin;
    out->range_stops = acc->ymin == HUGE_VAL ? 0 : log2(acc->ymax / acc->ymin);
    for (int c = 0; c < 3; c++)
        out->mean_rgb[c] = acc->sum[c] / n;
}

uint32_t
gp__luma_bin(double y)
{
    float f = (float)y;
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    /* positive floats order as their bits; the top 18 of the 31 keep 10 mantissa bits */
    return (b & 0x7FFFFFFFu) >> 13;
}

double
gp__luma_percentile(const uint64_t *hist, uint64_t total, double p)
{
    uint64_t want = (uint64_t)ceil(p * (double)total), acc = 0;
    if (want < 1)
        want = 1;
    for (uint32_t b = 0; b < GP__LUMA_BINS; b++) {
        acc += hist[b];
        if (acc >= want) {
            uint32_t lo = b << 13, hi = ((b + 1) << 13) - 1;
            float flo, fhi;
            memcpy(&flo, &lo, sizeof flo);
            memcpy(&fhi, &hi, sizeof fhi);
            return sqrt((double)flo * (double)fhi);
        }
    }
    return 0;
}

/* The whole image as one run of pixels, not row by row: the sums' order that this public
 * call has always had, so that its results (what `glossprint info` prints) keep their bits. Row
 * sums merged in order (the passes' order) differ from it in the last bits of the key and the
 * means (6e-14 relative on data/courtyard.exr). */
gp_status
gp_image_compute_stats(const gp_image *image, gp_image_stats *out)
{
    if (!image || !out || !gp__output_size_ok(out->size, sizeof *out))
        return GP_ERR_INVALID_ARG;
    gp__stats_acc acc;
    gp__stats_init(&acc);
    size_t n = (size_t)image->width * (size_t)image->height;
    for (size_t i = 0; i < n; i++)
        add_pixel(&acc, image->rgb + 3 * i);
    acc.pixels = (uint64_t)n;
    gp_image_stats full = GP_IMAGE_STATS_INIT;
    gp__stats_finish(&acc, &full);
    gp__output_copy(out, &full);
    return GP_OK;
}
