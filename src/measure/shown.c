/* SPDX-License-Identifier: MIT */
/*
 * What each frame of a print shows (docs/seen.md): a print that is one picture shows one
 * exposure in every frame, whatever its schedule says. For every candidate exposure e on a
 * grid GP__SHOWN_STEP apart, the frame is adapted to the target at e (the viewer's capped
 * least-squares gain, measured against that target) and scored by SSIM of the display
 * luminance; the shown exposure is the best e. Computed on box-filtered copies at most
 * GP__SHOWN_SIZE pixels on their longer side: the linear image and the linear frames are
 * averaged (the photograph and the print seen from further away), so the measure costs the
 * same at any size.
 */
#include "measure/seen.h"
#include "measure/shown.h"
#include "measure/shown_targets.h"
#include "measure/display_encode.h"
#include "measure/ssim.h"
#include "image/block_means.h"

#include <limits.h>
#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* The sums a candidate's products with a frame are added in side by side (one AVX2 vector). */
#define LANES 8
typedef struct gp__shown_search_state gp__shown_search_state;
typedef gp__shown_targets targets;

struct gp__shown {
    gp_ctx *ctx;
    int32_t width, height, factor, sw, sh;
    int frames, held;
    int *slot_of;  /* frames: the place of each frame's copy (with held < frames, taken in turn) */
    int next_slot; /* the place the next frame's copy takes */
    const float *real;
    int32_t y_next;
    double *image;      /* sw * sh * 3: the image's blocks' sums (block_means.c, as pass 1's) */
    float *acc;         /* sw * 3 frames: the frames' sums over the block row being summed */
    float *small;       /* (1 + frames) planes of sw * sh * 3: the blocks' means, the image's plane
                           and then each frame's, so a candidate or a frame is one run of memory */
    const float *given; /* or every plane given (gp__shown_use_frames; small, acc and image are
                           then not used) */
    gp__shown_search_state *search; /* from the first frame searched */
    gp__shown_targets *shared;      /* given, borrowed (gp__shown_use_targets) */
};

static void search_free(gp_ctx *ctx, gp__shown_search_state *ss);

void
gp__shown_abort(gp__shown *sh)
{
    if (!sh)
        return;
    search_free(sh->ctx, sh->search);
    gp__free(sh->ctx, sh->slot_of);
    gp__free(sh->ctx, sh->image);
    gp__free(sh->ctx, sh->acc);
    gp__free(sh->ctx, sh->small);
    gp__free(sh->ctx, sh);
}

int32_t
gp__shown_factor(int32_t width, int32_t height)
{
    const int32_t longer = width > height ? width : height;
    return (longer + GP__SHOWN_SIZE - 1) / GP__SHOWN_SIZE;
}

gp_status
gp__shown_begin(gp_ctx *ctx, int32_t width, int32_t height, int frames, int held, const float *real,
                gp__shown **out)
{
    *out = NULL;
    if (frames < 1 || held < 1 || held > frames || (real && held != frames))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp__shown_begin: %d frames, %d held",
                        frames, held);
    gp__shown *sh = gp__calloc_array(ctx, 1, sizeof *sh);
    if (!sh)
        return ctx->last_status;
    sh->ctx = ctx;
    sh->width = width;
    sh->height = height;
    sh->frames = frames;
    sh->held = held;
    sh->real = real;
    sh->factor = gp__shown_factor(width, height);
    sh->sw = (width + sh->factor - 1) / sh->factor;
    sh->sh = (height + sh->factor - 1) / sh->factor;
    const size_t blocks = (size_t)sh->sw * (size_t)sh->sh;
    sh->image = gp__calloc_array(ctx, blocks, 3 * sizeof(double));
    sh->acc = gp__calloc_array(ctx, (size_t)sh->sw, 3 * (size_t)frames * sizeof(float));
    sh->small = gp__alloc_array(ctx, blocks, 3 * (1 + (size_t)held) * sizeof(float));
    sh->slot_of = gp__alloc_array(ctx, (size_t)frames, sizeof(int));
    if (!sh->image || !sh->acc || !sh->small || !sh->slot_of) {
        gp__shown_abort(sh);
        return ctx->last_status;
    }
    for (int t = 0; t < frames; t++)
        sh->slot_of[t] = t < held ? t : 0;
    *out = sh;
    return GP_OK;
}

