/* SPDX-License-Identifier: MIT */
/*
 * Where the chart is in a photograph: its AprilTag markers (tag36h11) found by libapriltag on an
 * 8-bit tone-mapped copy of the linear photo, and the homography from the page's pixels to the
 * photo's by a normalized DLT over every found marker's four corners (Hartley and Zisserman
 * 2004, Alg. 4.2). Also the small homography helpers the sampler and the synthetic photographs
 * share, and the camera's pose from a homography and a focal length.
 */
#include "calibration/fit_internal.h"

#include "optimize/linalg.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <math.h>
#include <string.h>

/* The tone map's low end: the photo's luminance percentile that becomes 0 (the high end:
 * tone_drop_stops below). */
#define TONE_LOW_PERCENTILE 0.01
/* A detection's decision margin below this is taken for noise (the synthetic photos' real
 * markers score 28 to 40 on the grey copy, blurred or near the mirror). */
#define MIN_DECISION_MARGIN 15.0f
/* What to add to AprilTag's corners to put them in pixel-edge coordinates (pixel i spans
 * [i, i + 1)), the chart's and this file's. Measured on synthetic photos straight on
 * (gp.fit.markers_survive): AprilTag 3.3's refined corners already are, to about 0.1 px. */
#ifndef CORNER_OFFSET
#define CORNER_OFFSET 0.0
#endif
/* The most stops the grey copy spans below its top: the sensor's noise floor (or a black
 * background) would otherwise take most of the grey levels from the markers. */
#define TONE_MAX_STOPS 10.0
/* Luminance histogram bins (in log2) for the percentiles. */
#define TONE_BINS 4096
#define TONE_LOG_MIN -40.0
#define TONE_LOG_MAX 40.0

/* ---- homographies ---- */

bool
gp__homography_apply(const double h[9], double x, double y, double *u, double *v)
{
    double w = h[6] * x + h[7] * y + h[8];
    if (!(fabs(w) > 1e-300))
        return false;
    *u = (h[0] * x + h[1] * y + h[2]) / w;
    *v = (h[3] * x + h[4] * y + h[5]) / w;
    return true;
}

bool
gp__homography_invert(const double h[9], double inv[9])
{
    double a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], k = h[7], i = h[8];
    double det = a * (e * i - f * k) - b * (d * i - f * g) + c * (d * k - e * g);
    if (!(fabs(det) > 1e-300) || !isfinite(det))
        return false;
    inv[0] = (e * i - f * k) / det;
    inv[1] = (c * k - b * i) / det;
    inv[2] = (b * f - c * e) / det;
    inv[3] = (f * g - d * i) / det;
    inv[4] = (a * i - c * g) / det;
    inv[5] = (c * d - a * f) / det;
    inv[6] = (d * k - e * g) / det;
    inv[7] = (b * g - a * k) / det;
    inv[8] = (a * e - b * d) / det;
    return true;
}

/* The similarity that moves points to their centroid at a mean distance of sqrt(2). */
static void
normalizer(size_t n, const double (*pts)[2], double t[3])
{
    double cx = 0, cy = 0, dist = 0;
    for (size_t i = 0; i < n; i++) {
        cx += pts[i][0];
        cy += pts[i][1];
    }
    cx /= (double)n;
    cy /= (double)n;
    for (size_t i = 0; i < n; i++)
        dist += hypot(pts[i][0] - cx, pts[i][1] - cy);
    dist /= (double)n;
    t[0] = dist > 0 ? sqrt(2.0) / dist : 1.0;
    t[1] = cx;
    t[2] = cy;
}

