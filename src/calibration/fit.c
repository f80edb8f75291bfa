/* SPDX-License-Identifier: MIT */
/*
 * The calibration fit's driver (gp_fit_run): each photograph read, placed by its markers and
 * sampled (the reference blocks and its page's patches), the exposures tied together on the
 * references, and every combination's Ward lobes fitted in parallel; and the result's accessors.
 * The geometry file and the report are in fit_report.c.
 */
#include "calibration/fit_internal.h"
#include "calibration/chart_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define PI 3.14159265358979323846

/* The border of a reference block left unsampled on each side, as a fraction of its side. */
#define REFERENCE_INSET 0.2
/* Pixels per patch the sampler takes at most (a regular subset beyond). */
#define SCRATCH_PIXELS 8192
/* A photo whose markers' corners miss their fit by more than this (photo pixels, rms) shows
 * markers that disagree: a marker of another chart, or a page that is not flat. */
#define MAX_MARKER_RMS_PX 2.0
/* Fewer sampled pixels than this make no patch sample. */
#define MIN_PATCH_PIXELS 4
/* The fraction of the clip level above which the unclipped rest of a partly clipped patch
 * shows that the patch itself saturates (saturates()). */
#define SATURATED_LEVEL 0.5
/* How far the chart's own patches of the reference inks may be from the reference blocks
 * (relative, in the sum of the channels) before the layout is taken for another chart's: the
 * blocks and the patches are the same ink, so only noise and a patch's smaller sample apart. */
#define LAYOUT_TOLERANCE 0.15
/* Saturated patches a message names before "and N more". */
#define NAMED_PATCHES 4
/* A pose whose camera is closer than this many page diagonals or farther than this many
 * times is not a camera photographing the chart (a wrong focal length, off by its units). */
#define POSE_MIN_DIAGONALS 0.2
#define POSE_MAX_DIAGONALS 1000.0

/* Normalizes a direction; false for a zero or non-finite one. */
static bool
unit(const double in[3], double out[3])
{
    double n = sqrt(in[0] * in[0] + in[1] * in[1] + in[2] * in[2]);
    if (!(n > 0) || !isfinite(n))
        return false;
    for (int i = 0; i < 3; i++)
        out[i] = in[i] / n;
    return true;
}

/* The text "r=R g=G b=B w=W" of combination k. */
static void
ink_text(const gp_chart *chart, size_t k, char *buf, size_t size)
{
    uint8_t ink[4];
    gp_chart_combination_ink(chart, k, ink);
    snprintf(buf, size, "r=%d g=%d b=%d w=%d", ink[0], ink[1], ink[2], ink[3]);
}

/* Adds one block's sample into a running reference sample of its kind. */
static void
add_reference(const gp__fit_sample *s, double sum[3], double var[3], int *used)
{
    if (s->used < MIN_PATCH_PIXELS)
        return;
    for (int c = 0; c < 3; c++) {
        sum[c] += s->used * s->mean[c];
        var[c] += (double)s->used * s->used * s->stderr_[c] * s->stderr_[c];
    }
    *used += s->used;
}

/* Whether a sample saturates: more than `max_clipped` of its pixels clipped, and the rest
 * above SATURATED_LEVEL of the clip level in some channel. Hot pixels and dust fall on patches
 * of any brightness, and where a patch has few pixels inside its inner part (a 10 px patch seen
 * at 45 degrees has about 10) a few of them are a large fraction: a dim patch with clipped
 * pixels is not saturating. (Measured on the 16-level bench's mirror photo, 1% of whose pixels
 * are clipped at random: a fraction of 0.2 alone refused 114 patches, 0.2 with the level still
 * one bright metal patch, 0.5 with the level none.) */
static bool
saturates(const gp__fit_sample *s, double max_clipped, double clip)
{
    if (!(s->clipped > max_clipped * (s->used + s->clipped)))
        return false;
    if (s->used == 0)
        return true;
    for (int c = 0; c < 3; c++)
        if (s->mean[c] > SATURATED_LEVEL * clip)
            return true;
    return false;
}

/* What sampling one photo needs beyond the photo. */
typedef struct sample_job {
    gp_ctx *ctx;
    const gp_chart *chart;
    const gp_fit_config *cfg;
    size_t combinations;
    float *mean, *se;            /* combinations x 3, this photo's */
    double *ref_y[2], *ref_s[2]; /* photos x 3 */
    gp__fit_scratch *scratch;    /* one per thread */
    int threads;
    gp__fit_block_obs *blocks; /* every photo's reference blocks, one by one */
    size_t nblocks, block_cap;
    gp__fit_geom *geom; /* per photo: the seed's geometry of its references */
} sample_job;

/* A close photo's references for the seed of the exposures (gp__fit_scales): its white and
 * metal means over all blocks would mix half angles that a sharp metal sees as different as
 * light and dark, so the seed takes one white block and the metal block beside it (the ring
 * alternates them), the pair nearest the page's centre with both usable, seen from their
 * midpoint. The joint solve then takes every block at its own geometry. */