/* Block (bx, by) complete: its frames' means into the small copy, its sums cleared. */
static void
flush_block(gp__shown *sh, int32_t by, int32_t bx)
{
    const size_t per = 3 * (size_t)sh->frames;
    const int32_t rows_in =
        sh->height - by * sh->factor < sh->factor ? sh->height - by * sh->factor : sh->factor;
    const int32_t cols_in =
        sh->width - bx * sh->factor < sh->factor ? sh->width - bx * sh->factor : sh->factor;
    const float inv = 1.0f / ((float)rows_in * (float)cols_in);
    float *a = sh->acc + (size_t)bx * per;
    const size_t n = (size_t)sh->sw * (size_t)sh->sh;
    float *s = sh->small + ((size_t)by * (size_t)sh->sw + (size_t)bx) * 3;
    for (size_t i = 0; i < per; i++) {
        s[(1 + i / 3) * 3 * n + i % 3] = a[i] * inv;
        a[i] = 0;
    }
}

/* The small copy's plane: 0 the image, 1 + t frame t; 3 floats a pixel. */
static const float *
plane(const gp__shown *sh, int p)
{
    return (sh->given ? sh->given : sh->small) + (size_t)p * 3 * (size_t)sh->sw * (size_t)sh->sh;
}

/* Block column bx of the rows [y0, y0 + rows): each pixel's appearances (by its group id) added
 * to the block's sums, its means written when its block row is complete. Its own function for
 * the wide vectors (an OpenMP loop's body is not cloned). */
GP__WIDE_VECTORS static void
block_column(gp__shown *sh, int32_t bx, int32_t y0, int32_t rows, const uint32_t *ids)
{
    const size_t dims = 3 * (size_t)sh->frames;
    const int32_t f = sh->factor, width = sh->width;
    float *restrict a = sh->acc + (size_t)bx * dims;
    const int32_t x0 = bx * f, x1 = (bx + 1) * f < width ? (bx + 1) * f : width;
    for (int32_t r = 0; r < rows; r++) {
        const int32_t y = y0 + r;
        const uint32_t *row_ids = ids + (size_t)r * (size_t)width;
        for (int32_t x = x0; x < x1; x++) {
            const float *restrict q = sh->real + (size_t)row_ids[x] * dims;
            for (size_t i = 0; i < dims; i++)
                a[i] += q[i];
        }
        if ((y + 1) % f == 0 || y + 1 == sh->height)
            flush_block(sh, y / f, bx);
    }
}

void
gp__shown_rows(gp__shown *sh, int32_t rows, const float *rgb, const uint32_t *ids)
{
    if (sh->given) {
        sh->y_next += rows;
        return;
    }
    const int32_t f = sh->factor, width = sh->width, y0 = sh->y_next;
    for (int32_t r = 0; r < rows; r++)
        gp__block_sums_add_row(rgb + (size_t)r * (size_t)width * 3, width, f,
                               sh->image + (size_t)((y0 + r) / f) * (size_t)sh->sw * 3);
        /* each block its own sums, added in row and then column order, its means written when its
         * block row is complete: the same on any number of threads */
#pragma omp parallel for schedule(static) num_threads(gp__threads(sh->ctx))
    for (int32_t bx = 0; bx < sh->sw; bx++)
        block_column(sh, bx, y0, rows, ids);
    sh->y_next += rows;
    if (sh->y_next == sh->height) {
        const size_t blocks = (size_t)sh->sw * (size_t)sh->sh;
        gp__block_sums_to_means(sh->image, width, sh->height, f);
        for (size_t i = 0; i < 3 * blocks; i++)
            sh->small[i] = (float)sh->image[i];
    }
}

