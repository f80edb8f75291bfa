/* SPDX-License-Identifier: MIT */
/*
 * Pass 2's measures of a print against its HDR image, as the rows go by: Eq. 1 per frame, the
 * inversion rate (4-neighbour pairs), and the print as seen (docs/seen.md): SSIM per frame in
 * strips (each row's Gaussian window needs the GP__SSIM_RADIUS rows on either side, so the rows
 * of the last strip wait in a ring until the next strip comes), CIEDE2000 on a lattice, and
 * coverage. Each group's printed appearance, display luminance and CIELAB are computed once,
 * before the rows. Sums are taken per row and then in row order: the result does not depend on
 * how the rows were split nor on the threads.
 */
#include "measure/seen.h"
#include "measure/shown.h"
#include "checked.h"
#include "measure/ciede2000.h"
#include "measure/display_encode.h"
#include "measure/measure.h"
#include "measure/ssim.h"
#include "image/image.h"

#include <math.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* The most pixels a frame whose CIEDE2000 is averaged (a regular lattice beyond). */
#define DE_SAMPLES 8192.0
#define RADIUS GP__SSIM_RADIUS
#define MOMENTS 5

struct gp__measure {
    gp_ctx *ctx;
    int32_t width, height, per, ring, stride, pad;
    int frames, threads;
    float u[GP__MAX_FRAMES]; /* 2^s / key, applied to the pixels as they are */
    double s[GP__MAX_FRAMES];
    double key;
    bool exhaustive; /* the shown exposures over every candidate (setup) */
    const float *real;
    float *glum, *gshown, *glab; /* per group and frame: luminance, display luminance, CIELAB */
    gp__encode_table tab;
    float window[GP__SSIM_TAPS];
    gp_seen seen;
    double gain_cap[GP__MAX_FRAMES];
    gp__shown *shown;   /* the small copies for what each frame shows */
    float *ring_rgb;    /* ring * width * 3: the last rows' pixels... */
    uint32_t *ring_ids; /* ring * width: ...and groups, from which SSIM's inputs are remade */
    int tasks;          /* threads that take frames in finish_rows: at most the frames */
    float *filt;        /* tasks * filt_per: a frame's filtered moments, TAPS rows rolling */
    size_t filt_per;
    float *bufs; /* threads * buf_per */
    size_t buf_per;
    uint8_t *well;  /* tasks * (per + RADIUS) * width */
    double *cur_y;  /* per * width: the rows' HDR luminances */
    double *prev_y; /* width: the row above the current strip */
    uint32_t *prev_ids;
    double *row_sq, *row_de, *row_ssim; /* per row and frame */
    uint64_t *row_den, *row_pairs, *row_inv, *row_covered;
    int32_t y_next, y_done;
    double sq[GP__MAX_FRAMES], de[GP__MAX_FRAMES], ssim[GP__MAX_FRAMES], covered;
    uint64_t den[GP__MAX_FRAMES], pairs, inverted;
};

void
gp__measure_abort(gp__measure *m)
{
    if (!m)
        return;
    gp_ctx *ctx = m->ctx;
    gp__shown_abort(m->shown);
    void *owned[] = {m->glum,   m->gshown,   m->glab,    m->ring_rgb,  m->ring_ids, m->filt,
                     m->bufs,   m->well,     m->cur_y,   m->prev_y,    m->prev_ids, m->row_sq,
                     m->row_de, m->row_ssim, m->row_den, m->row_pairs, m->row_inv,  m->row_covered};
    gp__free_each(ctx, owned, sizeof owned / sizeof owned[0]);
    gp__free(ctx, m);
}

/* Each group's luminance, and as the viewer sees it after the frame's gain, display luminance
 * and CIELAB. */
static void
group_tables(gp__measure *m, size_t groups)
{
    const int frames = m->frames, dims = 3 * frames;
    const int64_t n = (int64_t)groups;
#pragma omp parallel for schedule(static) num_threads(m->threads)
    for (int64_t k = 0; k < n; k++) {
        for (int t = 0; t < frames; t++) {
            const float *a = m->real + (size_t)k * (size_t)dims + (size_t)t * 3;
            const float g = (float)exp2(m->seen.gain_stops_per_frame[t]);
            size_t o = (size_t)k * (size_t)frames + (size_t)t;
            float shown[3] = {g * a[0], g * a[1], g * a[2]};
            double lab[3];
            gp__lab_from_linear(shown, lab);
            m->glum[o] = (float)gp_luminance(a);
            m->gshown[o] = gp__display_luminance(&m->tab, shown);
            for (int c = 0; c < 3; c++)
                m->glab[o * 3 + (size_t)c] = (float)lab[c];
        }
    }
}