static void
close_seed(sample_job *job, const gp__fit_photo_info *info, int index, size_t first, size_t last,
           const gp_chart_reference *refs, int32_t pw, int32_t ph)
{
    double best = INFINITY;
    size_t wb = 0, mb = 0;
    for (size_t a = first; a < last; a++) {
        const gp__fit_block_obs *w = &job->blocks[a];
        if (w->kind != 0 || !(w->sigma[1] > 0) || !isfinite(w->sigma[1]))
            continue;
        for (size_t b = a > first ? a - 1 : a; b < last && b <= a + 1; b++) {
            const gp__fit_block_obs *m = &job->blocks[b];
            if (m->kind != 1 || !(m->sigma[1] > 0) || !isfinite(m->sigma[1]))
                continue;
            const gp_chart_reference *rw = &refs[a - first], *rm = &refs[b - first];
            double x = 0.5 * (rw->x + 0.5 * rw->width + rm->x + 0.5 * rm->width);
            double y = 0.5 * (rw->y + 0.5 * rw->height + rm->y + 0.5 * rm->height);
            double d = hypot(x - 0.5 * pw, y - 0.5 * ph);
            gp__fit_geom g;
            if (d < best && gp__fit_geom_at(info, x, y, &g)) {
                best = d;
                wb = a;
                mb = b;
                job->geom[index] = g;
            }
        }
    }
    for (int kind = 0; kind < 2; kind++)
        for (int c = 0; c < 3; c++) {
            size_t at = (size_t)index * 3 + (size_t)c;
            const gp__fit_block_obs *o = &job->blocks[kind == 0 ? wb : mb];
            job->ref_y[kind][at] = isfinite(best) ? o->y[c] : NAN;
            job->ref_s[kind][at] = isfinite(best) ? o->sigma[c] : INFINITY;
        }
}