bool
gp__homography_fit(size_t n, const double (*src)[2], const double (*dst)[2], double h[9])
{
    if (n < 4)
        return false;
    double ts[3], td[3];
    normalizer(n, src, ts);
    normalizer(n, dst, td);
    /* The normal matrix A^T A of the DLT's 2n x 9 system, accumulated row by row. */
    double ata[81] = {0};
    for (size_t i = 0; i < n; i++) {
        double x = (src[i][0] - ts[1]) * ts[0], y = (src[i][1] - ts[2]) * ts[0];
        double u = (dst[i][0] - td[1]) * td[0], v = (dst[i][1] - td[2]) * td[0];
        double r1[9] = {-x, -y, -1, 0, 0, 0, u * x, u * y, u};
        double r2[9] = {0, 0, 0, -x, -y, -1, v * x, v * y, v};
        for (int a = 0; a < 9; a++)
            for (int b = 0; b < 9; b++)
                ata[a * 9 + b] += r1[a] * r1[b] + r2[a] * r2[b];
    }
    double vec[81];
    gp__eigen_sym(9, ata, vec);
    int best = 0;
    for (int j = 1; j < 9; j++)
        if (ata[j * 9 + j] < ata[best * 9 + best])
            best = j;
    double hn[9];
    for (int a = 0; a < 9; a++)
        hn[a] = vec[a * 9 + best];
    /* Undo the normalizations: H = Td^-1 Hn Ts. */
    double tsm[9] = {ts[0], 0, -ts[0] * ts[1], 0, ts[0], -ts[0] * ts[2], 0, 0, 1};
    double tdi[9] = {1 / td[0], 0, td[1], 0, 1 / td[0], td[2], 0, 0, 1};
    double tmp[9];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            tmp[r * 3 + c] = 0;
            for (int k = 0; k < 3; k++)
                tmp[r * 3 + c] += hn[r * 3 + k] * tsm[k * 3 + c];
        }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            h[r * 3 + c] = 0;
            for (int k = 0; k < 3; k++)
                h[r * 3 + c] += tdi[r * 3 + k] * tmp[k * 3 + c];
        }
    if (!(fabs(h[8]) > 1e-300))
        return false;
    double s = 1.0 / h[8];
    bool finite = true;
    for (int a = 0; a < 9; a++) {
        h[a] *= s;
        finite = finite && isfinite(h[a]);
    }
    return finite;
}

bool
gp__fit_pose_from_homography(const double h[9], double f, double cx, double cy, double centre[3])
{
    if (!(f > 0) || !isfinite(f))
        return false;
    /* M = K^-1 h, column by column: K^-1 (u, v, w) = ((u - cx w) / f, (v - cy w) / f, w). */
    double m[3][3];
    for (int c = 0; c < 3; c++) {
        double u = h[c], v = h[3 + c], w = h[6 + c];
        m[c][0] = (u - cx * w) / f;
        m[c][1] = (v - cy * w) / f;
        m[c][2] = w;
    }
    double n1 = sqrt(m[0][0] * m[0][0] + m[0][1] * m[0][1] + m[0][2] * m[0][2]);
    double n2 = sqrt(m[1][0] * m[1][0] + m[1][1] * m[1][1] + m[1][2] * m[1][2]);
    if (!(n1 > 0) || !(n2 > 0) || !isfinite(n1 + n2))
        return false;
    /* The page in front of the camera: t's depth positive. */
    double s = 2.0 / (n1 + n2);
    if (m[2][2] < 0)
        s = -s;
    double r1[3], r2[3], t[3];
    for (int i = 0; i < 3; i++) {
        r1[i] = s * m[0][i];
        r2[i] = s * m[1][i];
        t[i] = s * m[2][i];
    }
    /* An orthonormal pair near r1 and r2 and symmetric in them (the noise of the corners makes
     * them neither unit nor orthogonal): their bisector a and difference b, b made orthogonal
     * to a, and the pair at 45 degrees on either side of a. */
    double a[3], b[3], na = 0, ab = 0, nb = 0;
    for (int i = 0; i < 3; i++) {
        a[i] = r1[i] + r2[i];
        na += a[i] * a[i];
    }
    na = sqrt(na);
    if (!(na > 0))
        return false;
    for (int i = 0; i < 3; i++) {
        a[i] /= na;
        b[i] = r1[i] - r2[i];
        ab += a[i] * b[i];
    }
    for (int i = 0; i < 3; i++) {
        b[i] -= ab * a[i];
        nb += b[i] * b[i];
    }
    nb = sqrt(nb);
    if (!(nb > 0))
        return false;
    na = 1;
    for (int i = 0; i < 3; i++) {
        r1[i] = (a[i] / na + b[i] / nb) / sqrt(2.0);
        r2[i] = (a[i] / na - b[i] / nb) / sqrt(2.0);
    }
    double r3[3] = {r1[1] * r2[2] - r1[2] * r2[1], r1[2] * r2[0] - r1[0] * r2[2],
                    r1[0] * r2[1] - r1[1] * r2[0]};
    /* centre = -R^T t, the columns of R being r1, r2, r3. */
    centre[0] = -(r1[0] * t[0] + r1[1] * t[1] + r1[2] * t[2]);
    centre[1] = -(r2[0] * t[0] + r2[1] * t[1] + r2[2] * t[2]);
    centre[2] = -(r3[0] * t[0] + r3[1] * t[1] + r3[2] * t[2]);
    return isfinite(centre[0]) && isfinite(centre[1]) && isfinite(centre[2]);
}

