/* SPDX-License-Identifier: MIT */
/*
 * The optimization: the paper's method against a plain per-pixel implementation written here,
 * our method against the paper's on real photographs, the fast colour table against the exact
 * solve, the nearest-neighbour index against brute force, the realized model against
 * gp_gamut_blend, the exposure fit against a dense scan, odd inputs and failures.
 */
#include "gptest.h"
#include "optimize/srgb_table.h"
#include "optimize/model.h"
#include "optimize/nearest.h"
#include "optimize/targets.h"
#include "image/image.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A gamut of the virtual press and its table under the default viewing with `frames`. */
static void
setup_normalized(gp_ctx *ctx, int levels, int frames, gp_normalize normalize, gp_gamut **g,
                 gp_appearance **a)
{
    GPT_OK(gp_gamut_virtual(ctx, NULL, levels, g));
    gp_viewing_config vc = GP_VIEWING_INIT;
    vc.frames = frames;
    vc.normalize = normalize;
    if (normalize == GP_NORMALIZE_WHITE)
        GPT_OK(gp_viewing_fit_gamut(ctx, &vc, *g));
    gp_viewing *v;
    GPT_OK(gp_viewing_create(ctx, &vc, &v));
    GPT_OK(gp_appearance_compute(ctx, *g, v, a));
    gp_viewing_destroy(v);
}

/* The default viewing, as print makes it: white-adapted, the first frame fitted to the gamut. */
static void
setup(gp_ctx *ctx, int levels, int frames, gp_gamut **g, gp_appearance **a)
{
    setup_normalized(ctx, levels, frames, GP_NORMALIZE_WHITE, g, a);
}

/* Either method with its own default start: the sweep for ours, the paper's exposures for the
 * paper's; `init` >= 0 overrides it. */
static gp_solution *
run_init(gp_ctx *ctx, const gp_image *img, const gp_gamut *g, const gp_appearance *a, gp_method m,
         int exact, int iterations, int init)
{
    gp_optimize_config c = GP_OPTIMIZE_INIT;
    c.method = m;
    c.init = init >= 0 ? (gp_init_rule)init : (m == GP_METHOD_PAPER ? GP_INIT_MINMAX : c.init);
    c.exact = exact;
    c.iterations = iterations;
    gp_solution *s = NULL;
    GPT_OK(gp_optimize(ctx, img, g, a, &c, &s));
    return s;
}

static gp_solution *
run(gp_ctx *ctx, const gp_image *img, const gp_gamut *g, const gp_appearance *a, gp_method m,
    int exact, int iterations)
{
    return run_init(ctx, img, g, a, m, exact, iterations, -1);
}

/* ---- the reference: the paper's method written out pixel by pixel, in double ---- */

/* The minimum-norm least-squares solution of min |B x - y| (B: n columns of m values) by the
 * one-sided Jacobi SVD of B, singular values below 1e-5 of the largest dropped: the definition
 * of the paper's weights when the 5 nearest samples are linearly dependent, computed here a
 * different way than the library (which diagonalizes the normal equations). */
static void
svd_lstsq(int n, int m, const double *B, const double *y, double *x)
{
    double U[5 * 60], V[25];
    memcpy(U, B, sizeof(double) * (size_t)(n * m));
    for (int i = 0; i < n * n; i++)
        V[i] = (i % (n + 1)) == 0;
    for (int sweep = 0; sweep < 80; sweep++) {
        double off = 0;
        for (int p = 0; p < n; p++)
            for (int q = p + 1; q < n; q++) {
                double a = 0, b = 0, c = 0;
                for (int d = 0; d < m; d++) {
                    a += U[p * m + d] * U[p * m + d];
                    b += U[q * m + d] * U[q * m + d];
                    c += U[p * m + d] * U[q * m + d];
                }
                if (c == 0 || fabs(c) <= 1e-300)
                    continue;
                off = fmax(off, fabs(c) / sqrt(a * b + 1e-300));
                double zeta = (b - a) / (2 * c);
                double t = (zeta >= 0 ? 1 : -1) / (fabs(zeta) + sqrt(1 + zeta * zeta));
                double cs = 1 / sqrt(1 + t * t), sn = cs * t;
                for (int d = 0; d < m; d++) {
                    double up = U[p * m + d], uq = U[q * m + d];
                    U[p * m + d] = cs * up - sn * uq;
                    U[q * m + d] = sn * up + cs * uq;
                }
                for (int d = 0; d < n; d++) {
                    double vp = V[d * n + p], vq = V[d * n + q];
                    V[d * n + p] = cs * vp - sn * vq;
                    V[d * n + q] = sn * vp + cs * vq;
                }
            }
        if (off < 1e-15)
            break;
    }
    double sig[5], smax = 0;
    for (int j = 0; j < n; j++) {
        double s2 = 0;
        for (int d = 0; d < m; d++)
            s2 += U[j * m + d] * U[j * m + d];
        sig[j] = sqrt(s2);
        smax = fmax(smax, sig[j]);
    }
    for (int i = 0; i < n; i++)
        x[i] = 0;
    for (int j = 0; j < n; j++) {
        if (!(sig[j] > 1e-5 * smax))
            continue;
        double uy = 0;
        for (int d = 0; d < m; d++)
            uy += U[j * m + d] * y[d];
        uy /= sig[j] * sig[j]; /* U's column is u_j sigma_j */
        for (int i = 0; i < n; i++)
            x[i] += V[i * n + j] * uy;
    }
}