/* Samples one photo's references and patches; names its saturated patches. */
static gp_status
sample_photo(sample_job *job, const gp_image *photo, const char *name, int index,
             const gp__fit_pose *pose, gp__fit_photo_info *info)
{
    const gp_chart *chart = job->chart;
    double inv[9];
    if (!gp__homography_invert(pose->h, inv))
        return gp__fail(job->ctx, GP_ERR_BAD_INPUT, name, "the markers give a singular homography");
    double clip = gp__fit_clip_level(photo);

    /* References. */
    size_t nref;
    const gp_chart_reference *refs = gp_chart_page_references(chart, pose->page, &nref);
    double sum[2][3] = {{0}}, var[2][3] = {{0}};
    int used[2] = {0, 0};
    if (job->nblocks + nref > job->block_cap)
        return gp__fail(job->ctx, GP_ERR_INVALID_ARG, name, "fit: reference blocks over count");
    for (size_t r = 0; r < nref; r++) {
        const gp_chart_reference *b = &refs[r];
        double ix = REFERENCE_INSET * b->width, iy = REFERENCE_INSET * b->height;
        gp__fit_sample s;
        gp__fit_sample_rect(photo, pose->h, inv, b->x + ix, b->y + iy, b->x + b->width - ix,
                            b->y + b->height - iy, clip, &job->scratch[0], &s);
        int kind = b->kind == GP_CHART_METAL ? 1 : 0;
        /* A block that saturates is left out, as a patch would be: what is left of it is its
         * darker part. */
        bool ok = !saturates(&s, job->cfg->max_clipped, clip);
        if (ok)
            add_reference(&s, sum[kind], var[kind], &used[kind]);
        info->clipped += (uint64_t)s.clipped;
        if (job->nblocks < job->block_cap) {
            gp__fit_block_obs *o = &job->blocks[job->nblocks++];
            o->kind = kind;
            o->photo = index;
            o->at[0] = b->x + 0.5 * b->width;
            o->at[1] = b->y + 0.5 * b->height;
            ok = ok && s.used >= MIN_PATCH_PIXELS &&
                 gp__fit_geom_at(info, b->x + 0.5 * b->width, b->y + 0.5 * b->height, &o->geom);
            for (int c = 0; c < 3; c++) {
                o->y[c] = ok ? s.mean[c] : NAN;
                o->sigma[c] = ok ? s.stderr_[c] : INFINITY;
            }
        }
    }
    for (int kind = 0; kind < 2; kind++)
        for (int c = 0; c < 3; c++) {
            size_t at = (size_t)index * 3 + (size_t)c;
            job->ref_y[kind][at] = used[kind] > 0 ? sum[kind][c] / used[kind] : NAN;
            job->ref_s[kind][at] = used[kind] > 0 ? sqrt(var[kind][c]) / used[kind] : INFINITY;
        }
    if (info->close) {
        int32_t pw, ph;
        gp_chart_page_size(chart, pose->page, &pw, &ph);
        close_seed(job, info, index, job->nblocks - nref, job->nblocks, refs, pw, ph);
    }

    /* Patches, in parallel: each thread its scratch. */
    const gp_chart_grid *grid = gp_chart_page_grid(chart, pose->page);
    const gp_chart_config *cc = gp_chart_get_config(chart);
    double margin = 0.5 * (1.0 - GP__FIT_INNER) * cc->patch_px;
    size_t saturated = 0, first_bad[NAMED_PATCHES] = {0};
    uint64_t clipped = 0, sampled = 0;
    long count = (long)grid->count;
#pragma omp parallel for schedule(dynamic, 16) num_threads(job->threads)                          \
    reduction(+ : clipped, sampled)
    for (long j = 0; j < count; j++) {
        int tid = 0;
#ifdef _OPENMP
        tid = omp_get_thread_num();
#endif
        size_t k = grid->first + (size_t)j;
        int page;
        int32_t x, y;
        gp_chart_combination_place(chart, k, &page, &x, &y);
        gp__fit_sample s;
        gp__fit_sample_rect(photo, pose->h, inv, x + margin, y + margin, x + cc->patch_px - margin,
                            y + cc->patch_px - margin, clip, &job->scratch[tid], &s);
        clipped += (uint64_t)s.clipped;
        float *m = job->mean + k * 3, *e = job->se + k * 3;
        bool bad = saturates(&s, job->cfg->max_clipped, clip);
        if (s.used >= MIN_PATCH_PIXELS && !bad) {
            sampled++;
            for (int c = 0; c < 3; c++) {
                m[c] = (float)s.mean[c];
                e[c] = (float)s.stderr_[c];
            }
        }
        if (bad) {
#pragma omp critical(gp_fit_saturated)
            {
                /* The first patches in the chart's order, whatever the threads' order. */
                size_t at = saturated < NAMED_PATCHES ? saturated : NAMED_PATCHES;
                while (at > 0 && first_bad[at - 1] > k) {
                    if (at < NAMED_PATCHES)
                        first_bad[at] = first_bad[at - 1];
                    at--;
                }
                if (at < NAMED_PATCHES)
                    first_bad[at] = k;
                saturated++;
            }
        }
    }
    info->clipped += clipped;
    info->patches = sampled;
    if (info->close) {
        info->half_range[0] = INFINITY;
        info->half_range[1] = 0;
        for (size_t j = 0; j < grid->count; j++) {
            int page;
            int32_t x, y;
            gp_chart_combination_place(chart, grid->first + j, &page, &x, &y);
            gp__fit_geom g;
            if (gp__fit_geom_at(info, x + 0.5 * cc->patch_px, y + 0.5 * cc->patch_px, &g)) {
                double hd = atan(sqrt(g.tan2)) * 180.0 / PI;
                info->half_range[0] = fmin(info->half_range[0], hd);
                info->half_range[1] = fmax(info->half_range[1], hd);
            }
        }
    }
    if (saturated > 0) {
        char inks[NAMED_PATCHES][48];
        size_t named = saturated < NAMED_PATCHES ? saturated : NAMED_PATCHES;
        for (size_t i = 0; i < named; i++)
            ink_text(chart, first_bad[i], inks[i], sizeof inks[i]);
        return gp__fail(
            job->ctx, GP_ERR_BAD_INPUT, name,
            "%zu patches saturate (more than %.0f%% of their pixels clipped): %s%s%s%s%s%s%s "
            "(an 8-bit or clipped photo near the mirror: merge a shorter exposure into it)",
            saturated, 100.0 * job->cfg->max_clipped, inks[0], named > 1 ? ", " : "",
            named > 1 ? inks[1] : "", named > 2 ? ", " : "", named > 2 ? inks[2] : "",
            named > 3 ? ", " : "", named > 3 ? inks[3] : "");
    }
    return GP_OK;
}