gp_status
gp__measure_begin(gp_ctx *ctx, const gp__measure_setup *setup, gp__measure **out)
{
    *out = NULL;
    gp__measure *m = gp__calloc_array(ctx, 1, sizeof *m);
    if (!m)
        return ctx->last_status;
    m->ctx = ctx;
    const int32_t width = setup->width, height = setup->height;
    const int frames = setup->frames;
    m->width = width;
    m->height = height;
    m->frames = frames;
    m->threads = gp__threads(ctx);
    m->per = gp__strip_rows(width, height, frames);
    m->ring = m->per + 2 * RADIUS;
    m->real = setup->real;
    m->pad = width > 2 * RADIUS && height > 2 * RADIUS ? RADIUS : 0;
    /* CIEDE2000 is costly (two arc tangents, three sines, an exponential per pixel): its mean
     * is taken over every stride-th row and column, at most DE_SAMPLES pixels a frame. */
    m->stride = 1;
    while (((double)width / m->stride) * ((double)height / m->stride) > DE_SAMPLES)
        m->stride++;
    m->key = setup->key;
    m->exhaustive = setup->shown_exhaustive;
    for (int t = 0; t < frames; t++) {
        m->s[t] = setup->exposures[t];
        m->u[t] = (float)(exp2(setup->exposures[t]) / setup->key);
    }
    gp__encode_table_init(&m->tab);
    gp__ssim_window(m->window);
    const size_t groups = setup->colors->count, w = (size_t)width, T = (size_t)frames;
    const size_t per = (size_t)m->per, fin = per + RADIUS;
    /* a thread's scratch: the row filter's padded products, then the column sums (5 w), the
     * SSIM row, the print's display luminances of a row and the target's of TAPS rows */
    m->buf_per = (size_t)MOMENTS * (w + 2 * RADIUS) + (7 + GP__SSIM_TAPS) * w;
    /* finish_rows hands whole frames to threads: one parallel region a strip, whose barrier a
     * thread that lost its core on a busy machine holds up once, not once a frame */
    m->tasks = m->threads < frames ? m->threads : frames;
    size_t ring_px, filt_px, well_px;
    bool ok = gp__size_mul((size_t)m->ring, w, &ring_px) &&
              gp__size_mul((size_t)GP__SSIM_TAPS * MOMENTS, w, &m->filt_per) &&
              gp__size_mul(m->filt_per, (size_t)m->tasks, &filt_px) &&
              gp__size_mul(fin * (size_t)m->tasks, w, &well_px);
    if (!ok) {
        gp__measure_abort(m);
        return gp__fail(ctx, GP_ERR_LIMIT, NULL, "the image is too wide to measure");
    }
    m->glum = gp__alloc_array(ctx, groups ? groups : 1, T * sizeof(float));
    m->gshown = gp__alloc_array(ctx, groups ? groups : 1, T * sizeof(float));
    m->glab = gp__alloc_array(ctx, groups ? groups : 1, T * 3 * sizeof(float));
    m->ring_rgb = gp__alloc_array(ctx, ring_px, 3 * sizeof(float));
    m->ring_ids = gp__alloc_array(ctx, ring_px, sizeof(uint32_t));
    m->filt = gp__alloc_array(ctx, filt_px, sizeof(float));
    m->bufs = gp__alloc_array(ctx, (size_t)m->threads, m->buf_per * sizeof(float));
    m->well = gp__alloc_array(ctx, well_px, 1);
    m->cur_y = gp__alloc_array(ctx, per, w * sizeof(double));
    m->prev_y = gp__alloc_array(ctx, w, sizeof(double));
    m->prev_ids = gp__alloc_array(ctx, w, sizeof(uint32_t));
    m->row_sq = gp__calloc_array(ctx, per, T * sizeof(double));
    m->row_de = gp__calloc_array(ctx, per, T * sizeof(double));
    m->row_den = gp__calloc_array(ctx, per, T * sizeof(uint64_t));
    m->row_ssim = gp__calloc_array(ctx, fin, T * sizeof(double));
    m->row_pairs = gp__calloc_array(ctx, per, sizeof(uint64_t));
    m->row_inv = gp__calloc_array(ctx, per, sizeof(uint64_t));
    m->row_covered = gp__calloc_array(ctx, fin, sizeof(uint64_t));
    if (!m->glum || !m->gshown || !m->glab || !m->ring_rgb || !m->ring_ids || !m->filt ||
        !m->bufs || !m->well || !m->cur_y || !m->prev_y || !m->prev_ids || !m->row_sq ||
        !m->row_de || !m->row_den || !m->row_ssim || !m->row_pairs || !m->row_inv ||
        !m->row_covered) {
        gp__measure_abort(m);
        return ctx->last_status;
    }
    gp_status st = gp__seen_adapt(ctx, setup->colors, setup->real, frames, setup->exposures,
                                  setup->key, &m->tab, &m->seen, m->gain_cap);
    if (st == GP_OK)
        st = gp__shown_begin(ctx, width, height, frames, frames, setup->real, &m->shown);
    if (st == GP_OK)
        gp__shown_use_targets(m->shown, setup->shown_targets);
    if (st == GP_OK && setup->shown_frames)
        st = gp__shown_use_frames(m->shown, setup->shown_frames);
    if (st != GP_OK) {
        gp__measure_abort(m);
        return st;
    }
    group_tables(m, groups);
    *out = m;
    return GP_OK;
}