typedef struct reference {
    double s[GP__MAX_FRAMES];
    double rmse;
    uint8_t *q;
} reference;

static void
paper_reference(const gp_image *img, const gp_gamut *g, const gp_appearance *app, int cap,
                reference *out)
{
    int frames = gp_appearance_frames(app), dims = 3 * frames;
    size_t K = gp_appearance_samples(app);
    const float *tab = gp_appearance_table(app);
    const gp_gamut_levels *lv = gp_gamut_get_levels(g);
    size_t n = (size_t)gp_image_width(img) * (size_t)gp_image_height(img);
    const float *px = gp_image_pixels_const(img);
    gp_image_stats st = GP_IMAGE_STATS_INIT;
    GPT_OK(gp_image_compute_stats(img, &st));
    double key = st.key, s[GP__MAX_FRAMES], best_s[GP__MAX_FRAMES];
    double s_min = log2(0.1 * key / st.y_min_nonzero), s_max = log2(0.9 * key / st.y_max);
    for (int t = 0; t < frames; t++)
        s[t] = s_min + (double)t / (frames - 1) * (s_max - s_min);
    uint8_t *q = calloc(n, 4), *best_q = calloc(n, 4);
    double *real = calloc(n * (size_t)dims, sizeof(double));
    GPT_REQUIRE(q && best_q && real);
    double prev = DBL_MAX, best = DBL_MAX;
    for (int it = 0; it < cap; it++) {
        for (size_t x = 0; x < n; x++) {
            double y[3 * GP__MAX_FRAMES];
            for (int t = 0; t < frames; t++)
                for (int c = 0; c < 3; c++)
                    y[t * 3 + c] = fmin(exp2(s[t]) * px[x * 3 + (size_t)c] / key, 1.0);
            /* the 5 nearest samples, brute force (ties: the lower index) */
            size_t nb[5];
            double nd[5];
            int found = 0;
            for (size_t k = 0; k < K; k++) {
                double d2 = 0;
                for (int d = 0; d < dims; d++) {
                    double v = tab[k * (size_t)dims + (size_t)d] - y[d];
                    d2 += v * v;
                }
                if (found == 5 && d2 >= nd[4])
                    continue;
                int j = found < 5 ? found++ : 4;
                while (j > 0 && nd[j - 1] > d2) {
                    nd[j] = nd[j - 1];
                    nb[j] = nb[j - 1];
                    j--;
                }
                nd[j] = d2;
                nb[j] = k;
            }
            double B[5 * 60], w[5];
            for (int i = 0; i < 5; i++)
                for (int d = 0; d < dims; d++)
                    B[i * dims + d] = tab[nb[i] * (size_t)dims + (size_t)d];
            svd_lstsq(5, dims, B, y, w);
            for (int c = 0; c < 4; c++) {
                double v = 0;
                for (int i = 0; i < 5; i++) {
                    float ink[4];
                    gp_gamut_sample_ink(g, nb[i], ink);
                    v += w[i] * ink[c];
                }
                double lo = lv->value[c][0], hi = lv->value[c][lv->count[c] - 1];
                v = fmin(fmax(v, lo), hi);
                q[x * 4 + (size_t)c] = (uint8_t)floor(v + 0.5);
            }
            gpt_realize(g, app, q + x * 4, real + x * (size_t)dims);
        }
        /* Eq. 7 */
        for (int t = 0; t < frames; t++) {
            double sum = 0, cnt = 0;
            for (size_t x = 0; x < n; x++)
                for (int c = 0; c < 3; c++) {
                    double h = px[x * 3 + (size_t)c] / key;
                    if (h > 0) {
                        sum += real[x * (size_t)dims + (size_t)t * 3 + (size_t)c] / h;
                        cnt += 1;
                    }
                }
            if (cnt > 0 && sum > 0)
                s[t] = log2(sum / cnt);
        }
        double obj = 0;
        for (size_t x = 0; x < n; x++)
            for (int t = 0; t < frames; t++)
                for (int c = 0; c < 3; c++) {
                    double v = real[x * (size_t)dims + (size_t)t * 3 + (size_t)c] -
                               fmin(exp2(s[t]) * px[x * 3 + (size_t)c] / key, 1.0);
                    obj += v * v;
                }
        if (obj < best) {
            best = obj;
            memcpy(best_q, q, n * 4);
            memcpy(best_s, s, sizeof s);
        }
        if (obj >= prev)
            break;
        prev = obj;
    }
    /* the measure on the kept state */
    double sq = 0;
    for (size_t x = 0; x < n; x++) {
        double a[3 * GP__MAX_FRAMES];
        gpt_realize(g, app, best_q + x * 4, a);
        for (int t = 0; t < frames; t++)
            for (int c = 0; c < 3; c++) {
                double v = a[t * 3 + c] - fmin(exp2(best_s[t]) * px[x * 3 + (size_t)c] / key, 1.0);
                sq += v * v;
            }
    }
    out->rmse = sqrt(sq / (3.0 * (double)n * frames));
    memcpy(out->s, best_s, sizeof best_s);
    out->q = best_q;
    free(q);
    free(real);
}