/* Checks that every page has enough photos, and enough near the mirror. */
static gp_status
check_coverage(gp_ctx *ctx, const gp_chart *chart, const gp_fit_config *cfg,
               const gp__fit_photo_info *info, int count)
{
    int pages = gp_chart_pages(chart);
    for (int p = 0; p < pages; p++) {
        int n = 0, near = 0;
        for (int i = 0; i < count; i++)
            if (info[i].page == p) {
                n++;
                near += info[i].half_deg <= cfg->mirror_deg;
            }
        if (n < cfg->min_photos)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, NULL,
                            "page %d of the chart is in %d photographs, %d needed: %d more, at "
                            "half angles spread from 0 to 45 degrees, most within 10 of the "
                            "mirror",
                            p + 1, n, cfg->min_photos, cfg->min_photos - n);
        if (near < 2)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, NULL,
                            "page %d of the chart is in %d photographs within %g degrees of the "
                            "mirror (half angle), 2 needed: %d more there (the metal's lobe is a "
                            "few degrees wide)",
                            p + 1, near, cfg->mirror_deg, 2 - near);
        /* A close camera sees each patch at its own half angle: a photo's mirror is a spot on
         * the chart, and every patch needs two photos whose spot is on it. */
        const gp_chart_grid *grid = gp_chart_page_grid(chart, p);
        double half_patch = 0.5 * gp_chart_get_config(chart)->patch_px;
        size_t short_of = 0, first = 0;
        for (size_t j = 0; j < grid->count; j++) {
            int page;
            int32_t x, y;
            gp_chart_combination_place(chart, grid->first + j, &page, &x, &y);
            int here = 0;
            for (int i = 0; i < count; i++) {
                if (info[i].page != p)
                    continue;
                gp__fit_geom g;
                bool near_here = info[i].half_deg <= cfg->mirror_deg;
                if (info[i].close)
                    near_here = gp__fit_geom_at(&info[i], x + half_patch, y + half_patch, &g) &&
                                atan(sqrt(g.tan2)) * 180.0 / PI <= cfg->mirror_deg;
                here += near_here;
            }
            if (here < 2 && short_of++ == 0)
                first = grid->first + j;
        }
        if (short_of > 0) {
            int page;
            int32_t x, y;
            gp_chart_combination_place(chart, first, &page, &x, &y);
            double mm = 25.4 / gp_chart_get_config(chart)->dpi;
            return gp__fail(ctx, GP_ERR_BAD_INPUT, NULL,
                            "page %d of the chart: %zu patches (the first at %.0f, %.0f mm from "
                            "its top left) are within %g degrees of the mirror in fewer than 2 "
                            "photographs: a close camera sees the mirror as a spot on the chart; "
                            "shoot more with the lamp's reflection on them",
                            p + 1, short_of, (x + half_patch) * mm, (y + half_patch) * mm,
                            cfg->mirror_deg);
        }
    }
    return GP_OK;
}

/* Checks that the layout is the photographed chart's: its patches of full white ink and of
 * bare metal must look like the reference blocks of the same inks in most photos (a layout of
 * another chart samples other inks there, and nothing else would show it: each patch is still
 * uniform, and fits a lobe). */
static gp_status
check_layout(gp_ctx *ctx, const gp_chart *chart, const char *layout_name, int count,
             const gp__fit_photo_info *info, const float *mean, const double *const ref_y[2],
             const gp__fit_block_obs *blocks, size_t nblocks)
{
    size_t combos = gp_chart_combinations(chart);
    int top = gp_chart_levels(chart) - 1;
    size_t kw =
        (((size_t)top * (size_t)(top + 1) + (size_t)top) * (size_t)(top + 1) + (size_t)top) *
            (size_t)(top + 1) +
        (size_t)top;
    size_t km = kw - (size_t)top;
    const size_t ks[2] = {kw, km};
    static const char *const what[2] = {"full white ink (r=255 g=255 b=255 w=255)",
                                        "bare metal (r=255 g=255 b=255 w=0)"};
    for (int kind = 0; kind < 2; kind++) {
        int seen = 0, off = 0;
        double worst = 0;
        for (int p = 0; p < count; p++) {
            /* A close camera sees the metal's patch and its blocks at half angles apart by
             * more than the metal's lobe: only its white is compared, with the white block
             * nearest the patch (across an A4 page the white's own lobe, broad as it is,
             * brightens a quarter from one end to the other). */
            if (kind == 1 && info[p].close)
                continue;
            const float *m = mean + ((size_t)p * combos + ks[kind]) * 3;
            const double *r = ref_y[kind] + (size_t)p * 3;
            if (info[p].close) {
                int page;
                int32_t x, y;
                gp_chart_combination_place(chart, ks[kind], &page, &x, &y);
                double best = INFINITY;
                r = NULL;
                for (size_t b = 0; b < nblocks; b++) {
                    const gp__fit_block_obs *o = &blocks[b];
                    double d = hypot(o->at[0] - x, o->at[1] - y);
                    if (o->photo == p && o->kind == kind && isfinite(o->y[0]) && d < best) {
                        best = d;
                        r = o->y;
                    }
                }
                if (!r)
                    continue;
            }
            double pm = (double)m[0] + m[1] + m[2], pr = r[0] + r[1] + r[2];
            if (!isfinite(pm) || !isfinite(pr) || !(pr > 0))
                continue;
            seen++;
            double rel = fabs(pm / pr - 1.0);
            worst = rel > worst ? rel : worst;
            off += rel > LAYOUT_TOLERANCE;
        }
        if (seen > 0 && 2 * off > seen)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, layout_name,
                            "the chart's patch of %s does not look like its reference blocks in "
                            "%d of %d photographs (up to %.0f%% off): is this the layout of the "
                            "chart photographed (or, shot from close, do the photos need their "
                            "focal length)?",
                            what[kind], off, seen, 100 * worst);
    }
    return GP_OK;
}