/* ---- the markers ---- */

/* The high ends the grey copy is tried with, in stops below the photo's 99.5th luminance
 * percentile: the brightest first, then lower ones, which saturate a glinting metal. AprilTag
 * thresholds each pixel halfway between the darkest and brightest of its neighbourhood, so a
 * mirror-bright foil beside a marker's one-cell quiet zone puts both of the marker's inks below
 * the threshold (measured on the synthetic photos at the mirror: no marker found with the top
 * at the 99.5th percentile, all of them 6 stops lower, where the white ink is). The chart now
 * gives each marker a 2-cell white surround (chart.c, SLOT_CELLS); the lower tops stay for the
 * glare of a real lamp and for photos cropped or blurred beyond the synthetic ones. */
#define TONE_HIGH_PERCENTILE 0.995
static const double tone_drop_stops[] = {0, 3, 5, 6.5, 8};

/* The photo's luminance histogram over log2 bins; the count of positive pixels. */
static size_t
luminance_histogram(const gp_image *photo, uint32_t *hist)
{
    size_t n = (size_t)photo->width * (size_t)photo->height, positive = 0;
    const double bin_scale = TONE_BINS / (TONE_LOG_MAX - TONE_LOG_MIN);
    for (size_t i = 0; i < n; i++) {
        double y = gp_luminance(photo->rgb + 3 * i);
        if (!(y > 0))
            continue;
        double b = (log2(y) - TONE_LOG_MIN) * bin_scale;
        size_t bin = b <= 0 ? 0 : b >= TONE_BINS - 1 ? TONE_BINS - 1 : (size_t)b;
        hist[bin]++;
        positive++;
    }
    return positive;
}

/* The 8-bit copy: log luminance from `drop` stops below the 99.5th percentile down by at most
 * TONE_MAX_STOPS (a linear map would leave the markers of a photo far from the mirror in the bottom
 * few grey levels), then a 3 x 3 median, which removes clipped pixels and single-pixel noise that
 * break a marker's bits where its cells are a few pixels wide. */