GP_TEST(paper_matches_reference)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "courtyard", 24, 12);
    gp_gamut *g;
    gp_appearance *a;
    setup(ctx, 6, 20, &g, &a);
    gp_solution *s = run(ctx, img, g, a, GP_METHOD_PAPER, 1, 8);
    reference ref;
    paper_reference(img, g, a, 8, &ref);
    const double *e = gp_solution_exposures(s);
    for (int t = 0; t < 20; t++)
        GPT_NEAR(e[t], ref.s[t], 1e-6);
    GPT_NEAR(gp_solution_metrics(s)->rmse, ref.rmse, 1e-6);
    const uint8_t *q = gp_inkmap_data_const(gp_solution_inkmap(s));
    size_t same = 0, n = 24 * 12;
    for (size_t i = 0; i < n * 4; i++)
        same += q[i] == ref.q[i];
    GPT_CHECK_MSG(same == n * 4, "%zu of %zu ink values equal", same, n * 4);
    GPT_CHECK(gp_solution_iteration_count(s) >= 2);
    free(ref.q);
    gp_solution_destroy(s);
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(nearest_recall)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "forest", 64, 32);
    gp_gamut *g;
    gp_appearance *a;
    setup(ctx, 16, 20, &g, &a);
    int dims = 60;
    size_t K = gp_appearance_samples(a);
    const float *tab = gp_appearance_table(a);
    gp__nn *nn;
    GPT_OK(gp__nn_build(ctx, tab, K, dims, &nn));
    double s[20], key;
    GPT_OK(gp_exposures_initial(ctx, img, 20, GP_INIT_MINMAX, 1, s, &key));
    double u[20];
    const float *px = gp_image_pixels_const(img);
    int hits = 0, total = 0;
    for (int shift = 0; shift < 2; shift++) {
        /* the initial targets, and darker ones as the paper's iteration makes them */
        for (int t = 0; t < 20; t++)
            u[t] = exp2(s[t] - 2.0 * shift);
        for (int q = 0; q < 100; q++) {
            size_t x = (size_t)q * 20 + 7;
            float h[3], y[60];
            for (int c = 0; c < 3; c++)
                h[c] = (float)(px[x * 3 + (size_t)c] / key);
            gp__targets(h, u, 20, y);
            uint32_t idx[5];
            GPT_REQUIRE(gp__nn_query(nn, y, 5, idx, NULL) == 5);
            double bd[5];
            uint32_t bi[5];
            int nf = 0;
            for (size_t k = 0; k < K; k++) {
                double d2 = 0;
                for (int d = 0; d < dims; d++) {
                    double v = (double)tab[k * 60 + (size_t)d] - y[d];
                    d2 += v * v;
                }
                if (nf == 5 && d2 >= bd[4])
                    continue;
                int j = nf < 5 ? nf++ : 4;
                while (j > 0 && bd[j - 1] > d2) {
                    bd[j] = bd[j - 1];
                    bi[j] = bi[j - 1];
                    j--;
                }
                bd[j] = d2;
                bi[j] = (uint32_t)k;
            }
            for (int i = 0; i < 5; i++) {
                bool in = false;
                for (int j = 0; j < 5; j++)
                    in = in || idx[j] == bi[i];
                hits += in;
                total++;
            }
        }
    }
    double recall = (double)hits / total;
    GPT_CHECK_MSG(recall >= 0.99, "recall@5 %.4f", recall);
    gp__nn_destroy(nn);
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* The criterion of ours: ours has the lower rmse, a span at least as large and an inversion
 * rate no higher than the paper's method on the same image, gamut and viewing. */
static void
check_beats(const char *name, const gp_solution *ours, const gp_solution *paper)
{
    const gp_metrics *mo = gp_solution_metrics(ours), *mp = gp_solution_metrics(paper);
    GPT_CHECK_MSG(mo->rmse < mp->rmse, "%s: rmse %g vs the paper's %g", name, mo->rmse, mp->rmse);
    GPT_CHECK_MSG(mo->exposure_span_stops >= mp->exposure_span_stops,
                  "%s: span %g vs the paper's %g", name, mo->exposure_span_stops,
                  mp->exposure_span_stops);
    GPT_CHECK_MSG(mo->inversion_rate <= mp->inversion_rate, "%s: inversions %g vs the paper's %g",
                  name, mo->inversion_rate, mp->inversion_rate);
}

/* Our method's fitted schedule (--init minmax: the schedule fitted between ends that move
 * together, inks by Eq. 1) against the paper's, on Eq. 1 and its kin. */
