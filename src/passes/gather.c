/* SPDX-License-Identifier: MIT */
/*
 * Pass 1 of a print or an evaluation: every row read once for the image's statistics (the key
 * of Dong 2012, Eq. 3, and the range), the luminance histogram the initial exposures' percentiles
 * come from, the colour table, and for the order repair the colours that are neighbours in the
 * image. Per-pixel work runs in parallel over the rows of a strip; everything that is summed or
 * numbered is then taken in row order, so the result does not depend on the threads or on how
 * the rows were split.
 */
#include "passes/gather.h"
#include "passes/groups.h"
#include "passes/pairs.h"
#include "measure/measure.h"
#include "measure/shown.h"
#include "image/block_means.h"
#include "image/image_stats.h"
#include "image/image.h"

#include <math.h>
#include <string.h>

void
gp__gathered_free(gp_ctx *ctx, gp__gathered *g)
{
    gp__free(ctx, g->hist);
    gp__groups_destroy(g->groups);
    gp__pairs_destroy(g->pairs);
    gp__free(ctx, g->samples.image);
    gp__free(ctx, g->samples.ids);
    memset(g, 0, sizeof *g);
}

/* The order repair's relations of one row: its pixels against their right neighbours and
 * against the row above (prev, NULL for the first row). */
static gp_status
row_pairs(gp__pairs *pairs, const double *lum, const uint32_t *ids, const double *prev_lum,
          const uint32_t *prev_ids, int32_t width)
{
    for (int32_t x = 0; x < width; x++) {
        for (int dir = 0; dir < 2; dir++) {
            if ((dir == 0 && x + 1 >= width) || (dir == 1 && !prev_lum))
                continue;
            /* the pair (above, here) or (here, right) */
            double ya = dir == 0 ? lum[x] : prev_lum[x], yb = dir == 0 ? lum[x + 1] : lum[x];
            uint32_t ia = dir == 0 ? ids[x] : prev_ids[x], ib = dir == 0 ? ids[x + 1] : ids[x];
            double big = ya > yb ? ya : yb;
            if (ia == ib || !(fabs(ya - yb) > GP__ORDER_THRESHOLD * big))
                continue;
            gp_status st = gp__pairs_add(pairs, ya < yb ? ia : ib, ya < yb ? ib : ia);
            if (st != GP_OK)
                return st;
        }
    }
    return GP_OK;
}

static gp_status
samples_alloc(gp_ctx *ctx, int32_t width, int32_t height, int32_t most, gp__samples *s)
{
    s->width = width;
    s->height = height;
    s->factor = gp__shown_factor(width, height);
    s->step = (s->factor + most - 1) / most;
    s->per = (s->factor + s->step - 1) / s->step;
    s->bw = (width + s->factor - 1) / s->factor;
    s->bh = (height + s->factor - 1) / s->factor;
    const size_t blocks = (size_t)s->bw * (size_t)s->bh, per = (size_t)s->per;
    s->image = gp__calloc_array(ctx, blocks, 3 * sizeof(double));
    s->ids = gp__alloc_array(ctx, blocks, per * per * sizeof(uint32_t));
    if (!s->image || !s->ids)
        return ctx->last_status;
    memset(s->ids, 0xff, blocks * per * per * sizeof(uint32_t));
    return GP_OK;
}

/* Row y's pixels into the blocks' sums and, on a row of samples, its samples' groups. */
static void
samples_row(gp__samples *s, int32_t width, int32_t y, const float *rgb, const uint32_t *ids)
{
    const int32_t f = s->factor, by = y / f, dy = y % f - s->step / 2;
    gp__block_sums_add_row(rgb, width, f, s->image + (size_t)by * (size_t)s->bw * 3);
    if (dy < 0 || dy % s->step != 0)
        return;
    const size_t across = (size_t)s->bw * (size_t)s->per;
    uint32_t *row = s->ids + ((size_t)by * (size_t)s->per + (size_t)(dy / s->step)) * across;
    for (int32_t bx = 0; bx < s->bw; bx++) {
        const int32_t x0 = bx * f, x1 = x0 + f < width ? x0 + f : width;
        for (int32_t k = 0; k < s->per; k++) {
            const int32_t x = x0 + k * s->step + s->step / 2;
            if (x < x1)
                row[(size_t)bx * (size_t)s->per + (size_t)k] = ids[x];
        }
    }
}

/* The buffers of one strip. */
typedef struct strip {
    int32_t rows;
    float *rgb;
    uint8_t *inks;
    gp__group_key *keys;
    uint32_t *bins, *ids;
    gp__stats_acc *row_stats;
    double *lum; /* rows + 1 rows of luminances (the last row of the previous strip first) */
    uint32_t *prev_ids;
} strip;

static void
strip_free(gp_ctx *ctx, strip *s)
{
    void *owned[] = {s->rgb, s->inks, s->keys, s->bins, s->ids, s->row_stats, s->lum, s->prev_ids};
    gp__free_each(ctx, owned, sizeof owned / sizeof owned[0]);
}