static void
tone_map(gp_ctx *ctx, const gp_image *photo, const uint32_t *hist, size_t positive, double drop,
         uint8_t *gray, uint8_t *med)
{
    size_t n = (size_t)photo->width * (size_t)photo->height;
    const double bin_scale = TONE_BINS / (TONE_LOG_MAX - TONE_LOG_MIN);
    double lo = 0, hi = 1;
    if (positive > 0) {
        size_t want_lo = (size_t)((double)positive * TONE_LOW_PERCENTILE);
        size_t want_hi = (size_t)((double)positive * TONE_HIGH_PERCENTILE);
        size_t acc = 0;
        bool have_lo = false;
        for (size_t b = 0; b < TONE_BINS; b++) {
            acc += hist[b];
            double edge = TONE_LOG_MIN + (double)b / bin_scale;
            if (!have_lo && acc > want_lo) {
                lo = edge;
                have_lo = true;
            }
            if (acc > want_hi) {
                hi = edge + 1.0 / bin_scale;
                break;
            }
        }
    }
    hi -= drop;
    if (lo < hi - TONE_MAX_STOPS)
        lo = hi - TONE_MAX_STOPS;
    if (!(hi > lo + 1e-6))
        lo = hi - 1.0;
    for (size_t i = 0; i < n; i++) {
        double y = gp_luminance(photo->rgb + 3 * i);
        double t = y > 0 ? (log2(y) - lo) / (hi - lo) : 0.0;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        gray[i] = (uint8_t)lrint(255.0 * t);
    }
    int32_t w = photo->width, h = photo->height;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++) {
            uint8_t v[9];
            int k = 0;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    int32_t yy = y + dy < 0 ? 0 : y + dy >= h ? h - 1 : y + dy;
                    int32_t xx = x + dx < 0 ? 0 : x + dx >= w ? w - 1 : x + dx;
                    v[k++] = gray[(size_t)yy * (size_t)w + (size_t)xx];
                }
            for (int i = 1; i < 9; i++)
                for (int j = i; j > 0 && v[j - 1] > v[j]; j--) {
                    uint8_t t = v[j];
                    v[j] = v[j - 1];
                    v[j - 1] = t;
                }
            med[(size_t)y * (size_t)w + (size_t)x] = v[4];
        }
}

/* The corners of one attempt's detections of the page most of them belong to: src (the page's)
 * and dst (the photo's), 4 per marker, at most `cap` markers; the page and the count out. */
static int
collect(zarray_t *found, const gp__fit_page_markers *pages, int page_count, size_t cap,
        double (*src)[2], double (*dst)[2], int *page_out)
{
    int votes[64] = {0};
    int n_found = found ? zarray_size(found) : 0;
    for (int i = 0; i < n_found; i++) {
        apriltag_detection_t *d;
        zarray_get(found, i, &d);
        if (d->decision_margin < MIN_DECISION_MARGIN)
            continue;
        for (int p = 0; p < page_count && p < 64; p++)
            for (size_t k = 0; k < pages[p].count; k++)
                if (pages[p].markers[k].id == d->id)
                    votes[p]++;
    }
    int page = 0;
    for (int p = 1; p < page_count && p < 64; p++)
        if (votes[p] > votes[page])
            page = p;
    size_t m = 0;
    for (int i = 0; i < n_found; i++) {
        apriltag_detection_t *d;
        zarray_get(found, i, &d);
        if (d->decision_margin < MIN_DECISION_MARGIN)
            continue;
        for (size_t k = 0; k < pages[page].count && m < cap; k++) {
            const gp_chart_marker *mk = &pages[page].markers[k];
            if (mk->id != d->id)
                continue;
            for (int c = 0; c < 4; c++) {
                src[m * 4 + (size_t)c][0] = mk->corners[c][0];
                src[m * 4 + (size_t)c][1] = mk->corners[c][1];
                dst[m * 4 + (size_t)c][0] = d->p[c][0] + CORNER_OFFSET;
                dst[m * 4 + (size_t)c][1] = d->p[c][1] + CORNER_OFFSET;
            }
            m++;
            break;
        }
    }
    *page_out = page;
    return (int)m;
}