gp_status
gp__shown_use_frames(gp__shown *sh, const float *planes)
{
    if (!sh->real || sh->held != sh->frames || sh->y_next > 0)
        return gp__fail(sh->ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp__shown_use_frames: not every frame held, or rows given already");
    sh->given = planes;
    return GP_OK;
}

float *
gp__shown_image_copy(gp__shown *sh)
{
    sh->y_next = sh->height;
    return sh->small;
}

float *
gp__shown_frame_copy(gp__shown *sh, int t)
{
    const int slot = sh->held == sh->frames ? t : sh->next_slot++ % sh->held;
    sh->slot_of[t] = slot;
    return sh->small + (size_t)(1 + slot) * 3 * (size_t)sh->sw * (size_t)sh->sh;
}

/* The frame being searched adapted by one gain: its display luminance (n) and SSIM reference
 * (gp__ssim_reference_floats). Nearly every candidate's gain is the frame's cap or its floor
 * (the print's least-squares gain against a brighter or darker target is clamped), so the
 * frame is adapted once for each, and only the product with each target is filtered. */
typedef struct adapted {
    bool held;
    float gain;
    float *display, *ref;
} adapted;

/* The adapted frames a scorer holds: at the frame's gain cap, at its floor, and the last other
 * gain. */
enum { AT_CAP, AT_FLOOR, AT_OTHER, ADAPTED_HELD };

/* A thread's working memory for scoring candidates of one frame. */
typedef struct scorer {
    const gp__shown *sh;
    const gp__encode_table *tab;
    targets *tg;
    int offset;  /* the search's candidate k is tg's k + offset */
    float *work; /* gp__ssim_between_floats */
    adapted adapted[ADAPTED_HELD];
    const float *frame; /* the frame being searched (its plane) */
    double pp;          /* its sum of squares, for the gain */
    /* the candidates whose gain is known to be the frame's cap, k >= cap_from, and its floor,
     * k <= floor_to (GAIN_MARGIN) */
    int cap_from, floor_to;
} scorer;

/* How far past its cap (or short of its floor) a candidate's least-squares gain must be for the
 * candidates beyond it to take the cap (the floor) without their own: far more than the float
 * sums' rounding, so that they take the gain their own sums would give. */
#define GAIN_MARGIN 1e-3

/* The sum over a row of a frame's values a times its target's, the image's values img at scale
 * u clipped at white, in LANES sums side by side: with one sum each addition waits for the one
 * before (the shown search of courtyard's print took 0.049 s on one thread with one sum, 0.035 s
 * with these; bench/RESULTS.md). Not inlined: inside the loop over the rows GCC 12 vectorizes
 * across the rows instead, with a shuffle for every value. */
GP__WIDE_VECTORS __attribute__((noinline)) static float
row_products(const float *restrict img, const float *restrict a, size_t count, float u)
{
    float lane[LANES] = {0};
    size_t j = 0;
    for (; j + LANES <= count; j += LANES)
        for (size_t l = 0; l < LANES; l++) {
            const float v = u * img[j + l];
            lane[l] += a[j + l] * (v < 1.0f ? v : 1.0f);
        }
    for (; j < count; j++) {
        const float v = u * img[j];
        lane[0] += a[j] * (v < 1.0f ? v : 1.0f);
    }
    float sum = 0;
    for (size_t l = 0; l < LANES; l++)
        sum += lane[l];
    return sum;
}

/* The SSIM of frame t adapted to candidate k's target; -1 when that target is not
 * informative. */
GP__WIDE_VECTORS static double
score(scorer *sc, int k, double key, double gain_cap)
{
    const gp__shown *sh = sc->sh;
    targets *tg = sc->tg;
    k += sc->offset;
    gp__shown_target_ready(tg, k, sc->work);
    if (!tg->informative[k])
        return -1;
    const size_t n = (size_t)sh->sw * (size_t)sh->sh, w = (size_t)sh->sw;
    const float *restrict a = sc->frame;
    const double floor = gain_cap < 1 ? gain_cap : 1;
    double gain = k >= sc->cap_from ? gain_cap : floor;
    int slot = k >= sc->cap_from || gain == gain_cap ? AT_CAP : AT_FLOOR;
    if (k < sc->cap_from && k > sc->floor_to) {
        /* The target's products with the frame, a row at a time in float, the rows in double.
         * They grow with the exposure (the frame and the image are at least 0, and the target
         * is the image scaled, clipped at white), and so does the least-squares gain: past a
         * candidate whose gain is clamped with room, every candidate's is clamped the same way
         * (the gains of 810 of the sweep's 826 candidates on courtyard's print are clamped). */
        const float u = (float)(exp2(gp__shown_targets_exposure(tg, k)) / key);
        const float *restrict img = plane(sh, 0);
        double pt = 0;
        for (size_t r = 0; r < n / w; r++)
            pt += (double)row_products(img + r * w * 3, a + r * w * 3, w * 3, u);
        const double least_squares = sc->pp > 0 && pt > 0 ? pt / sc->pp : 1.0;
        gain = gp__viewer_gain(least_squares, gain_cap);
        slot = gain == gain_cap ? AT_CAP : gain == least_squares ? AT_OTHER : AT_FLOOR;
        if (least_squares >= gain_cap * (1 + GAIN_MARGIN))
            sc->cap_from = k;
        else if (pt > 0 && least_squares <= floor * (1 - GAIN_MARGIN))
            sc->floor_to = k;
    }
    adapted *ad = &sc->adapted[slot];
    const float g = (float)gain;
    if (!ad->held || ad->gain != g) {
        gp__shown_display_scaled(sc->tab, a, n, g, ad->display);
        gp__ssim_reference(ad->display, sh->sw, sh->sh, sc->work, ad->ref);
        ad->held = true;
        ad->gain = g;
    }
    const double ssim =
        gp__ssim_between(gp__shown_target_ref(tg, k), gp__shown_target_display(tg, k), ad->ref,
                         ad->display, sh->sw, sh->sh, sc->work);
    /* SSIM is at most 1; a print that matches several candidates (a target scaled within the
     * gain cap) scores them 1 give or take the float rounding of its variances, up to 1 + 5e-7
     * measured, which would pick among them by rounding. At 1 they tie, and the search keeps
     * the first of them it meets. */
    return ssim < 1 ? ssim : 1;
}

/* The candidates the search scans first are this many apart (1: every one). */
static int
coarse_step(const gp__shown_frames *fr)
{
    return fr->exhaustive ? 1 : (int)lround(GP__SHOWN_COARSE / GP__SHOWN_STEP);
}

/* Candidate k of the grid, scored once: memo holds NAN for candidates not yet scored. */
static double
candidate(scorer *sc, double *memo, int k, int t, const gp__shown_frames *fr)
{
    if (isnan(memo[k]))
        memo[k] = score(sc, k, fr->key, fr->gain_cap[t]);
    return memo[k];
}

/* The best candidate of frame t: every one, or those GP__SHOWN_COARSE apart and then, about
 * each of the best two peaks of those (coarse candidates at least as good as their coarse
 * neighbours), halving steps. An SSIM over the exposures can have two peaks 1/4 stop apart
 * with a dip between (halving steps about the best coarse candidate only, 1 stop apart, missed
 * the whole grid's answer on sunrise's print, and about a 1/2 stop grid on city's), or two
 * peaks 2 stops apart whose coarse samples all lean to one (the best two coarse values, both
 * beside the lower peak, missed the higher one in a frame of studio's print). This search
 * finds the whole grid's answer in every frame of the eight test photographs
 * (gp.seen.shown_search_matches_whole_grid), as did scoring every candidate between the
 * peaks' coarse neighbours, which took a quarter longer on courtyard's print (bench/RESULTS.md). */
static int
search(scorer *sc, double *memo, int count, int t, const gp__shown_frames *fr)
{
    for (int k = 0; k < count; k++)
        memo[k] = NAN;
    const gp__shown *sh = sc->sh;
    const size_t n = (size_t)sh->sw * (size_t)sh->sh;
    sc->frame = plane(sh, 1 + sh->slot_of[t]);
    for (int i = 0; i < ADAPTED_HELD; i++)
        sc->adapted[i].held = false;
    sc->cap_from = INT_MAX;
    sc->floor_to = INT_MIN;
    sc->pp = 0;
    for (size_t j = 0; j < 3 * n; j++)
        sc->pp += (double)sc->frame[j] * sc->frame[j];
    const int coarse = coarse_step(fr);
    for (int k = 0; k < count; k += coarse)
        candidate(sc, memo, k, t, fr);
    int top[2] = {-1, -1};
    double top_v[2] = {-1, -1};
    for (int k = 0; k < count; k += coarse) {
        const double v = memo[k];
        const bool peak =
            (k < coarse || v >= memo[k - coarse]) && (k + coarse >= count || v >= memo[k + coarse]);
        if (!peak || v < 0)
            continue;
        if (v > top_v[0]) {
            top[1] = top[0];
            top_v[1] = top_v[0];
            top[0] = k;
            top_v[0] = v;
        } else if (v > top_v[1]) {
            top[1] = k;
            top_v[1] = v;
        }
    }
    if (top[0] < 0)
        return -1;
    int best = top[0];
    for (int i = 0; i < 2 && top[i] >= 0; i++) {
        int at = top[i];
        for (int half = coarse / 2; half >= 1; half /= 2) {
            int here = at;
            for (int k = at - half; k <= at + half; k += 2 * half)
                if (k >= 0 && k < count && candidate(sc, memo, k, t, fr) > memo[here])
                    here = k;
            at = here;
        }
        if (memo[at] > memo[best])
            best = at;
    }
    return best;
}

/* frames_shown, shown_span_stops and shown_distinct from the per-frame values in out. */
static void
shown_summary(const double *exposures, int frames, gp_seen *out)
{
    int shown = 0, distinct = 1;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int t = 0; t < frames; t++) {
        if (!out->informative_per_frame[t])
            continue;
        const double e = out->shown_exposure_per_frame[t];
        if (fabs(e - exposures[t]) <= GP__SHOWN_TOLERANCE) {
            shown++;
            lo = e < lo ? e : lo;
            hi = e > hi ? e : hi;
        }
        if (t > 0 && out->informative_per_frame[t - 1] &&
            fabs(e - out->shown_exposure_per_frame[t - 1]) >= GP__DISTINCT_STOPS)
            distinct++;
    }
    out->frames_shown = shown;
    out->shown_span_stops = shown ? hi - lo : 0;
    out->shown_distinct = distinct;
}