static size_t
ring_slot(const gp__measure *m, int32_t y)
{
    return (size_t)(y % m->ring) * (size_t)m->width;
}

/* SSIM's inputs for one row and frame, remade from the ring: the target's display luminance
 * from the pixels, the print's from their groups. */
GP__WIDE_VECTORS static void
display_rows(const gp__measure *m, int t, int32_t y, float *restrict yt, float *restrict yp)
{
    const size_t slot = ring_slot(m, y), T = (size_t)m->frames;
    const float *restrict rgb = m->ring_rgb + slot * 3, u = m->u[t];
    const uint32_t *restrict ids = m->ring_ids + slot;
    const float *restrict shown = m->gshown + t;
    const int32_t width = m->width;
    /* a plain loop over the pixels, which vectorizes */
    for (int32_t x = 0; x < width; x++) {
        const float target[3] = {u * rgb[3 * x], u * rgb[3 * x + 1], u * rgb[3 * x + 2]};
        yt[x] = gp__display_luminance(&m->tab, target);
    }
    for (int32_t x = 0; x < width; x++)
        yp[x] = shown[(size_t)ids[x] * T];
}

/* One row's Eq. 1, CIEDE2000 and inversions, and its display luminances into the ring. */
GP__WIDE_VECTORS static void
ingest_row(gp__measure *m, int32_t r, int32_t y, const float *rgb, const uint32_t *ids)
{
    const int32_t width = m->width;
    const int frames = m->frames, dims = 3 * frames;
    const size_t T = (size_t)frames, o = (size_t)r * (size_t)width;
    double *sq = m->row_sq + (size_t)r * T, *de = m->row_de + (size_t)r * T;
    uint64_t *den = m->row_den + (size_t)r * T;
    const bool lattice_row = y % m->stride == 0;
    memcpy(m->ring_rgb + ring_slot(m, y) * 3, rgb + o * 3, (size_t)width * 3 * sizeof(float));
    memcpy(m->ring_ids + ring_slot(m, y), ids + o, (size_t)width * sizeof(uint32_t));
    /* a pixel's appearance in every frame is one run of the group's table: pixels outermost;
     * each frame's sums still add the pixels in order */
    double row_sq[GP__MAX_FRAMES] = {0}, row_de[GP__MAX_FRAMES] = {0};
    uint64_t row_den = 0;
    for (int32_t x = 0; x < width; x++) {
        const float *p = rgb + (o + (size_t)x) * 3;
        const uint32_t id = ids[o + (size_t)x];
        const float *a = m->real + (size_t)id * (size_t)dims;
        for (int t = 0; t < frames; t++) {
            const float u = m->u[t];
            float e = 0;
            for (int c = 0; c < 3; c++) {
                float v = u * p[c];
                float d = a[t * 3 + c] - (v < 1.0f ? v : 1.0f);
                e += d * d;
            }
            row_sq[t] += (double)e;
        }
        if (lattice_row && x % m->stride == 0) {
            const float *gl = m->glab + (size_t)id * T * 3;
            for (int t = 0; t < frames; t++) {
                double lab[3], ink_lab[3];
                float target[3];
                for (int c = 0; c < 3; c++) {
                    float v = m->u[t] * p[c];
                    target[c] = v < 1.0f ? v : 1.0f;
                    ink_lab[c] = gl[t * 3 + c];
                }
                gp__lab_from_linear(target, lab);
                row_de[t] += gp__ciede2000(lab, ink_lab);
            }
            row_den++;
        }
    }
    for (int t = 0; t < frames; t++) {
        sq[t] = row_sq[t];
        de[t] = row_de[t];
        den[t] = row_den;
    }
    /* the pairs with the right neighbour and with the row above: each 4-neighbour pair once */
    const double *here = m->cur_y + o;
    const double *above = y == 0 ? NULL : (r == 0 ? m->prev_y : here - width);
    const uint32_t *above_ids = r == 0 ? m->prev_ids : ids + o - width;
    uint64_t lp = 0, li = 0;
    for (int32_t x = 0; x < width; x++) {
        for (int dir = 0; dir < 2; dir++) {
            if ((dir == 0 && x + 1 >= width) || (dir == 1 && !above))
                continue;
            double ya = dir == 0 ? here[x] : above[x], yb = dir == 0 ? here[x + 1] : here[x];
            uint32_t ia = dir == 0 ? ids[o + (size_t)x] : above_ids[x];
            uint32_t ib = dir == 0 ? ids[o + (size_t)x + 1] : ids[o + (size_t)x];
            double big = ya > yb ? ya : yb;
            if (!(fabs(ya - yb) > GP__ORDER_THRESHOLD * big))
                continue;
            lp++;
            if (ia == ib)
                continue;
            const float *la = m->glum + (size_t)ia * T, *lb = m->glum + (size_t)ib * T;
            for (int t = 0; t < frames; t++)
                if ((ya > yb && la[t] < lb[t]) || (ya < yb && la[t] > lb[t]))
                    li++;
        }
    }
    m->row_pairs[r] = lp;
    m->row_inv[r] = li;
}