gp_status
gp__fit_find_markers(gp_ctx *ctx, const gp_image *photo, const char *name,
                     const gp__fit_page_markers *pages, int page_count, int min_markers,
                     gp__fit_pose *pose)
{
    memset(pose, 0, sizeof *pose);
    pose->page = -1;
    if (photo->width > INT32_MAX / 2 || photo->height < 1 || page_count < 1)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, name, "gp__fit_find_markers: bad arguments");
    size_t n = (size_t)photo->width * (size_t)photo->height, cap = 0;
    for (int p = 0; p < page_count; p++)
        cap = pages[p].count > cap ? pages[p].count : cap;
    uint8_t *gray = gp__alloc(ctx, n), *med = gp__alloc(ctx, n);
    uint32_t *hist = gp__calloc_array(ctx, TONE_BINS, sizeof *hist);
    if (cap == 0)
        cap = 1;
    /* The best attempt's corners (page, photo), then the current attempt's. */
    double(*src)[2] = gp__alloc_array(ctx, 16 * cap, sizeof *src);
    double(*dst)[2] = src ? src + 4 * cap : NULL;
    double(*try_src)[2] = src ? src + 8 * cap : NULL, (*try_dst)[2] = src ? src + 12 * cap : NULL;
    /* libapriltag allocates with malloc and keeps its own worker pool; its image needs no
     * allocation of ours. */
    apriltag_family_t *family = tag36h11_create();
    apriltag_detector_t *det = apriltag_detector_create();
    gp_status st = GP_OK;
    if (!gray || !med || !hist || !src)
        st = gp__fail(ctx, GP_ERR_NOMEM, name, "no memory for the markers' grey copy");
    else if (!family || !det)
        st = gp__fail(ctx, GP_ERR_NOMEM, name, "the AprilTag detector could not be made");
    int best = 0;
    if (st == GP_OK) {
        apriltag_detector_add_family_bits(det, family, 1);
        det->quad_decimate = 1.0f;
        det->quad_sigma = 0.0f;
        det->refine_edges = true;
        det->nthreads = gp__threads(ctx);
        size_t positive = luminance_histogram(photo, hist);
        image_u8_t im = {
            .width = photo->width, .height = photo->height, .stride = photo->width, .buf = med};
        for (size_t t = 0; t < sizeof tone_drop_stops / sizeof tone_drop_stops[0]; t++) {
            tone_map(ctx, photo, hist, positive, tone_drop_stops[t], gray, med);
            zarray_t *found = apriltag_detector_detect(det, &im);
            int page, m = collect(found, pages, page_count, cap, try_src, try_dst, &page);
            if (found)
                apriltag_detections_destroy(found);
            if (m > best) {
                best = m;
                pose->page = page;
                memcpy(src, try_src, (size_t)m * 4 * sizeof *src);
                memcpy(dst, try_dst, (size_t)m * 4 * sizeof *dst);
            }
            if (best > 0 && (size_t)best == pages[pose->page].count)
                break;
        }
    }
    if (det)
        apriltag_detector_destroy(det);
    if (family)
        tag36h11_destroy(family);
    gp__free(ctx, gray);
    gp__free(ctx, med);
    gp__free(ctx, hist);
    if (st == GP_OK) {
        pose->markers = best;
        pose->markers_on_page = pose->page >= 0 ? (int)pages[pose->page].count : 0;
        if (best < min_markers)
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, name,
                          "%d of the chart's markers found, %d needed (is this a photograph of "
                          "the chart, in focus, with the markers in view?)",
                          best, min_markers);
    }
    size_t npts = (size_t)best * 4;
    if (st == GP_OK &&
        !gp__homography_fit(npts, (const double(*)[2])src, (const double(*)[2])dst, pose->h))
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, name,
                      "the %d markers found give no homography (all in a line?)", best);
    if (st == GP_OK) {
        double sum = 0;
        for (size_t i = 0; i < npts; i++) {
            double u = 0, v = 0;
            (void)gp__homography_apply(pose->h, src[i][0], src[i][1], &u, &v);
            sum += (u - dst[i][0]) * (u - dst[i][0]) + (v - dst[i][1]) * (v - dst[i][1]);
        }
        pose->rms_px = sqrt(sum / (double)npts);
    }
    gp__free(ctx, src);
    return st;
}