GP_TEST(fitted_schedule_beats_paper)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    gp_appearance *a;
    setup_normalized(ctx, 16, 20, GP_NORMALIZE_GLOBAL, &g, &a);
    const char *names[3] = {"city", "forest", "night"};
    for (int i = 0; i < 3; i++) {
        gp_image *img = gpt_real_image(ctx, names[i], 96, 48);
        gp_solution *ours = run_init(ctx, img, g, a, GP_METHOD_DEFAULT, 0, 10, GP_INIT_MINMAX);
        gp_solution *paper = run(ctx, img, g, a, GP_METHOD_PAPER, 0, 10);
        check_beats(names[i], ours, paper);
        /* our schedule: the initial span kept, the ends within 2 stops of the initial ones,
         * monotone between */
        double s0[20];
        GPT_OK(gp_exposures_initial(ctx, img, 20, GP_INIT_MINMAX, 1, s0, NULL));
        const double *e = gp_solution_exposures(ours);
        GPT_NEAR(e[0] - e[19], s0[0] - s0[19], 1e-9);
        GPT_CHECK(fabs(e[0] - s0[0]) <= 2 + 1e-9);
        for (int t = 1; t < 20; t++)
            GPT_CHECK(e[t] <= e[t - 1]);
        /* Eq. 1 never rises under our steps */
        for (int k = 1; k < gp_solution_iteration_count(ours); k++) {
            gp_iteration p = GP_ITERATION_INIT, c = GP_ITERATION_INIT;
            GPT_OK(gp_solution_iteration(ours, k - 1, &p));
            GPT_OK(gp_solution_iteration(ours, k, &c));
            GPT_CHECK(c.objective <= p.objective);
        }
        gp_solution_destroy(ours);
        gp_solution_destroy(paper);
        gp_image_destroy(img);
    }
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

/* The criterion where it is judged: full-size photographs (no resampling, which
 * smooths the image and changes which neighbours differ by more than 5%), the CLI's default
 * gamut and viewing, both methods with their default settings. Ours must have the lower rmse,
 * a span at least as large and an inversion rate no higher on each of three photographs
 * (docs/method.md, "Ours vs the paper's at full size", has all eight). */
GP_TEST(fitted_schedule_beats_paper_full_size)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    gp_appearance *a;
    setup_normalized(ctx, 16, 20, GP_NORMALIZE_GLOBAL, &g, &a);
    /* sunrise: its inversion rate was within a fifth of the paper's before the order repair
     * (docs/method.md, "Inversions") */
    const char *names[4] = {"city", "night", "studio", "sunrise"};
    for (int i = 0; i < 4; i++) {
        char rel[64];
        snprintf(rel, sizeof rel, "hdri/%s.exr", names[i]);
        gp_image *img;
        GPT_OK(gp_image_read(ctx, gpt_data(rel), &img));
        gp_solution *ours = NULL, *paper = NULL;
        gp_optimize_config c = GP_OPTIMIZE_INIT;
        c.init = GP_INIT_MINMAX;
        GPT_OK(gp_optimize(ctx, img, g, a, &c, &ours));
        c.method = GP_METHOD_PAPER;
        GPT_OK(gp_optimize(ctx, img, g, a, &c, &paper));
        check_beats(names[i], ours, paper);
        const gp_metrics *mo = gp_solution_metrics(ours);
        /* the measures are those of the printed 8-bit inks: re-evaluating the ink map with
         * the same exposures gives the same numbers */
        gp_solution *ev = NULL;
        GPT_OK(gp_evaluate(ctx, img, g, a, gp_solution_inkmap(ours), gp_solution_exposures(ours),
                           &ev));
        GPT_NEAR(gp_solution_metrics(ev)->rmse, mo->rmse, 1e-12);
        GPT_NEAR(gp_solution_metrics(ev)->inversion_rate, mo->inversion_rate, 1e-12);
        gp_solution_destroy(ev);
        gp_solution_destroy(ours);
        gp_solution_destroy(paper);
        gp_image_destroy(img);
    }
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

/* The sweep (docs/seen.md), ours by default, against the paper's method as written, on the
 * measures as seen: a higher median SSIM, a coverage no lower, every frame its own exposure. */
GP_TEST(sweep_beats_paper_as_seen)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    gp_appearance *a;
    setup(ctx, 16, 20, &g, &a);
    const char *names[3] = {"city", "forest", "night"};
    for (int i = 0; i < 3; i++) {
        gp_image *img = gpt_real_image(ctx, names[i], 256, 128);
        gp_solution *ours = run(ctx, img, g, a, GP_METHOD_DEFAULT, 0, 10);
        gp_solution *paper = run(ctx, img, g, a, GP_METHOD_PAPER, 0, 10);
        const gp_seen *so = &gp_solution_metrics(ours)->seen;
        const gp_seen *sp = &gp_solution_metrics(paper)->seen;
        GPT_CHECK_MSG(so->median_ssim > sp->median_ssim, "%s: median SSIM %g vs the paper's %g",
                      names[i], so->median_ssim, sp->median_ssim);
        GPT_CHECK_MSG(so->coverage >= sp->coverage, "%s: coverage %g vs the paper's %g", names[i],
                      so->coverage, sp->coverage);
        GPT_CHECK(so->monotone && so->distinct_exposures == 20);
        /* the schedule: the sweep's ends held, frames at least GP__SWEEP_GAP apart */
        double s0[20];
        GPT_OK(gp_exposures_initial(ctx, img, 20, GP_INIT_SWEEP, 1, s0, NULL));
        const double *e = gp_solution_exposures(ours);
        GPT_NEAR(e[0], s0[0], 1e-9);
        GPT_NEAR(e[19], s0[19], 1e-9);
        for (int t = 1; t < 20; t++)
            GPT_CHECK(e[t - 1] - e[t] >= GP__SWEEP_GAP - 1e-9);
        gp_solution_destroy(ours);
        gp_solution_destroy(paper);
        gp_image_destroy(img);
    }
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