/* Fits every combination's channels; residual[k] and used[k] out. */
static gp_status
fit_combinations(gp_ctx *ctx, const gp_chart *chart, const gp_fit_config *cfg, int count,
                 const gp__fit_photo_info *info, const double *scale, const float *mean,
                 const float *se, gp_ward *samples, float *residual, uint16_t *used)
{
    size_t combos = gp_chart_combinations(chart);
    double half_patch = 0.5 * gp_chart_get_config(chart)->patch_px;
    long n = (long)combos;
    long failed = -1;
#pragma omp parallel for schedule(dynamic, 64) num_threads(gp__threads(ctx))
    for (long kk = 0; kk < n; kk++) {
        size_t k = (size_t)kk;
        double ss = 0;
        int nobs = 0, least = count;
        /* Each photo's geometry at this patch's centre: one for all patches from a distant
         * camera, the patch's own from a close one. */
        gp__fit_geom geom[GP__FIT_MAX_PHOTOS];
        int page;
        int32_t px, py;
        gp_chart_combination_place(chart, k, &page, &px, &py);
        bool seen[GP__FIT_MAX_PHOTOS];
        for (int p = 0; p < count; p++)
            seen[p] = gp__fit_geom_at(&info[p], px + half_patch, py + half_patch, &geom[p]);
        for (int c = 0; c < 3; c++) {
            double y[GP__FIT_MAX_PHOTOS], sigma[GP__FIT_MAX_PHOTOS];
            for (int p = 0; p < count; p++) {
                size_t at = ((size_t)p * combos + k) * 3 + (size_t)c;
                double m = mean[at], e = se[at];
                if (!isfinite(m) || !seen[p]) {
                    y[p] = 0;
                    sigma[p] = INFINITY;
                    continue;
                }
                y[p] = m / scale[p];
                sigma[p] =
                    sqrt(e * e + cfg->relative_floor * cfg->relative_floor * m * m) / scale[p];
                if (!(sigma[p] > 0))
                    sigma[p] = 1e-30 + 1e-9 * fabs(y[p]);
            }
            gp__ward_channel_fit f;
            if (!gp__ward_fit_channel(geom, y, sigma, count, &f)) {
#pragma omp critical(gp_fit_failed)
                if (failed < 0 || kk < failed)
                    failed = kk;
                f.rho_d = f.rho_s = 0;
                f.alpha = 0.1;
            }
            samples[k].rho_d[c] = (float)f.rho_d;
            samples[k].rho_s[c] = (float)f.rho_s;
            samples[k].alpha[c] = (float)f.alpha;
            ss += f.rms * f.rms * f.used;
            nobs += f.used;
            least = f.used < least ? f.used : least;
        }
        residual[k] = (float)(nobs > 0 ? sqrt(ss / nobs) : 0);
        used[k] = (uint16_t)least;
    }
    if (failed >= 0) {
        char ink[48];
        ink_text(chart, (size_t)failed, ink, sizeof ink);
        return gp__fail(ctx, GP_ERR_BAD_INPUT, NULL,
                        "combination %s was sampled in fewer than 3 photographs (is the patch "
                        "out of frame or covered in some of them?)",
                        ink);
    }
    return GP_OK;
}

/* A photo with a focal length: its camera's pose from the markers' homography, checked
 * against the geometry file's camera direction, and its view model made close. */
static gp_status
place_camera(gp_ctx *ctx, const gp_chart *chart, const gp_fit_photo *ph, const gp_image *photo,
             const gp__fit_pose *pose, const gp_fit_config *cfg, gp__fit_photo_info *info,
             gp__fit_geom *geom)
{
    double f = ph->focal_px > 0 ? ph->focal_px : ph->focal_mm / ph->sensor_mm * photo->width;
    double c[3];
    if (!gp__fit_pose_from_homography(pose->h, f, 0.5 * photo->width, 0.5 * photo->height, c))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, ph->path,
                        "the markers and the focal length (%g px) give no camera pose", f);
    int32_t pw, ph_px;
    gp_chart_page_size(chart, pose->page, &pw, &ph_px);
    double diag = hypot(pw, ph_px);
    /* The print's frame: the page's y and z turned over. */
    double cam[3] = {c[0], -c[1], -c[2]};
    double d[3] = {cam[0] - 0.5 * pw, cam[1] + 0.5 * ph_px, cam[2]};
    double dist = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(cam[2] > 0) || !(dist > POSE_MIN_DIAGONALS * diag) || !(dist < POSE_MAX_DIAGONALS * diag))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, ph->path,
                        "with a focal length of %.1f px the markers put the camera %s %.3g page "
                        "diagonals from the chart: is the focal length right (in mm with the "
                        "sensor's width, or in the photo's pixels)?",
                        f, cam[2] > 0 ? "at" : "behind the print,", dist / diag);
    double v[3] = {d[0] / dist, d[1] / dist, d[2] / dist};
    double dot = v[0] * info->given[0] + v[1] * info->given[1] + v[2] * info->given[2];
    double off = acos(dot > 1 ? 1 : dot < -1 ? -1 : dot) * 180.0 / PI;
    if (off > cfg->pose_tolerance_deg)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, ph->path,
                        "the markers put the camera %.1f degrees from the geometry file's camera "
                        "direction (%.1f against %.1f degrees from the normal; at most %g): is the "
                        "focal length (%.1f px) right, and the entry this photo's?",
                        off, acos(v[2]) * 180.0 / PI, acos(info->given[2]) * 180.0 / PI,
                        cfg->pose_tolerance_deg, f);
    info->close = true;
    info->page_w = pw;
    info->page_h = ph_px;
    info->focal_px = f;
    info->pose_deg = off;
    memcpy(info->camera, cam, sizeof cam);
    memcpy(info->view, v, sizeof v);
    /* The photo's half angle: its patches' centre's, which a user aims the light at. */
    const gp_chart_grid *grid = gp_chart_page_grid(chart, pose->page);
    double patch = gp_chart_get_config(chart)->patch_px;
    if (!gp__fit_geom_at(info, grid->x + 0.5 * patch * grid->columns,
                         grid->y + 0.5 * patch * grid->rows, geom))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, ph->path,
                        "the light or the camera is not above the print (z must be > 0)");
    info->half_deg = atan(sqrt(geom->tan2)) * 180.0 / PI;
    return GP_OK;
}