static gp_status
strip_alloc(gp_ctx *ctx, int32_t width, int32_t rows, bool inks, bool pairs, strip *s)
{
    memset(s, 0, sizeof *s);
    size_t n = (size_t)width * (size_t)rows;
    s->rows = rows;
    s->rgb = gp__alloc_array(ctx, n, 3 * sizeof(float));
    s->inks = inks ? gp__alloc_array(ctx, n, 4) : NULL;
    s->keys = gp__alloc_array(ctx, n, sizeof(gp__group_key));
    s->bins = gp__alloc_array(ctx, n, sizeof(uint32_t));
    s->ids = gp__alloc_array(ctx, n, sizeof(uint32_t));
    s->row_stats = gp__alloc_array(ctx, (size_t)rows, sizeof(gp__stats_acc));
    s->lum = pairs ? gp__alloc_array(ctx, n + (size_t)width, sizeof(double)) : NULL;
    s->prev_ids = pairs ? gp__alloc_array(ctx, (size_t)width, sizeof(uint32_t)) : NULL;
    if (!s->rgb || (inks && !s->inks) || !s->keys || !s->bins || !s->ids || !s->row_stats ||
        (pairs && (!s->lum || !s->prev_ids))) {
        strip_free(ctx, s);
        return ctx->last_status;
    }
    return GP_OK;
}

gp_status
gp__gather(gp_ctx *ctx, const gp__row_source *rows, const gp__ink_source *inks, double bin_stops,
           bool want_pairs, int32_t samples_per, int frames, gp__gathered *out)
{
    memset(out, 0, sizeof *out);
    const int32_t width = rows->width, height = rows->height;
    const int32_t per = gp__strip_rows(width, height, frames);
    const bool by_ink = inks && inks->read;
    strip s;
    gp_status st = strip_alloc(ctx, width, per, by_ink, want_pairs, &s);
    if (st != GP_OK)
        return st;
    out->hist = gp__calloc_array(ctx, GP__LUMA_BINS, sizeof(uint64_t));
    st = out->hist ? gp__groups_create(ctx, bin_stops, &out->groups) : ctx->last_status;
    if (st == GP_OK && want_pairs)
        st = gp__pairs_create(ctx, &out->pairs);
    if (st == GP_OK && samples_per > 0)
        st = samples_alloc(ctx, width, height, samples_per, &out->samples);
    gp__stats_acc acc;
    gp__stats_init(&acc);
    const int threads = gp__threads(ctx);
    for (int32_t y0 = 0; st == GP_OK && y0 < height; y0 += per) {
        int32_t n_rows = height - y0 < per ? height - y0 : per;
        st = rows->read(rows->user, y0, n_rows, s.rgb);
        if (st == GP_OK && by_ink)
            st = inks->read(inks->user, y0, n_rows, s.inks);
        if (st != GP_OK)
            break;
        double *lum = s.lum ? s.lum + (size_t)width : NULL;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
        for (int32_t r = 0; r < n_rows; r++) {
            size_t o = (size_t)r * (size_t)width;
            const float *p = s.rgb + o * 3;
            gp__stats_row(p, width, &s.row_stats[r]);
            gp__groups_keys(out->groups, p, by_ink ? s.inks + o * 4 : NULL, (size_t)width,
                            s.keys + o);
            for (int32_t x = 0; x < width; x++) {
                double y = gp_luminance(p + (size_t)x * 3);
                s.bins[o + (size_t)x] = y > 0 ? gp__luma_bin(y) : UINT32_MAX;
                if (lum)
                    lum[o + (size_t)x] = y;
            }
        }
        for (int32_t r = 0; r < n_rows; r++)
            gp__stats_merge(&acc, &s.row_stats[r]);
        size_t n = (size_t)n_rows * (size_t)width;
        for (size_t i = 0; i < n; i++)
            if (s.bins[i] != UINT32_MAX) {
                out->hist[s.bins[i]]++;
                out->hist_total++;
            }
        st = gp__groups_insert(out->groups, s.keys, s.rgb, n, s.ids);
        for (int32_t r = 0; st == GP_OK && samples_per > 0 && r < n_rows; r++)
            samples_row(&out->samples, width, y0 + r, s.rgb + (size_t)r * (size_t)width * 3,
                        s.ids + (size_t)r * (size_t)width);
        for (int32_t r = 0; st == GP_OK && want_pairs && r < n_rows; r++) {
            const double *here = lum + (size_t)r * (size_t)width;
            const uint32_t *ids = s.ids + (size_t)r * (size_t)width;
            bool first = y0 + r == 0;
            const uint32_t *above = r == 0 ? s.prev_ids : ids - width;
            st = row_pairs(out->pairs, here, ids, first ? NULL : here - width, above, width);
        }
        if (st == GP_OK && want_pairs) {
            /* the strip's last row is the next one's row above */
            memcpy(s.lum, lum + n - (size_t)width, (size_t)width * sizeof(double));
            memcpy(s.prev_ids, s.ids + n - (size_t)width, (size_t)width * sizeof(uint32_t));
        }
        if (st == GP_OK)
            st = gp__progress(ctx, "read", (uint64_t)(y0 + n_rows), (uint64_t)height);
    }
    strip_free(ctx, &s);
    if (st != GP_OK) {
        gp__gathered_free(ctx, out);
        return st;
    }
    gp__stats_finish(&acc, &out->stats);
    if (samples_per > 0)
        gp__block_sums_to_means(out->samples.image, width, height, out->samples.factor);
    return GP_OK;
}