/* inversion_rate (docs/design.md, "Measures"): of the 4-neighbour pairs whose HDR luminances differ
 * by more than 5%, the fraction of (pair, frame) whose print luminance order is strictly opposite;
 * a tie in the print is no contradiction. Two pixels, the expected count derived here from the
 * realized luminances of the two inks, frame by frame. */
GP_TEST(inversions_strict)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    gp_appearance *a;
    setup(ctx, 6, 4, &g, &a);
    gp__model m;
    GPT_OK(gp__model_init(ctx, g, a, &m));
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 2, 1, &img));
    float *px = gp_image_pixels(img);
    for (int c = 0; c < 3; c++) {
        px[c] = 0.1f;
        px[3 + c] = 0.2f; /* the right pixel is the brighter */
    }
    gp_inkmap *im;
    GPT_OK(gp_inkmap_create(ctx, 2, 1, &im));
    uint8_t *d = gp_inkmap_data(im);
    const uint8_t inks[3][4] = {{255, 255, 255, 0}, {255, 255, 255, 255}, {40, 200, 90, 128}};
    double s[4] = {2, 1, 0, -1};
    int inverted_cases = 0;
    for (int left = 0; left < 3; left++)
        for (int right = 0; right < 3; right++) {
            memcpy(d, inks[left], 4);
            memcpy(d + 4, inks[right], 4);
            float la[12], lb[12];
            gp__model_eval_u8(&m, inks[left], la);
            gp__model_eval_u8(&m, inks[right], lb);
            int expect = 0;
            for (int t = 0; t < 4; t++)
                expect += gp_luminance(la + 3 * t) > gp_luminance(lb + 3 * t);
            gp_solution *ev = NULL;
            GPT_OK(gp_evaluate(ctx, img, g, a, im, s, &ev));
            double rate = gp_solution_metrics(ev)->inversion_rate;
            GPT_NEAR(rate, expect / 4.0, 1e-12);
            inverted_cases += expect > 0;
            if (left == right)
                GPT_CHECK(rate == 0); /* the same ink: a tie in every frame */
            gp_solution_destroy(ev);
        }
    GPT_CHECK(inverted_cases > 0); /* the pairs tried include real inversions */
    gp_inkmap_destroy(im);
    gp_image_destroy(img);
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(fast_matches_exact)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    gp_appearance *a;
    setup(ctx, 16, 20, &g, &a);
    const char *names[3] = {"courtyard", "sunset", "interior"};
    for (int i = 0; i < 3; i++) {
        gp_image *img = gpt_real_image(ctx, names[i], 96, 48);
        gp_solution *exact = run(ctx, img, g, a, GP_METHOD_DEFAULT, 1, 10);
        gp_solution *fast = run(ctx, img, g, a, GP_METHOD_DEFAULT, 0, 10);
        double re = gp_solution_metrics(exact)->rmse, rf = gp_solution_metrics(fast)->rmse;
        double se = gp_solution_metrics(exact)->seen.median_ssim;
        double sf = gp_solution_metrics(fast)->seen.median_ssim;
        fprintf(stderr, "%s: rmse fast %.6f exact %.6f; median SSIM fast %.4f exact %.4f\n",
                names[i], rf, re, sf, se);
        /* measured with the sweep's inks chosen for Eq. 1: interior 0.0611 against 0.0595
         * (2.7%), courtyard 0.4%, sunset 0.4% */
        GPT_CHECK_MSG(fabs(rf - re) <= 0.03 * re, "%s: fast rmse %g, exact %g", names[i], rf, re);
        GPT_CHECK_MSG(fabs(sf - se) <= 0.01, "%s: fast median SSIM %g, exact %g", names[i], sf, se);
        gp_solution_destroy(exact);
        gp_solution_destroy(fast);
        gp_image_destroy(img);
    }
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(model_matches_blend)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    gp_appearance *a;
    setup(ctx, 5, 4, &g, &a);
    gp__model m;
    GPT_OK(gp__model_init(ctx, g, a, &m));
    srand(7);
    for (int trial = 0; trial < 200; trial++) {
        float ink[4];
        uint8_t q[4];
        for (int c = 0; c < 4; c++) {
            q[c] = (uint8_t)(rand() % 256);
            ink[c] = q[c];
        }
        float out[12], jac[48];
        double ref[12];
        gp__model_eval(&m, ink, out, jac);
        gpt_realize(g, a, q, ref);
        for (int d = 0; d < 12; d++)
            GPT_NEAR(out[d], ref[d], 1e-5);
        /* the Jacobian against central differences inside the cell */
        for (int c = 0; c < 4; c++) {
            float lo[4], hi[4], ol[12], oh[12];
            memcpy(lo, ink, sizeof lo);
            memcpy(hi, ink, sizeof hi);
            float base = fminf(floorf(ink[c] / 63.75f), 3.0f) * 63.75f;
            float mid = base + 30.0f;
            lo[c] = mid - 0.5f;
            hi[c] = mid + 0.5f;
            gp__model_eval(&m, lo, ol, NULL);
            gp__model_eval(&m, hi, oh, NULL);
            float mc[4];
            memcpy(mc, ink, sizeof mc);
            mc[c] = mid;
            float o2[12], j2[48];
            gp__model_eval(&m, mc, o2, j2);
            /* except where the step crosses the glare's clip at 1, which has no derivative
             * (near the mirror, where the fitted first frame is, it falls inside cells) */
            for (int d = 0; d < 12; d++)
                if ((ol[d] < 1.0f) == (oh[d] < 1.0f))
                    GPT_NEAR(j2[c * 12 + d], oh[d] - ol[d], 1e-4);
        }
    }
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