/* Reads, places and samples every photo. */
static gp_status
sample_all(gp_ctx *ctx, const gp_chart *chart, const gp_fit_photo *photos, int count,
           const gp_fit_config *cfg, gp_fit_result *r, sample_job *job)
{
    int pages = gp_chart_pages(chart);
    gp__fit_page_markers *pm = gp__alloc_array(ctx, (size_t)pages, sizeof *pm);
    if (!pm)
        return GP_ERR_NOMEM;
    for (int p = 0; p < pages; p++)
        pm[p].markers = gp_chart_page_markers(chart, p, &pm[p].count);
    gp_status st = GP_OK;
    for (int i = 0; i < count && st == GP_OK; i++) {
        gp__fit_photo_info *info = &r->info[i];
        if ((st = gp__progress(ctx, "fit", (uint64_t)i, (uint64_t)count + 1)) != GP_OK)
            break;
        gp_image *photo = NULL;
        if ((st = gp_image_read(ctx, photos[i].path, &photo)) != GP_OK)
            break;
        gp__fit_pose pose;
        st = gp__fit_find_markers(ctx, photo, photos[i].path, pm, pages, cfg->min_markers, &pose);
        if (st == GP_OK && pose.rms_px > MAX_MARKER_RMS_PX)
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, photos[i].path,
                          "the %d markers found disagree by %.1f px rms (at most %.1f): markers "
                          "of another chart, or a page that is not flat?",
                          pose.markers, pose.rms_px, MAX_MARKER_RMS_PX);
        if (st == GP_OK && (photos[i].focal_px > 0 || photos[i].focal_mm > 0))
            st = place_camera(ctx, chart, &photos[i], photo, &pose, cfg, info, &job->geom[i]);
        if (st == GP_OK) {
            info->page = pose.page;
            info->markers = pose.markers;
            info->markers_on_page = pose.markers_on_page;
            info->rms_px = pose.rms_px;
            size_t off = (size_t)i * job->combinations * 3;
            job->mean = r->mean + off;
            job->se = r->se + off;
            st = sample_photo(job, photo, photos[i].path, i, &pose, info);
        }
        gp_image_destroy(photo);
    }
    gp__free(ctx, pm);
    return st;
}

void
gp_fit_config_init(gp_fit_config *config)
{
    if (config) {
        gp_fit_config d = GP_FIT_INIT;
        *config = d;
    }
}