/* SSIM and coverage of rows [f0, f1), whose windows are all in the ring: the frames shared
 * among the threads, each with its own filtered rows and coverage flags. */
static void
finish_rows(gp__measure *m, int32_t f0, int32_t f1)
{
    const int32_t width = m->width, height = m->height;
    const int32_t lo = f0 - RADIUS > 0 ? f0 - RADIUS : 0;
    const size_t w = (size_t)width, T = (size_t)m->frames;
    const int32_t pad = m->pad, block = f1 - f0;
    const size_t well_per = (size_t)block * w;
    memset(m->well, 0, well_per * (size_t)m->tasks);
#pragma omp parallel num_threads(m->tasks)
    {
        int me = 0;
#ifdef _OPENMP
        me = omp_get_thread_num();
#endif
        float *buf = m->bufs + (size_t)me * m->buf_per;
        float *acc = buf + (size_t)MOMENTS * (w + 2 * RADIUS), *map = acc + (size_t)MOMENTS * w;
        float *yp = map + w, *yt_rows = yp + w; /* yt_rows: TAPS rows, rolling as filt */
        float *filt = m->filt + (size_t)me * m->filt_per;
        const size_t plane = (size_t)GP__SSIM_TAPS * w;
        uint8_t *wells = m->well + (size_t)me * well_per;
#pragma omp for schedule(dynamic, 1)
        for (int t = 0; t < m->frames; t++) {
            /* the filtered rows roll through TAPS slots: row r in slot r % TAPS; every row a
             * window needs (mirrored at the edges) is within RADIUS of its centre */
            int32_t filtered = lo;
            for (int32_t y = f0; y < f1; y++) {
                int32_t need = y + RADIUS < height ? y + RADIUS : height - 1;
                for (; filtered <= need; filtered++) {
                    size_t slot = (size_t)(filtered % GP__SSIM_TAPS) * w;
                    display_rows(m, t, filtered, yt_rows + slot, yp);
                    gp__ssim_filter_row(yt_rows + slot, yp, width, m->window, buf, filt + slot,
                                        plane);
                }
                const float *around[GP__SSIM_TAPS];
                for (int k = 0; k < GP__SSIM_TAPS; k++)
                    around[k] =
                        filt +
                        (size_t)(gp__ssim_mirror(y + k - RADIUS, height) % GP__SSIM_TAPS) * w;
                gp__ssim_map_row(around, plane, width, m->window, acc, map);
                double row = 0;
                if (y >= pad && y < height - pad)
                    for (int32_t x = pad; x < width - pad; x++)
                        row += (double)map[x];
                m->row_ssim[(size_t)(y - f0) * T + (size_t)t] = row;
                if (m->seen.informative_per_frame[t]) {
                    const float *yt = yt_rows + (size_t)(y % GP__SSIM_TAPS) * w;
                    uint8_t *well = wells + (size_t)(y - f0) * w;
                    for (int32_t x = 0; x < width; x++)
                        well[x] |= gp__seen_well(yt[x], map[x]);
                }
            }
        }
    }
    for (int32_t r = 0; r < block; r++) {
        uint64_t covered = 0;
        for (size_t x = 0; x < w; x++) {
            uint8_t any = 0;
            for (int k = 0; k < m->tasks; k++)
                any |= m->well[(size_t)k * well_per + (size_t)r * w + x];
            covered += any;
        }
        for (size_t t = 0; t < T; t++)
            m->ssim[t] += m->row_ssim[(size_t)r * T + t];
        m->covered += (double)covered;
    }
}