/* The optimizer's table-driven sRGB encoding against the formula in double, over every 7th
 * float from 2^-12 to 1.25, and its edges. */
GP_TEST(srgb_table_bounded)
{
    gp__srgb_table *tab = malloc(sizeof *tab);
    GPT_REQUIRE(tab != NULL);
    gp__srgb_table_init(tab);
    double worst = 0, worst_slope = 0, worst_slope_above = 0;
    for (uint32_t b = 0x39800000u; b <= 0x3FA00000u; b += 7) {
        float x, slope;
        memcpy(&x, &b, sizeof x);
        double xd = x, exact, dexact;
        if (xd <= 0.0031308) {
            exact = 12.92 * xd;
            dexact = 12.92;
        } else if (xd >= 1) {
            exact = 1;
            dexact = 0;
        } else {
            exact = 1.055 * pow(xd, 1 / 2.4) - 0.055;
            dexact = 1.055 / 2.4 * pow(xd, 1 / 2.4 - 1);
        }
        double v = gp__srgb_fast_slope(tab, x, &slope);
        GPT_CHECK(v == (double)gp__srgb_fast(tab, x));
        worst = fmax(worst, fabs(v - exact));
        if (xd >= 1 || xd <= 0.0031308) {
            GPT_CHECK(slope == (float)dexact);
        } else {
            double rel = fabs(slope - dexact) / dexact;
            worst_slope = fmax(worst_slope, rel);
            if (xd > 0.0035)
                worst_slope_above = fmax(worst_slope_above, rel);
        }
    }
    GPT_CHECK_MSG(worst < 2e-6, "worst error %g", worst);
    GPT_CHECK_MSG(worst_slope < 0.02, "worst slope %g", worst_slope);
    GPT_CHECK_MSG(worst_slope_above < 0.003, "worst slope above the toe %g", worst_slope_above);
    /* the edges: clamped as gp_srgb_encode, the toe's slope at 0, none past the ends */
    float slope = -1;
    GPT_CHECK(gp__srgb_fast_slope(tab, -0.5f, &slope) == 0.0f && slope == 0.0f);
    GPT_CHECK(gp__srgb_fast_slope(tab, 0.0f, &slope) == 0.0f && slope == 12.92f);
    GPT_CHECK(gp__srgb_fast_slope(tab, 1.0f, &slope) == 1.0f && slope == 0.0f);
    GPT_CHECK(gp__srgb_fast_slope(tab, 7.0f, &slope) == 1.0f && slope == 0.0f);
    GPT_CHECK(gp__srgb_fast_slope(tab, nanf(""), &slope) == 0.0f && slope == 0.0f);
    GPT_NEAR(gp__srgb_fast(tab, 0.18f), gp_srgb_encode(0.18f), 2e-6);
    free(tab);
}

/* The 16 roundings from one shared blend against each evaluated on its own: on a gamut whose
 * levels are whole inks (the shared blend) and on one whose are not (the fallback). */