gp_status
gp__fit_run(gp_ctx *ctx, const gp_chart *chart, const gp_fit_photo *photos, int count,
            const gp_fit_config *config, bool layout_checked, gp_fit_result **out)
{
    if (out)
        *out = NULL;
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!chart || !photos || !out)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_fit_run: bad arguments");
    if (count < 1 || count > GP_FIT_MAX_PHOTOS)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_fit_run: %d photographs (1 to %d)",
                        count, GP_FIT_MAX_PHOTOS);
    gp_fit_config cfg = GP_FIT_INIT;
    if (config && !gp__options_prefix(&cfg, config, sizeof cfg))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_fit_run: config size %zu", config->size);
    if (cfg.min_markers < 1 || cfg.min_photos < 3 || !(cfg.max_clipped >= 0) ||
        !(cfg.white_rho_d > 0) || !(cfg.relative_floor >= 0) || !(cfg.mirror_deg > 0) ||
        !(cfg.pose_tolerance_deg > 0))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_fit_run: a config field out of range");

    for (int i = 0; i < count; i++) {
        const gp_fit_photo *p = &photos[i];
        bool mm = p->focal_mm > 0 || p->sensor_mm > 0;
        if (!(p->focal_px >= 0) || !(p->focal_mm >= 0) || !(p->sensor_mm >= 0) ||
            (p->focal_px > 0 && mm) || (mm && !(p->focal_mm > 0 && p->sensor_mm > 0)) ||
            !isfinite(p->focal_px + p->focal_mm + p->sensor_mm))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, p->path,
                            "gp_fit_run: a focal length in pixels, or in mm with the sensor's "
                            "width, or none");
    }
    size_t combos = gp_chart_combinations(chart), obs_count, max_refs = 0, block_cap;
    for (int p = 0; p < gp_chart_pages(chart); p++) {
        size_t nref;
        (void)gp_chart_page_references(chart, p, &nref);
        max_refs = nref > max_refs ? nref : max_refs;
    }
    if (!gp__size_mul3((size_t)count, combos, 3, &obs_count) ||
        !gp__size_mul((size_t)count, max_refs + 1, &block_cap))
        return gp__fail(ctx, GP_ERR_LIMIT, NULL, "fit: too many observations");
    gp_fit_result *r = gp__calloc_array(ctx, 1, sizeof *r);
    if (!r)
        return GP_ERR_NOMEM;
    r->ctx = ctx;
    r->photos = count;
    r->combinations = combos;
    r->config = cfg;
    int threads = gp__threads(ctx);
    gp__fit_scratch *scratch = gp__calloc_array(ctx, (size_t)threads, sizeof *scratch);
    double *refs = gp__alloc_array(ctx, (size_t)count * 12, sizeof *refs);
    double *scale = gp__alloc_array(ctx, (size_t)count, sizeof *scale);
    gp__fit_geom *geom = gp__alloc_array(ctx, (size_t)count, sizeof *geom);
    r->info = gp__calloc_array(ctx, (size_t)count, sizeof *r->info);
    r->mean = gp__alloc_array(ctx, obs_count, sizeof *r->mean);
    r->se = gp__alloc_array(ctx, obs_count, sizeof *r->se);
    r->residual = gp__alloc_array(ctx, combos, sizeof *r->residual);
    r->used = gp__alloc_array(ctx, combos, sizeof *r->used);
    gp__fit_block_obs *blocks = gp__alloc_array(ctx, block_cap, sizeof *blocks);
    r->mm_per_px = 25.4 / gp_chart_get_config(chart)->dpi;
    const char *sep = gp__chart_separation(chart);
    bool sep_ok = !sep || (r->separation = gp__strdup(ctx, sep)) != NULL;
    gp_status st = GP_OK;
    if (!scratch || !refs || !scale || !geom || !r->info || !r->mean || !r->se || !r->residual ||
        !r->used || !blocks || !sep_ok) {
        st = GP_ERR_NOMEM;
        goto done;
    }
    for (int t = 0; t < threads; t++) {
        for (int c = 0; c < 3; c++)
            if (!(scratch[t].v[c] = gp__alloc_array(ctx, SCRATCH_PIXELS, sizeof(double)))) {
                st = GP_ERR_NOMEM;
                goto done;
            }
        scratch[t].capacity = SCRATCH_PIXELS;
    }
    for (size_t i = 0; i < obs_count; i++)
        r->mean[i] = r->se[i] = NAN;
    for (int i = 0; i < count; i++) {
        gp__fit_photo_info *info = &r->info[i];
        info->page = -1;
        if (!(info->path = gp__strdup(ctx, photos[i].path))) {
            st = GP_ERR_NOMEM;
            goto done;
        }
        if (!unit(photos[i].light, info->light) || !unit(photos[i].view, info->view) ||
            !gp__fit_geom_from(info->light, info->view, &geom[i])) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, photos[i].path,
                          "the light or the camera is not above the print (z must be > 0)");
            goto done;
        }
        memcpy(info->given, info->view, sizeof info->given);
        info->half_deg = atan(sqrt(geom[i].tan2)) * 180.0 / PI;
    }

    sample_job job = {ctx,
                      chart,
                      &cfg,
                      combos,
                      NULL,
                      NULL,
                      {refs, refs + 3 * (size_t)count},
                      {refs + 6 * (size_t)count, refs + 9 * (size_t)count},
                      scratch,
                      threads,
                      blocks,
                      0,
                      block_cap,
                      geom};
    if ((st = sample_all(ctx, chart, photos, count, &cfg, r, &job)) != GP_OK)
        goto done;
    if ((st = check_coverage(ctx, chart, &cfg, r->info, count)) != GP_OK)
        goto done;
    if (layout_checked &&
        (st = check_layout(ctx, chart, cfg.layout_name, count, r->info, r->mean,
                           (const double *const *)job.ref_y, blocks, job.nblocks)) != GP_OK)
        goto done;

    const char *names[GP_FIT_MAX_PHOTOS];
    for (int i = 0; i < count; i++)
        names[i] = photos[i].path;
    gp__fit_reference_obs white = {job.ref_y[0], job.ref_s[0]};
    gp__fit_reference_obs metal = {job.ref_y[1], job.ref_s[1]};
    /* A distant camera sees every block of a kind alike, and their means are the references'
     * observations; a close one sees each block from its own direction. */
    bool any_close = false;
    for (int i = 0; i < count; i++)
        any_close = any_close || r->info[i].close;
    if ((st = gp__fit_scales(ctx, geom, count, &white, &metal, blocks, any_close ? job.nblocks : 0,
                             names, scale, &r->white, &r->metal)) != GP_OK)
        goto done;

    /* The gamut's unit: the white reference's mean rho_d becomes cfg.white_rho_d. A common
     * scale of every albedo scales every appearance and its normalizer alike, so this changes
     * no normalized appearance (gp_normalize); it only makes the file readable. */
    double wd = (r->white.rho_d[0] + r->white.rho_d[1] + r->white.rho_d[2]) / 3.0;
    double u = wd > 0 ? cfg.white_rho_d / wd : 1.0;
    for (int i = 0; i < count; i++)
        scale[i] /= u;
    for (int c = 0; c < 3; c++) {
        r->white.rho_d[c] = (float)(r->white.rho_d[c] * u);
        r->white.rho_s[c] = (float)(r->white.rho_s[c] * u);
        r->metal.rho_d[c] = (float)(r->metal.rho_d[c] * u);
        r->metal.rho_s[c] = (float)(r->metal.rho_s[c] * u);
    }
    for (int i = 0; i < count; i++)
        r->info[i].scale = scale[i];

    gp_gamut_levels levels;
    memset(&levels, 0, sizeof levels);
    int nl = gp_chart_levels(chart);
    for (int c = 0; c < 4; c++) {
        levels.count[c] = nl;
        for (int i = 0; i < nl; i++)
            levels.value[c][i] = gp_chart_level_value(chart, i);
    }
    if ((st = gp_gamut_create(ctx, &levels, &r->gamut)) != GP_OK)
        goto done;
    if ((st = gp__progress(ctx, "fit", (uint64_t)count, (uint64_t)count + 1)) != GP_OK)
        goto done;
    st = fit_combinations(ctx, chart, &cfg, count, r->info, scale, r->mean, r->se,
                          gp_gamut_samples(r->gamut), r->residual, r->used);
    for (int i = 0; i < count; i++)
        r->clipped += r->info[i].clipped;
    if (st == GP_OK)
        st = gp__progress(ctx, "fit", (uint64_t)count + 1, (uint64_t)count + 1);