gp_status
gp__shown_targets_create(gp__shown *sh, const double *exposures, int frames, double reach,
                         double key, gp__shown_targets **out)
{
    *out = NULL;
    if (sh->y_next != sh->height)
        return gp__fail(sh->ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp__shown_targets_create: no image yet");
    return gp__shown_targets_make(sh->ctx, plane(sh, 0), sh->sw, sh->sh, exposures, frames, reach,
                                  key, out);
}

void
gp__shown_use_targets(gp__shown *sh, gp__shown_targets *given)
{
    sh->shared = given;
}

/* The search's working memory, made at its first frame. */
struct gp__shown_search_state {
    targets *tg;
    bool own;          /* tg made for this search, not given (gp__shown_use_targets) */
    int count, offset; /* the search's candidates: tg's [offset, offset + count) */
    int tasks;
    gp__encode_table *tab;
    scorer *sc;
    double *memo;   /* tasks * count */
    float *scratch; /* tasks * (gp__ssim_between_floats + ADAPTED_HELD adapted frames) */
    bool *searched; /* frames */
};

static void
search_free(gp_ctx *ctx, gp__shown_search_state *ss)
{
    if (!ss)
        return;
    if (ss->own)
        gp__shown_targets_destroy(ss->tg);
    void *owned[] = {ss->tab, ss->sc, ss->memo, ss->scratch, ss->searched, ss};
    gp__free_each(ctx, owned, sizeof owned / sizeof owned[0]);
}

/* The search's memory, and its candidates' targets (given or its own), for the schedule and
 * reach of fr. */
static gp_status
search_begin(gp__shown *sh, const gp__shown_frames *fr)
{
    gp_ctx *ctx = sh->ctx;
    const int frames = sh->frames;
    if (sh->y_next != sh->height)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp__shown_search: rows missing");
    double first;
    int count;
    gp__shown_grid(fr->exposures, frames, fr->reach, &first, &count);
    const int tasks = gp__threads(ctx) < frames ? gp__threads(ctx) : frames;
    const size_t n = (size_t)sh->sw * (size_t)sh->sh;
    const size_t rf = gp__ssim_reference_floats(sh->sw, sh->sh);
    const size_t wf = gp__ssim_between_floats(sh->sw, sh->sh);
    const size_t per_task = wf + ADAPTED_HELD * (n + rf);
    gp__shown_search_state *ss = gp__calloc_array(ctx, 1, sizeof *ss);
    if (!ss)
        return ctx->last_status;
    sh->search = ss;
    ss->tasks = tasks;
    ss->count = count;
    if (gp__shown_targets_serve(sh->shared, plane(sh, 0), sh->sw, sh->sh, first, count, fr->key,
                                &ss->offset)) {
        ss->tg = sh->shared;
    } else {
        ss->own = true;
        ss->offset = 0;
        gp_status st =
            gp__shown_targets_create(sh, fr->exposures, frames, fr->reach, fr->key, &ss->tg);
        if (st != GP_OK)
            return st;
    }
    ss->tab = gp__alloc_array(ctx, 1, sizeof *ss->tab);
    ss->sc = gp__calloc_array(ctx, (size_t)tasks, sizeof *ss->sc);
    ss->memo = gp__alloc_array(ctx, (size_t)tasks * (size_t)count, sizeof(double));
    ss->scratch = gp__alloc_array(ctx, (size_t)tasks, per_task * sizeof(float));
    ss->searched = gp__calloc_array(ctx, (size_t)frames, sizeof(bool));
    if (!ss->tab || !ss->sc || !ss->memo || !ss->scratch || !ss->searched)
        return ctx->last_status;
    gp__encode_table_init(ss->tab);
    for (int i = 0; i < tasks; i++) {
        float *mine = ss->scratch + (size_t)i * per_task;
        ss->sc[i] =
            (scorer){.sh = sh, .tab = ss->tab, .tg = ss->tg, .offset = ss->offset, .work = mine};
        for (int j = 0; j < ADAPTED_HELD; j++) {
            float *at = mine + wf + (size_t)j * (n + rf);
            ss->sc[i].adapted[j] = (adapted){false, 0, at, at + n};
        }
    }
    /* every search scans the coarse candidates first, in the same order: made here side by
     * side, they are not made by one thread while the others wait on its lock */
    const int coarse = coarse_step(fr);
#pragma omp parallel for schedule(dynamic, 1) num_threads(tasks)
    for (int k = 0; k < count; k += coarse) {
        int me = 0;
#ifdef _OPENMP
        me = omp_get_thread_num();
#endif
        gp__shown_target_ready(ss->tg, k + ss->offset, ss->sc[me].work);
    }
    return GP_OK;
}

gp_status
gp__shown_search(gp__shown *sh, const gp__shown_frames *fr, const int *which, int n, gp_seen *out)
{
    for (int i = 0; i < n; i++)
        if (which[i] < 0 || which[i] >= sh->frames)
            return gp__fail(sh->ctx, GP_ERR_INVALID_ARG, NULL, "gp__shown_search: frame %d of %d",
                            which[i], sh->frames);
    gp_status st = sh->search ? GP_OK : search_begin(sh, fr);
    if (st != GP_OK)
        return st;
    gp__shown_search_state *ss = sh->search;
    const int count = ss->count;
#pragma omp parallel for schedule(dynamic, 1) num_threads(ss->tasks)
    for (int i = 0; i < n; i++) {
        const int t = which[i];
        int me = 0;
#ifdef _OPENMP
        me = omp_get_thread_num();
#endif
        double *mine = ss->memo + (size_t)me * (size_t)count;
        int best = search(&ss->sc[me], mine, count, t, fr);
        out->shown_exposure_per_frame[t] =
            best < 0 ? fr->exposures[t] : gp__shown_targets_exposure(ss->tg, best + ss->offset);
        out->shown_ssim_per_frame[t] = best < 0 ? 0 : mine[best];
        ss->searched[t] = true;
    }
    return GP_OK;
}

gp_status
gp__shown_end(gp__shown *sh, const gp__shown_frames *fr, gp_seen *out)
{
    const int frames = sh->frames;
    gp_status st = sh->search ? GP_OK : search_begin(sh, fr);
    /* the frames not searched yet: searched now, or with searched_only their own exposure and
     * SSIM 0 */
    int which[GP__MAX_FRAMES], n = 0;
    for (int t = 0; st == GP_OK && t < frames; t++) {
        if (sh->search->searched[t])
            continue;
        which[n++] = t;
        if (fr->searched_only) {
            out->shown_exposure_per_frame[t] = fr->exposures[t];
            out->shown_ssim_per_frame[t] = 0;
        }
    }
    if (st == GP_OK && n > 0 && !fr->searched_only)
        st = gp__shown_search(sh, fr, which, n, out);
    if (st == GP_OK)
        shown_summary(fr->exposures, frames, out);
    gp__shown_abort(sh);
    return st;
}