GP_TEST(model_box_matches_each)
{
    gp_ctx *ctx = gpt_ctx();
    for (int levels = 4; levels <= 5; levels++) {
        gp_gamut *g;
        gp_appearance *a;
        setup(ctx, levels, 3, &g, &a);
        gp__model m;
        GPT_OK(gp__model_init(ctx, g, a, &m));
        float box[32 * 9], one[9];
        srand(13);
        for (int trial = 0; trial < 300; trial++) {
            int lo[4], hi[4];
            for (int c = 0; c < 4; c++) {
                lo[c] = trial < 4 ? 255 * (trial & 1) : rand() % 256;
                hi[c] = lo[c] < 255 ? lo[c] + 1 : lo[c];
            }
            gp__model_eval_box(&m, lo, hi, box, box + 16 * 9);
            for (int k = 0; k < 16; k++) {
                uint8_t v[4];
                for (int c = 0; c < 4; c++)
                    v[c] = (uint8_t)((k >> c) & 1 ? hi[c] : lo[c]);
                gp__model_eval_u8(&m, v, one);
                for (int d = 0; d < 9; d++)
                    GPT_NEAR(box[k * 9 + d], one[d], 2e-6);
            }
        }
        gp_appearance_destroy(a);
        gp_gamut_destroy(g);
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST(exposure_fit_exact)
{
    srand(11);
    enum { N = 300 };
    float h[N], av[N];
    double w[N / 3];
    uint32_t order[N];
    size_t n = 0;
    for (int i = 0; i < N; i++) {
        h[i] = (i % 17 == 0) ? 0.0f : (float)exp2((rand() % 2000) / 100.0 - 12);
        av[i] = (float)(rand() % 1000) / 1000.0f;
    }
    for (int i = 0; i < N / 3; i++)
        w[i] = 1 + rand() % 5;
    for (int i = 0; i < N; i++)
        if (h[i] > 0)
            order[n++] = (uint32_t)i;
    /* by decreasing h */
    for (size_t i = 1; i < n; i++)
        for (size_t j = i; j > 0 && h[order[j - 1]] < h[order[j]]; j--) {
            uint32_t t = order[j];
            order[j] = order[j - 1];
            order[j - 1] = t;
        }
    double s = gp__exposure_fit(n, order, h, w, av, -40, 40);
    GPT_REQUIRE(isfinite(s));
    double fit_cost = 0, scan_best = DBL_MAX;
    for (int i = 0; i < N; i++) {
        double v = av[i] - fmin(exp2(s) * h[i], 1.0);
        fit_cost += w[i / 3] * v * v;
    }
    for (double x = -20; x <= 20; x += 0.002) {
        double c = 0;
        for (int i = 0; i < N; i++) {
            double v = av[i] - fmin(exp2(x) * h[i], 1.0);
            c += w[i / 3] * v * v;
        }
        scan_best = c < scan_best ? c : scan_best;
    }
    GPT_CHECK_MSG(fit_cost <= scan_best + 1e-9 * scan_best, "fit %.12g, dense scan %.12g", fit_cost,
                  scan_best);
    /* the bounds hold */
    double sb = gp__exposure_fit(n, order, h, w, av, s + 1, s + 2);
    GPT_NEAR(sb, s + 1, 1e-12);
}

/* A solution's measures are finite and in range. */
static void
check_sound(const gp_solution *s)
{
    const gp_metrics *m = gp_solution_metrics(s);
    GPT_CHECK(isfinite(m->rmse) && m->rmse >= 0 && m->rmse <= 1);
    GPT_CHECK(isfinite(m->exposure_span_stops));
    GPT_CHECK(isfinite(m->inversion_rate) && m->inversion_rate >= 0 && m->inversion_rate <= 1);
    for (int t = 0; t < gp_solution_frames(s); t++) {
        GPT_CHECK(isfinite(gp_solution_exposures(s)[t]));
        GPT_CHECK(isfinite(m->rmse_per_frame[t]));
    }
}

/* Both methods, fast and exact, on an odd input. */
static void
odd(gp_ctx *ctx, const gp_image *img, int levels, int frames)
{
    gp_gamut *g;
    gp_appearance *a;
    setup(ctx, levels, frames, &g, &a);
    for (int m = 0; m < 2; m++)
        for (int exact = 0; exact < 2; exact++) {
            gp_solution *s = run(ctx, img, g, a, m ? GP_METHOD_PAPER : GP_METHOD_DEFAULT, exact, 4);
            check_sound(s);
            gp_solution_destroy(s);
        }
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
}

GP_TEST(odd_black)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 8, 6, &img));
    odd(ctx, img, 4, 20);
    GPT_CHECK(strstr(gpt_last_warning(), "no pixel above 0") != NULL);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(odd_single_pixel)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 1, 1, &img));
    float *p = gp_image_pixels(img);
    p[0] = 3.0f;
    p[1] = 0.5f;
    p[2] = 0.01f;
    odd(ctx, img, 4, 20);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(odd_constant)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 7, 5, &img));
    float *p = gp_image_pixels(img);
    for (int i = 0; i < 7 * 5 * 3; i++)
        p[i] = 0.25f;
    odd(ctx, img, 4, 20);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(odd_two_levels)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "studio", 32, 16);
    odd(ctx, img, 2, 20);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(odd_one_frame)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "sunrise", 32, 16);
    odd(ctx, img, 6, 1);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(bad_arguments)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 4, 4, &img));
    gp_gamut *g, *g2;
    gp_appearance *a, *a2;
    setup(ctx, 3, 5, &g, &a);
    setup(ctx, 4, 5, &g2, &a2);
    gp_solution *s = (gp_solution *)1;
    gp_optimize_config c = GP_OPTIMIZE_INIT;
    c.iterations = 0;
    GPT_CHECK(gp_optimize(ctx, img, g, a, &c, &s) == GP_ERR_INVALID_ARG);
    GPT_CHECK(s == NULL);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "iterations 0") != NULL);
    c = (gp_optimize_config)GP_OPTIMIZE_INIT;
    c.size = 8;
    GPT_CHECK(gp_optimize(ctx, img, g, a, &c, &s) == GP_ERR_INVALID_ARG);
    c = (gp_optimize_config)GP_OPTIMIZE_INIT;
    c.neighbours = 17;
    GPT_CHECK(gp_optimize(ctx, img, g, a, &c, &s) == GP_ERR_INVALID_ARG);
    c = (gp_optimize_config)GP_OPTIMIZE_INIT;
    c.bin_stops = 0;
    GPT_CHECK(gp_optimize(ctx, img, g, a, &c, &s) == GP_ERR_INVALID_ARG);
    /* a table of another gamut */
    GPT_CHECK(gp_optimize(ctx, img, g, a2, NULL, &s) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "not its table") != NULL);
    GPT_CHECK(gp_optimize(ctx, NULL, g, a, NULL, &s) == GP_ERR_INVALID_ARG);
    double e[5];
    GPT_CHECK(gp_exposures_initial(ctx, img, 0, GP_INIT_MINMAX, 1, e, NULL) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_exposures_initial(ctx, img, 5, GP_INIT_PERCENTILE, 50, e, NULL) ==
              GP_ERR_INVALID_ARG);
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gp_appearance_destroy(a2);
    gp_gamut_destroy(g2);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(initial_exposures)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 100, 1, &img));
    float *p = gp_image_pixels(img);
    /* luminances 2^-10 .. 2^10 in grey, one hot pixel at 2^20 */
    for (int i = 0; i < 100; i++)
        for (int c = 0; c < 3; c++)
            p[i * 3 + c] = (float)exp2(-10 + 20.0 * i / 98);
    for (int c = 0; c < 3; c++)
        p[99 * 3 + c] = (float)exp2(20);
    double e[5], key;
    GPT_OK(gp_exposures_initial(ctx, img, 5, GP_INIT_MINMAX, 1, e, &key));
    GPT_NEAR(e[0], log2(0.1 * key / exp2(-10)), 1e-4);
    GPT_NEAR(e[4], log2(0.9 * key / exp2(20)), 1e-4);
    GPT_NEAR(e[2], 0.5 * (e[0] + e[4]), 1e-9);
    double ep[5];
    GPT_OK(gp_exposures_initial(ctx, img, 5, GP_INIT_PERCENTILE, 2, ep, NULL));
    /* the hot pixel no longer sets the bright end */
    GPT_CHECK(ep[4] > e[4] + 5);
    GPT_CHECK(ep[0] - ep[4] < e[0] - e[4]);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