done:
    if (scratch)
        for (int t = 0; t < threads; t++)
            for (int c = 0; c < 3; c++)
                gp__free(ctx, scratch[t].v[c]);
    gp__free(ctx, scratch);
    gp__free(ctx, refs);
    gp__free(ctx, scale);
    gp__free(ctx, geom);
    gp__free(ctx, blocks);
    if (st != GP_OK) {
        if (st == GP_ERR_NOMEM && !*gp_ctx_last_error(ctx))
            gp__fail(ctx, GP_ERR_NOMEM, NULL, "fit: out of memory");
        gp_fit_result_destroy(r);
        return st;
    }
    /* The samples are the report's no more: free them now. */
    gp__free(ctx, r->mean);
    gp__free(ctx, r->se);
    r->mean = r->se = NULL;
    *out = r;
    return GP_OK;
}

gp_status
gp_fit_run(gp_ctx *ctx, const gp_chart *chart, const gp_fit_photo *photos, int count,
           const gp_fit_config *config, gp_fit_result **out)
{
    return gp__fit_run(ctx, chart, photos, count, config, true, out);
}

void
gp_fit_result_destroy(gp_fit_result *r)
{
    if (!r)
        return;
    gp_ctx *ctx = r->ctx;
    if (r->info)
        for (int i = 0; i < r->photos; i++)
            gp__free(ctx, r->info[i].path);
    gp__free(ctx, r->info);
    gp__free(ctx, r->mean);
    gp__free(ctx, r->se);
    gp__free(ctx, r->residual);
    gp__free(ctx, r->used);
    gp__free(ctx, r->separation);
    gp_gamut_destroy(r->gamut);
    gp__free(ctx, r);
}

const gp_gamut *
gp_fit_result_gamut(const gp_fit_result *r)
{
    return r ? r->gamut : NULL;
}

double
gp_fit_result_residual(const gp_fit_result *r, size_t k)
{
    return r && k < r->combinations ? r->residual[k] : NAN;
}

double
gp_fit_result_scale(const gp_fit_result *r, int i)
{
    return r && i >= 0 && i < r->photos ? r->info[i].scale : NAN;
}

uint64_t
gp_fit_result_clipped(const gp_fit_result *r)
{
    return r ? r->clipped : 0;
}