gp_status
gp__measure_rows(gp__measure *m, int32_t rows, const float *rgb, const uint32_t *ids)
{
    const int32_t width = m->width, y0 = m->y_next;
    if (rows < 1 || rows > m->per || y0 + rows > m->height)
        return gp__fail(m->ctx, GP_ERR_INVALID_ARG, NULL, "gp__measure_rows: %d rows at %d",
                        (int)rows, (int)y0);
    const size_t w = (size_t)width, T = (size_t)m->frames;
#pragma omp parallel num_threads(m->threads)
    {
#pragma omp for schedule(static)
        for (int32_t r = 0; r < rows; r++)
            for (int32_t x = 0; x < width; x++)
                m->cur_y[(size_t)r * w + (size_t)x] =
                    gp_luminance(rgb + ((size_t)r * w + (size_t)x) * 3);
#pragma omp for schedule(dynamic, 1)
        for (int32_t r = 0; r < rows; r++)
            ingest_row(m, r, y0 + r, rgb, ids);
    }
    for (int32_t r = 0; r < rows; r++) {
        for (size_t t = 0; t < T; t++) {
            m->sq[t] += m->row_sq[(size_t)r * T + t];
            m->de[t] += m->row_de[(size_t)r * T + t];
            m->den[t] += m->row_den[(size_t)r * T + t];
        }
        m->pairs += m->row_pairs[r];
        m->inverted += m->row_inv[r];
    }
    gp__shown_rows(m->shown, rows, rgb, ids);
    memcpy(m->prev_y, m->cur_y + (size_t)(rows - 1) * w, w * sizeof(double));
    memcpy(m->prev_ids, ids + (size_t)(rows - 1) * w, w * sizeof(uint32_t));
    m->y_next = y0 + rows;
    int32_t f1 = m->y_next == m->height ? m->height : m->y_next - RADIUS;
    if (f1 > m->y_done) {
        finish_rows(m, m->y_done, f1);
        m->y_done = f1;
    }
    return GP_OK;
}

gp_status
gp__measure_end(gp__measure *m, gp_metrics *out)
{
    if (m->y_next != m->height) {
        gp_status st =
            gp__fail(m->ctx, GP_ERR_INVALID_ARG, NULL, "gp__measure_end: %d of %d rows measured",
                     (int)m->y_next, (int)m->height);
        gp__measure_abort(m);
        return st;
    }
    const int frames = m->frames;
    const double n = (double)m->width * (double)m->height;
    const double inner = (double)(m->width - 2 * m->pad) * (double)(m->height - 2 * m->pad);
    memset(out, 0, sizeof *out);
    out->size = sizeof *out;
    out->frames = frames;
    gp_seen *seen = &out->seen;
    *seen = m->seen;
    double total = 0;
    for (int t = 0; t < frames; t++) {
        total += m->sq[t];
        out->rmse_per_frame[t] = sqrt(m->sq[t] / (3.0 * n));
        seen->ssim_per_frame[t] = m->ssim[t] / inner;
        seen->de2000_per_frame[t] = m->den[t] ? m->de[t] / (double)m->den[t] : 0;
    }
    out->rmse = sqrt(total / (3.0 * n * (double)frames));
    out->inversion_rate =
        m->pairs ? (double)m->inverted / ((double)m->pairs * (double)frames) : 0.0;
    out->exposure_span_stops = m->s[0] - m->s[frames - 1];
    gp__seen_finish(m->s, frames, m->covered, n, seen);
    const gp__shown_frames what = {m->s,          m->key,          m->gain_cap,
                                   m->exhaustive, GP__SHOWN_REACH, false};
    gp__shown *shown = m->shown;
    m->shown = NULL;
    gp_status st = gp__shown_end(shown, &what, seen);
    gp__measure_abort(m);
    return st;
}