static int
cancel_at_two(void *user, const char *stage, uint64_t done, uint64_t total)
{
    (void)stage;
    (void)total;
    *(int *)user += 1;
    return done >= 2;
}

GP_TEST(cancel)
{
    int calls = 0;
    gp_ctx_config cc = GP_CTX_CONFIG_INIT;
    cc.progress = cancel_at_two;
    cc.progress_user = &calls;
    gp_ctx *ctx;
    GPT_OK(gp_ctx_create(&cc, &ctx));
    gp_image *img = gpt_real_image(ctx, "city", 32, 16);
    gp_gamut *g;
    gp_appearance *a;
    setup(ctx, 4, 10, &g, &a);
    gp_optimize_config c = GP_OPTIMIZE_INIT;
    c.method = GP_METHOD_PAPER;
    gp_solution *s = NULL;
    gp_status st = gp_optimize(ctx, img, g, a, &c, &s);
    GPT_CHECK(calls >= 1);
    if (calls >= 2) {
        GPT_CHECK(st == GP_ERR_CANCELLED);
        GPT_CHECK(s == NULL);
    }
    gp_solution_destroy(s);
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gp_ctx_destroy(ctx);
}

GP_TEST(allocation_failures)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "night", 12, 6);
    gp_gamut *g;
    gp_appearance *a;
    setup(ctx, 3, 4, &g, &a);
    /* the viewing of the table, for ours with the frames moved to where the print shows them */
    gp_viewing_config vc = GP_VIEWING_INIT;
    vc.frames = 4;
    GPT_OK(gp_viewing_fit_gamut(ctx, &vc, g));
    gp_viewing *v;
    GPT_OK(gp_viewing_create(ctx, &vc, &v));
    for (int m = 0; m < 3; m++) {
        bool done = false;
        for (long n = 1; n < 2000 && !done; n++) {
            gp_optimize_config c = GP_OPTIMIZE_INIT;
            c.method = m == 1 ? GP_METHOD_PAPER : GP_METHOD_DEFAULT;
            c.move_frames = m == 2 ? v : NULL;
            gp_solution *s = NULL;
            gpt_fail_allocation(n);
            gp_status st = gp_optimize(ctx, img, g, a, &c, &s);
            gpt_fail_allocation(0);
            if (st == GP_OK) {
                done = true;
                gp_solution_destroy(s);
            } else {
                GPT_CHECK_MSG(st == GP_ERR_NOMEM, "allocation %ld: %s", n, gp_status_name(st));
                GPT_CHECK(s == NULL);
            }
        }
        GPT_CHECK(done);
    }
    gp_viewing_destroy(v);
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(paper_matches_reference), GPT_CASE(nearest_recall),
             GPT_CASE(fitted_schedule_beats_paper), GPT_CASE(fitted_schedule_beats_paper_full_size),
             GPT_CASE(sweep_beats_paper_as_seen), GPT_CASE(inversions_strict),
             GPT_CASE(fast_matches_exact), GPT_CASE(model_matches_blend),
             GPT_CASE(srgb_table_bounded), GPT_CASE(model_box_matches_each),
             GPT_CASE(exposure_fit_exact), GPT_CASE(odd_black), GPT_CASE(odd_single_pixel),
             GPT_CASE(odd_constant), GPT_CASE(odd_two_levels), GPT_CASE(odd_one_frame),
             GPT_CASE(bad_arguments), GPT_CASE(initial_exposures), GPT_CASE(cancel),
             GPT_CASE(allocation_failures))
