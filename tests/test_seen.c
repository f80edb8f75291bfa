/* SPDX-License-Identifier: MIT */
/*
 * The print as a viewer sees it (docs/seen.md): SSIM and CIELAB against scikit-image
 * (tests/seen_oracle.py, run by Debian's /usr/bin/python3), CIEDE2000 on the 34 pairs of Sharma,
 * Wu and Dalal 2005, the measures of gp_seen from their definitions, `eval` reproducing
 * `print`, and the thresholds of docs/seen.md on full-size photographs.
 */
#include "gptest.h"
#include "measure/seen.h"
#include "measure/ciede2000.h"
#include "measure/display_encode.h"
#include "measure/measure.h"
#include "measure/ssim.h"
#include "image/image.h"
#include "image/colors.h"

#include <json-c/json.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#define PYTHON "/usr/bin/python3"
#define SKIMAGE_CIEDE2000                                                                          \
    "/usr/lib/python3/dist-packages/skimage/color/tests/ciede2000_test_data.txt"

/* Runs tests/seen_oracle.py with `args`; its output goes into out. Skips (fails under CI=true)
 * when Debian's python or scikit-image is missing. */
static void
oracle(const char *args, char *out, size_t cap)
{
    if (access(PYTHON, X_OK) != 0)
        gpt_skip(PYTHON " is missing (apt-get install python3-skimage python3-numpy)");
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s '%s/tests/seen_oracle.py' %s 2>&1", PYTHON, GP_SOURCE_DIR, args);
    FILE *p = popen(cmd, "r");
    GPT_REQUIRE(p);
    size_t len = fread(out, 1, cap - 1, p);
    out[len] = '\0';
    int rc = pclose(p);
    if (WIFEXITED(rc) && WEXITSTATUS(rc) == 77)
        gpt_skip(out);
    if (!WIFEXITED(rc) || WEXITSTATUS(rc) != 0) {
        gpt_fail_at(__FILE__, __LINE__, "seen_oracle.py %s failed: %s", args, out);
        gpt_abort();
    }
}

static void
read_exact(const char *path, void *data, size_t size)
{
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp);
    size_t got = fread(data, 1, size, fp);
    char extra;
    bool more = fread(&extra, 1, 1, fp) == 1;
    fclose(fp);
    GPT_CHECK_MSG(got == size && !more, "%s: %zu bytes, expected %zu", path, got, size);
    GPT_REQUIRE(got == size);
}

/* The display luminance of `img` at `stops` above its key's 0.18: a greyscale image in [0, 1]. */
static float *
display_grey(const gp_image *img, double stops)
{
    gp_image_stats st = GP_IMAGE_STATS_INIT;
    GPT_OK(gp_image_compute_stats(img, &st));
    size_t n = (size_t)gp_image_width(img) * (size_t)gp_image_height(img);
    const float *px = gp_image_pixels_const(img);
    float *out = malloc(n * sizeof *out);
    GPT_REQUIRE(out);
    double u = 0.18 * exp2(stops) / st.key;
    for (size_t i = 0; i < n; i++) {
        double y = u * gp_luminance(px + i * 3);
        out[i] = gp_srgb_encode((float)(y < 1 ? y : 1));
    }
    return out;
}

GP_TEST(ssim_matches_scikit_image)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *photo[2];
    GPT_OK(gp_image_read(ctx, gpt_data("hdri/city.exr"), &photo[0]));
    GPT_OK(gp_image_read(ctx, gpt_data("hdri/night.exr"), &photo[1]));
    /* two exposures of one photograph, two photographs; even, odd, small and under the window */
    enum { CASES = 4 };
    static const struct {
        int a, b, w, h;
        double sa, sb;
    } cases[CASES] = {{0, 0, 128, 96, 0.0, 1.5},
                      {0, 1, 131, 77, 1.0, 2.0},
                      {1, 1, 13, 11, -1.0, 1.0},
                      {0, 1, 13, 9, 0.0, 0.0}};
    float *map[CASES];
    double mean[CASES];
    char args[1400], out[4096];
    int len = snprintf(args, sizeof args, "ssim '%s'", gpt_tmpdir());
    for (int k = 0; k < CASES; k++) {
        const int w = cases[k].w, h = cases[k].h;
        const size_t n = (size_t)w * (size_t)h;
        gp_image *ia, *ib;
        GPT_OK(gp_image_resize(ctx, photo[cases[k].a], w, h, &ia));
        GPT_OK(gp_image_resize(ctx, photo[cases[k].b], w, h, &ib));
        float *x = display_grey(ia, cases[k].sa), *y = display_grey(ib, cases[k].sb);
        map[k] = malloc(n * sizeof *map[k]);
        GPT_REQUIRE(map[k]);
        GPT_OK(gp__ssim(ctx, x, y, w, h, map[k], &mean[k]));
        char name[16];
        snprintf(name, sizeof name, "x%d.f32", k);
        gpt_write_file(gpt_tmp(name), x, n * sizeof *x);
        snprintf(name, sizeof name, "y%d.f32", k);
        gpt_write_file(gpt_tmp(name), y, n * sizeof *y);
        len += snprintf(args + len, sizeof args - (size_t)len, " %d %d", w, h);
        free(x);
        free(y);
        gp_image_destroy(ia);
        gp_image_destroy(ib);
    }
    oracle(args, out, sizeof out);
    const char *line = out;
    for (int k = 0; k < CASES; k++) {
        const int w = cases[k].w, h = cases[k].h;
        const size_t n = (size_t)w * (size_t)h;
        double want = NAN;
        GPT_REQUIRE(line && sscanf(line, "mean %lf", &want) == 1);
        line = strchr(line, '\n');
        line = line ? line + 1 : NULL;
        float *ref = malloc(n * sizeof *ref);
        GPT_REQUIRE(ref);
        char name[16];
        snprintf(name, sizeof name, "map%d.f32", k);
        read_exact(gpt_tmp(name), ref, n * sizeof *ref);
        double worst = 0;
        size_t at = 0;
        for (size_t i = 0; i < n; i++)
            if (!(fabs((double)map[k][i] - (double)ref[i]) <= worst)) {
                worst = fabs((double)map[k][i] - (double)ref[i]);
                at = i;
            }
        fprintf(stderr, "%dx%d: mean %.6f (skimage %.6f), map off by %.2g at most\n", w, h, mean[k],
                want, worst);
        GPT_NEAR(mean[k], want, 1e-3);
        GPT_CHECK_MSG(worst <= 1e-3, "%dx%d: map[%zu] = %.6f, skimage %.6f", w, h, at,
                      (double)map[k][at], (double)ref[at]);
        /* the pair is not trivially alike: the comparison could fail */
        GPT_CHECK(want < 0.99);
        free(ref);
        free(map[k]);
    }
    gp_image_destroy(photo[0]);
    gp_image_destroy(photo[1]);
    gpt_ctx_destroy(ctx);
}

/* The display encoding of a run of values (gathered 8 at a time where the processor can) gives
 * gp__encode's bits, value by value: floats over [2^-10, 2), 2^16 an octave (512 in each of
 * the table's cells), and the edges (zero, negatives, the toe's knee, 1, past 1, infinities,
 * NaN). */
GP_TEST(encode_run_same_bits)
{
    gp__encode_table tab;
    gp__encode_table_init(&tab);
    enum { EDGES = 13 };
    const size_t n = EDGES + (11u << 16);
    float *v = malloc(n * sizeof(float)), *want = malloc(n * sizeof(float));
    GPT_REQUIRE(v && want);
    const float edges[EDGES] = {0.0f,      -0.0f,     -1.0f, 1e-40f,   0.0031308f, 0.0031309f, 1.0f,
                                0.999999f, 1.000001f, 7.5f,  INFINITY, -INFINITY,  NAN};
    memcpy(v, edges, sizeof edges);
    for (size_t i = EDGES; i < n; i++) {
        const uint32_t bits = 0x3A800000u + ((uint32_t)(i - EDGES) << 7);
        memcpy(&v[i], &bits, sizeof bits);
    }
    for (size_t i = 0; i < n; i++)
        want[i] = gp__encode(&tab, v[i]);
    /* an odd length, so that the run ends with values one at a time */
    gp__encode_run(&tab, v, n);
    size_t differ = 0;
    for (size_t i = 0; i < n; i++)
        differ += memcmp(&v[i], &want[i], sizeof(float)) != 0;
    GPT_CHECK_MSG(differ == 0, "%zu of %zu values differ", differ, n);
    free(v);
    free(want);
}

/* SSIM between two images whose own moments are filtered once gives gp__ssim_with's bits. */
GP_TEST(ssim_between_references_same_bits)
{
    gp_ctx *ctx = gpt_ctx();
    static const int32_t sizes[][2] = {{128, 64}, {37, 23}, {13, 9}};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        const int32_t w = sizes[k][0], h = sizes[k][1];
        const size_t n = (size_t)w * (size_t)h;
        float *x = malloc(n * sizeof(float)), *y = malloc(n * sizeof(float));
        float *map = malloc(n * sizeof(float));
        float *ref = malloc(gp__ssim_reference_floats(w, h) * sizeof(float));
        float *yref = malloc(gp__ssim_reference_floats(w, h) * sizeof(float));
        float *work = malloc(gp__ssim_between_floats(w, h) * sizeof(float));
        GPT_REQUIRE(x && y && map && ref && yref && work);
        uint32_t r = 12345u + (uint32_t)k;
        for (size_t i = 0; i < n; i++) {
            r = r * 1664525u + 1013904223u;
            x[i] = (float)(r >> 8) / 16777216.0f;
        }
        /* y: x blurred and shifted, so the two are alike but not equal */
        for (size_t i = 0; i < n; i++)
            y[i] = 0.7f * x[i] + 0.2f * x[(i + 3) % n] + 0.05f;
        gp__ssim_scratch scratch;
        GPT_OK(gp__ssim_scratch_create(ctx, w, h, &scratch));
        double want = gp__ssim_with(&scratch, x, y, w, h, map);
        gp__ssim_scratch_free(ctx, &scratch);
        gp__ssim_reference(x, w, h, work, ref);
        gp__ssim_reference(y, w, h, work, yref);
        double got = gp__ssim_between(ref, x, yref, y, w, h, work);
        GPT_CHECK_MSG(got == want, "%dx%d: %.17g against %.17g", (int)w, (int)h, got, want);
        GPT_CHECK(want > 0.1 && want < 0.99);
        free(x);
        free(y);
        free(map);
        free(ref);
        free(yref);
        free(work);
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST(ciede2000_sharma_pairs)
{
    FILE *fp = fopen(SKIMAGE_CIEDE2000, "r");
    if (!fp)
        gpt_skip(SKIMAGE_CIEDE2000 " is missing (apt-get install python3-skimage)");
    /* columns: pair 1 L1 a1 b1 ap1 cp1 hp1 hbar1 G T SL SC SH RT dE 2 L2 a2 b2 ap2 cp2 hp2 */
    char line[1024];
    int pairs = 0;
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == '#' || line[0] == '\n')
            continue;
        double v[23];
        int got = 0;
        char *p = line, *end;
        while (got < 23 && (v[got] = strtod(p, &end), end != p)) {
            got++;
            p = end;
        }
        GPT_CHECK_MSG(got == 23, "line %d has %d columns: %s", pairs + 1, got, line);
        if (got != 23)
            continue;
        const double lab1[3] = {v[2], v[3], v[4]}, lab2[3] = {v[17], v[18], v[19]};
        double de = gp__ciede2000(lab1, lab2);
        GPT_CHECK_MSG(fabs(de - v[15]) <= 1e-4, "pair %d: dE %.6f, published %.4f", (int)v[0], de,
                      v[15]);
        GPT_NEAR(gp__ciede2000(lab2, lab1), de, 1e-12);
        GPT_CHECK(gp__ciede2000(lab1, lab1) == 0 && gp__ciede2000(lab2, lab2) == 0);
        pairs++;
    }
    fclose(fp);
    GPT_CHECK_MSG(pairs == 34, "%d pairs read", pairs);
}

GP_TEST(lab_matches_scikit_image)
{
    /* a lattice through black, the dark toe of L*, the middle and white, pseudo-random colours,
     * and a few out of [0, 1] (clamped first) */
    enum { LATTICE = 7 * 7 * 7, RANDOM = 150, OUTSIDE = 4, N = LATTICE + RANDOM + OUTSIDE };
    static const float step[7] = {0.0f, 0.0005f, 0.004f, 0.01f, 0.2f, 0.6f, 1.0f};
    static float rgb[N][3];
    static double got[N][3], sk[N][3], iec[N][3];
    int k = 0;
    for (int r = 0; r < 7; r++)
        for (int g = 0; g < 7; g++)
            for (int b = 0; b < 7; b++, k++) {
                rgb[k][0] = step[r];
                rgb[k][1] = step[g];
                rgb[k][2] = step[b];
            }
    srand(8);
    for (; k < LATTICE + RANDOM; k++)
        for (int c = 0; c < 3; c++)
            rgb[k][c] = (float)rand() / (float)RAND_MAX;
    static const float outside[OUTSIDE][3] = {
        {1.5f, 0.2f, -0.1f}, {-1, -1, -1}, {2, 2, 2}, {0.3f, 4, 0.5f}};
    for (int i = 0; i < OUTSIDE; i++, k++)
        memcpy(rgb[k], outside[i], sizeof rgb[k]);
    for (int i = 0; i < N; i++)
        gp__lab_from_linear(rgb[i], got[i]);
    gpt_write_file(gpt_tmp("rgb.f32"), rgb, sizeof rgb);
    char args[1200], out[512];
    snprintf(args, sizeof args, "lab '%s' %d", gpt_tmpdir(), N);
    oracle(args, out, sizeof out);
    read_exact(gpt_tmp("lab_sk.f64"), sk, sizeof sk);
    read_exact(gpt_tmp("lab_iec.f64"), iec, sizeof iec);
    /* rgb2lab's matrix is rounded to 6 digits from another derivation and its white is
     * (0.95047, 1, 1.08883), not the sum of its own rows: it differs from IEC 61966-2-1 by up to
     * 0.014 in a*. So: to 1e-3 against skimage's xyz2lab of the XYZ of the Rec.709 primaries
     * and D65, and to 0.02 against rgb2lab itself. */
    double worst_iec = 0, worst_sk = 0;
    for (int i = 0; i < N; i++)
        for (int c = 0; c < 3; c++) {
            double di = fabs(got[i][c] - iec[i][c]), ds = fabs(got[i][c] - sk[i][c]);
            GPT_CHECK_MSG(di <= 1e-3, "colour %d (%g %g %g) Lab[%d] %.6f, xyz2lab %.6f", i,
                          (double)rgb[i][0], (double)rgb[i][1], (double)rgb[i][2], c, got[i][c],
                          iec[i][c]);
            GPT_CHECK_MSG(ds <= 0.02, "colour %d (%g %g %g) Lab[%d] %.6f, rgb2lab %.6f", i,
                          (double)rgb[i][0], (double)rgb[i][1], (double)rgb[i][2], c, got[i][c],
                          sk[i][c]);
            worst_iec = fmax(worst_iec, di);
            worst_sk = fmax(worst_sk, ds);
        }
    fprintf(stderr, "%d colours: off by %.2g (xyz2lab, IEC matrix), %.2g (rgb2lab)\n", N, worst_iec,
            worst_sk);
    /* white is L* 100 and black 0 */
    GPT_NEAR(got[LATTICE - 1][0], 100, 1e-4);
    GPT_NEAR(got[0][0], 0, 1e-9);
}

/* The virtual press (16 levels) and the default viewing fitted to it, as `print` has them. */
static void
default_press(gp_ctx *ctx, gp_gamut **g, gp_viewing **v, gp_appearance **a)
{
    GPT_OK(gp_gamut_virtual(ctx, NULL, 16, g));
    gp_viewing_config vc = GP_VIEWING_INIT;
    GPT_OK(gp_viewing_fit_gamut(ctx, &vc, *g));
    GPT_OK(gp_viewing_create(ctx, &vc, v));
    GPT_OK(gp_appearance_compute(ctx, *g, *v, a));
}

static int
by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The medians and counts of gp_seen from its per-frame values. */
static void
check_summary(const gp_seen *s, int frames)
{
    double ssim[256], de[256];
    int n = 0;
    for (int t = 0; t < frames; t++) {
        GPT_CHECK(s->ssim_per_frame[t] >= -1 && s->ssim_per_frame[t] <= 1 + 1e-6);
        GPT_CHECK(s->de2000_per_frame[t] >= 0 && s->de2000_per_frame[t] < 120);
        if (s->informative_per_frame[t]) {
            ssim[n] = s->ssim_per_frame[t];
            de[n++] = s->de2000_per_frame[t];
        }
    }
    GPT_CHECK(n == s->informative_frames);
    GPT_REQUIRE(n > 0);
    qsort(ssim, (size_t)n, sizeof *ssim, by_value);
    qsort(de, (size_t)n, sizeof *de, by_value);
    GPT_NEAR(s->median_ssim, n % 2 ? ssim[n / 2] : 0.5 * (ssim[n / 2 - 1] + ssim[n / 2]), 1e-12);
    GPT_NEAR(s->median_de2000, n % 2 ? de[n / 2] : 0.5 * (de[n / 2 - 1] + de[n / 2]), 1e-12);
    GPT_CHECK(s->coverage >= 0 && s->coverage <= 1);
}

GP_TEST(grey_scores_low_print_high)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "courtyard", 128, 64);
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    default_press(ctx, &g, &v, &a);
    gp_solution *sol;
    GPT_OK(gp_optimize(ctx, img, g, a, NULL, &sol));
    const double *s = gp_solution_exposures(sol);
    gp_inkmap *grey;
    GPT_OK(gp_inkmap_create(ctx, 128, 64, &grey));
    uint8_t *d = gp_inkmap_data(grey);
    for (int i = 0; i < 128 * 64; i++) {
        d[i * 4] = d[i * 4 + 1] = d[i * 4 + 2] = 128;
        d[i * 4 + 3] = 255;
    }
    gp_metrics mg = GP_METRICS_INIT, mp = GP_METRICS_INIT;
    GPT_OK(gp_metrics_compute(ctx, img, g, a, grey, s, &mg));
    GPT_OK(gp_metrics_compute(ctx, img, g, a, gp_solution_inkmap(sol), s, &mp));
    const gp_seen *sg = &mg.seen, *sp = &mp.seen, *so = &gp_solution_metrics(sol)->seen;
    fprintf(stderr,
            "grey: ssim %.3f coverage %.3f de %.2f; print: ssim %.3f coverage %.3f de %.2f\n",
            sg->median_ssim, sg->coverage, sg->median_de2000, sp->median_ssim, sp->coverage,
            sp->median_de2000);
    check_summary(sg, 20);
    check_summary(sp, 20);
    /* the same sweep, so the same frames are informative (they depend on the targets alone) */
    for (int t = 0; t < 20; t++)
        GPT_CHECK(sg->informative_per_frame[t] == sp->informative_per_frame[t]);
    GPT_CHECK(sg->median_ssim < 0.5);
    GPT_CHECK(sg->coverage < 0.3);
    GPT_CHECK(sp->median_ssim > sg->median_ssim + 0.25);
    GPT_CHECK(sp->coverage > sg->coverage + 0.4);
    GPT_CHECK(sp->median_de2000 < sg->median_de2000);
    /* a uniform ink is one picture in every frame: one exposure shown throughout */
    fprintf(stderr, "grey: %d frames shown, %d distinct; print: %d shown, %d distinct\n",
            sg->frames_shown, sg->shown_distinct, sp->frames_shown, sp->shown_distinct);
    GPT_CHECK(sg->shown_distinct == 1);
    GPT_CHECK(sg->frames_shown <= 3);
    GPT_CHECK(sp->frames_shown >= sg->frames_shown + 5);
    GPT_CHECK(sp->shown_distinct >= 5);
    /* the optimizer's own measures are those of its ink map */
    GPT_NEAR(so->median_ssim, sp->median_ssim, 1e-9);
    GPT_NEAR(so->coverage, sp->coverage, 1e-12);
    GPT_NEAR(so->median_de2000, sp->median_de2000, 1e-9);
    gp_inkmap_destroy(grey);
    gp_solution_destroy(sol);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* The measures of a print given as every pixel's own appearance (real: N * 3T floats), each
 * pixel its own colour, through pass 2's measures in strips as a print takes them. */
static gp_status
measure_pixels_with(gp_ctx *ctx, const gp_image *img, double key, const double *s,
                    const float *real, int frames, bool exhaustive, gp_seen *out)
{
    int32_t w = gp_image_width(img), h = gp_image_height(img);
    size_t n = (size_t)w * (size_t)h;
    const float *px = gp_image_pixels_const(img);
    gp__colors colors = {n, n, malloc(n * 3 * sizeof(float)), malloc(n * 3 * sizeof(float)),
                         malloc(n * sizeof(double))};
    uint32_t *ids = malloc(n * sizeof(uint32_t));
    GPT_REQUIRE(colors.h && colors.mean && colors.weight && ids);
    for (size_t i = 0; i < n; i++) {
        for (int c = 0; c < 3; c++) {
            colors.h[i * 3 + (size_t)c] = (float)(px[i * 3 + (size_t)c] / key);
            colors.mean[i * 3 + (size_t)c] = px[i * 3 + (size_t)c];
        }
        colors.weight[i] = 1;
        ids[i] = (uint32_t)i;
    }
    gp__measure_setup setup = {w, h, frames, key, s, &colors, real, exhaustive, NULL, NULL};
    gp__measure *m;
    gp_status st = gp__measure_begin(ctx, &setup, &m);
    int32_t per = gp__strip_rows(w, h, frames);
    for (int32_t y = 0; st == GP_OK && y < h; y += per) {
        int32_t rows = h - y < per ? h - y : per;
        st = gp__measure_rows(m, rows, px + (size_t)y * (size_t)w * 3, ids + (size_t)y * (size_t)w);
    }
    gp_metrics metrics = GP_METRICS_INIT;
    if (st == GP_OK)
        st = gp__measure_end(m, &metrics);
    else
        gp__measure_abort(m);
    if (st == GP_OK)
        *out = metrics.seen;
    free(colors.h);
    free(colors.mean);
    free(colors.weight);
    free(ids);
    return st;
}

static gp_status
measure_pixels(gp_ctx *ctx, const gp_image *img, double key, const double *s, const float *real,
               int frames, gp_seen *out)
{
    return measure_pixels_with(ctx, img, key, s, real, frames, false, out);
}

/* The city photograph at width x height and its sweep's schedule of `frames` frames. */
static gp_image *
city_with_sweep(gp_ctx *ctx, int width, int height, int frames, double *s, double *key)
{
    gp_image *img = gpt_real_image(ctx, "city", width, height);
    GPT_OK(gp_exposures_initial(ctx, img, frames, GP_INIT_SWEEP, 1.0, s, key));
    return img;
}

GP_TEST(scaled_target_scores_perfectly)
{
    gp_ctx *ctx = gpt_ctx();
    enum { W = 96, H = 64, N = W * H, T = 20, DIMS = 3 * T };
    double s[T], key;
    gp_image *img = city_with_sweep(ctx, W, H, T, s, &key);
    const float *px = gp_image_pixels_const(img);
    static float real[(size_t)N * DIMS], target[(size_t)N * DIMS];
    static uint8_t covered[N];
    for (int i = 0; i < N; i++) {
        for (int t = 0; t < T; t++) {
            const float u = (float)(exp2(s[t]) / key);
            for (int c = 0; c < 3; c++) {
                float y = u * px[i * 3 + c];
                target[(size_t)i * DIMS + (size_t)t * 3 + (size_t)c] = y < 1 ? y : 1;
                /* the print: the target scaled by 1/2, 1/4 or 1/8, a scale per frame */
                real[(size_t)i * DIMS + (size_t)t * 3 + (size_t)c] =
                    ldexpf(y < 1 ? y : 1, -(1 + t % 3));
            }
        }
    }
    /* each frame's informative flag and the coverage, from the definitions (every local SSIM
     * is 1 here, so a pixel is shown well where its target's display luminance is in [0.1, 0.9]
     * in some informative frame) */
    int informative[T], count = 0;
    for (int t = 0; t < T; t++) {
        int middle = 0;
        for (int i = 0; i < N; i++) {
            float y = gp_srgb_encode((float)gp_luminance(target + (size_t)i * DIMS + t * 3));
            middle += y > 0.04f && y < 0.96f;
        }
        informative[t] = middle >= 0.05 * N;
        count += informative[t];
        for (int i = 0; informative[t] && i < N; i++) {
            float y = gp_srgb_encode((float)gp_luminance(target + (size_t)i * DIMS + t * 3));
            covered[i] |= y >= 0.1f && y <= 0.9f;
        }
    }
    int well = 0;
    for (int i = 0; i < N; i++)
        well += covered[i];
    GPT_REQUIRE(count >= 10 && well > N / 2);
    gp_seen seen;
    GPT_OK(measure_pixels(ctx, img, key, s, real, T, &seen));
    for (int t = 0; t < T; t++) {
        GPT_NEAR(seen.ssim_per_frame[t], 1, 1e-6);
        GPT_NEAR(seen.de2000_per_frame[t], 0, 1e-6);
        GPT_NEAR(seen.gain_stops_per_frame[t], 1 + t % 3, 1e-9);
        GPT_CHECK_MSG(seen.informative_per_frame[t] == informative[t], "frame %d", t);
    }
    GPT_CHECK(seen.informative_frames == count);
    GPT_NEAR(seen.coverage, (double)well / N, 2.0 / N);
    GPT_NEAR(seen.median_ssim, 1, 1e-6);
    GPT_NEAR(seen.median_de2000, 0, 1e-6);
    GPT_CHECK(seen.monotone && seen.distinct_exposures == T);
    /* what each frame shows: its own exposure, to within the candidates' grid (1/8 stop) */
    for (int t = 0; t < T; t++) {
        if (!informative[t])
            continue;
        GPT_CHECK_MSG(fabs(seen.shown_exposure_per_frame[t] - s[t]) <= 1.0 / 16 + 1e-9,
                      "frame %d: exposure %.3f, shown %.3f", t, s[t],
                      seen.shown_exposure_per_frame[t]);
        GPT_CHECK(seen.shown_ssim_per_frame[t] > 0.99);
    }
    GPT_CHECK_MSG(seen.frames_shown == count, "%d of %d frames shown", seen.frames_shown, count);
    GPT_CHECK(seen.shown_distinct >= count - 1);
    /* adapting never invents clipping: with 5% of the print as bright as white in every frame,
     * no gain may exceed 1 */
    for (int i = 0; i < N; i += 20)
        for (int d = 0; d < DIMS; d++)
            real[(size_t)i * DIMS + (size_t)d] = 1;
    GPT_OK(measure_pixels(ctx, img, key, s, real, T, &seen));
    for (int t = 0; t < T; t++)
        GPT_CHECK_MSG(seen.gain_stops_per_frame[t] <= 1e-9, "frame %d: gain %.4f stops", t,
                      seen.gain_stops_per_frame[t]);
    GPT_CHECK(seen.median_ssim < 1 - 1e-3);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* A case built to fool the shown exposure: a print that is one picture, the target at the
 * schedule's middle exposure e0 (on the candidates' grid) of a photograph whose highlights are held
 * below white there, in every frame. Every darker candidate's target is then the same picture
 * scaled, and with a gain free to fall SSIM scored them all 1 (the search then found the grid's
 * darkest end); the viewer, adapted to the print's white, sees e0 in every frame. */
GP_TEST(one_picture_shows_one_exposure)
{
    gp_ctx *ctx = gpt_ctx();
    enum { W = 96, H = 64, N = W * H, T = 20, DIMS = 3 * T };
    double s[T], key;
    gp_image *img = city_with_sweep(ctx, W, H, T, s, &key);
    const double e0 = round(s[T / 2] * 8) / 8; /* on the candidates' grid */
    const float u0 = (float)(exp2(e0) / key), top = 0.9f / u0;
    float *px = gp_image_pixels(img);
    static float real[(size_t)N * DIMS];
    for (int i = 0; i < N; i++)
        for (int c = 0; c < 3; c++) {
            px[i * 3 + c] = px[i * 3 + c] < top ? px[i * 3 + c] : top;
            for (int t = 0; t < T; t++)
                real[(size_t)i * DIMS + (size_t)t * 3 + (size_t)c] = u0 * px[i * 3 + c];
        }
    gp_seen seen;
    GPT_OK(measure_pixels(ctx, img, key, s, real, T, &seen));
    GPT_REQUIRE(seen.informative_per_frame[T / 2]);
    for (int t = 0; t < T; t++) {
        if (!seen.informative_per_frame[t])
            continue;
        GPT_CHECK_MSG(fabs(seen.shown_exposure_per_frame[t] - e0) <= 1.0 / 16 + 1e-9,
                      "frame %d: shown %.3f, the print is the target at %.3f", t,
                      seen.shown_exposure_per_frame[t], e0);
    }
    GPT_CHECK_MSG(seen.shown_distinct == 1, "shown_distinct %d", seen.shown_distinct);
    GPT_CHECK_MSG(seen.frames_shown <= 4, "%d frames shown", seen.frames_shown);
    GPT_NEAR(seen.shown_ssim_per_frame[T / 2], 1, 1e-5);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* The coarse-to-fine search for what each frame shows finds the whole grid's answer, on the
 * print of every photograph of the test data (at 256 x 128, whose small copy is 128 x 64 as
 * a full-size print's is). */
GP_TEST(shown_search_matches_whole_grid)
{
    static const char *const names[] = {"city",  "courtyard", "forest",  "interior",
                                        "night", "studio",    "sunrise", "sunset"};
    enum { W = 256, H = 128, N = W * H, T = 20, DIMS = 3 * T };
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    default_press(ctx, &g, &v, &a);
    float *real = malloc((size_t)N * DIMS * sizeof(float));
    GPT_REQUIRE(real);
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        gp_image *img = gpt_real_image(ctx, names[k], W, H);
        gp_solution *sol;
        GPT_OK(gp_optimize(ctx, img, g, a, NULL, &sol));
        const uint8_t *q = gp_inkmap_data_const(gp_solution_inkmap(sol));
        for (int i = 0; i < N; i++) {
            double d[DIMS];
            gpt_realize(g, a, q + (size_t)i * 4, d);
            for (int j = 0; j < DIMS; j++)
                real[(size_t)i * DIMS + (size_t)j] = (float)d[j];
        }
        double s0[T], key;
        GPT_OK(gp_exposures_initial(ctx, img, T, GP_INIT_SWEEP, 1.0, s0, &key));
        const double *s = gp_solution_exposures(sol);
        gp_seen fast, whole;
        GPT_OK(measure_pixels_with(ctx, img, key, s, real, T, false, &fast));
        GPT_OK(measure_pixels_with(ctx, img, key, s, real, T, true, &whole));
        int same = 0;
        for (int t = 0; t < T; t++) {
            same += fast.shown_exposure_per_frame[t] == whole.shown_exposure_per_frame[t];
            GPT_CHECK_MSG(fast.shown_exposure_per_frame[t] == whole.shown_exposure_per_frame[t],
                          "%s frame %d: the search finds %.3f (SSIM %.5f), the whole grid %.3f "
                          "(SSIM %.5f)",
                          names[k], t, fast.shown_exposure_per_frame[t],
                          fast.shown_ssim_per_frame[t], whole.shown_exposure_per_frame[t],
                          whole.shown_ssim_per_frame[t]);
        }
        fprintf(stderr, "%s: %d of %d frames the same; %d shown, %d distinct\n", names[k], same, T,
                whole.frames_shown, whole.shown_distinct);
        GPT_CHECK(fast.frames_shown == whole.frames_shown);
        gp_solution_destroy(sol);
        gp_image_destroy(img);
    }
    free(real);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

/* The measures of `inks` at its 20 frames moved to where its sweep shows `s` (docs/seen.md,
 * "Sampled where it shows them"), and the moved frames' first and last half angles. */
static void
moved_metrics(gp_ctx *ctx, const gp_image *img, const gp_gamut *g, const gp_viewing *v,
              const gp_inkmap *inks, const double *s, gp_metrics *out, double ends[2])
{
    gp_viewing_config swept, moved = *gp_viewing_get_config(v);
    double se[GP_MAX_FRAMES];
    GPT_OK(gp_viewing_sweep_config(ctx, v, s, &swept, se));
    gp_viewing *sv, *mv;
    gp_appearance *sa, *ma;
    GPT_OK(gp_viewing_create(ctx, &swept, &sv));
    GPT_OK(gp_appearance_compute(ctx, g, sv, &sa));
    gp_metrics ms = GP_METRICS_INIT;
    GPT_OK(gp_metrics_compute(ctx, img, g, sa, inks, se, &ms));
    GPT_OK(gp_viewing_where_shown(ctx, &swept, ms.seen.shown_exposure_per_frame,
                                  ms.seen.shown_ssim_per_frame, s, 20, &moved));
    GPT_OK(gp_viewing_create(ctx, &moved, &mv));
    GPT_OK(gp_appearance_compute(ctx, g, mv, &ma));
    *out = (gp_metrics)GP_METRICS_INIT;
    GPT_OK(gp_metrics_compute(ctx, img, g, ma, inks, s, out));
    ends[0] = moved.half_angles_deg[0];
    ends[1] = moved.half_angles_deg[19];
    gp_appearance_destroy(ma);
    gp_viewing_destroy(mv);
    gp_appearance_destroy(sa);
    gp_viewing_destroy(sv);
}

/* A conventional print, the bundled photograph tone mapped by a global operator (Reinhard et
 * al. 2002's L / (1 + L) at key 0.18) as colour inks over full white, is one picture at every
 * angle: it shows few exposures under the print's viewing and schedule, and the default print
 * shows many more. */
GP_TEST(conventional_print_shows_few)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_read(ctx, GP_SOURCE_DIR "/data/courtyard.exr", &img));
    const int32_t w = gp_image_width(img), h = gp_image_height(img);
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    default_press(ctx, &g, &v, &a);
    gp_optimize_config oc = GP_OPTIMIZE_INIT;
    oc.move_frames = v;
    gp_solution *sol;
    GPT_OK(gp_optimize(ctx, img, g, a, &oc, &sol));
    const gp_viewing_config *printed = gp_solution_moved_viewing(sol);
    GPT_REQUIRE(printed != NULL);
    gp_viewing *pv;
    gp_appearance *pa;
    GPT_OK(gp_viewing_create(ctx, printed, &pv));
    GPT_OK(gp_appearance_compute(ctx, g, pv, &pa));
    double s0[20], key;
    GPT_OK(gp_exposures_initial(ctx, img, 20, GP_INIT_SWEEP, 1.0, s0, &key));
    gp_inkmap *conv;
    GPT_OK(gp_inkmap_create(ctx, w, h, &conv));
    uint8_t *d = gp_inkmap_data(conv);
    const float *px = gp_image_pixels_const(img);
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        double y = gp_luminance(px + i * 3);
        double l = 0.18 * y / key, scale = y > 0 ? l / (1 + l) / y : 0;
        for (int c = 0; c < 3; c++) {
            double x = px[i * 3 + (size_t)c] * scale;
            x = x < 0 ? 0 : (x > 1 ? 1 : x);
            d[i * 4 + (size_t)c] = (uint8_t)lround(255 * gp_srgb_encode((float)x));
        }
        d[i * 4 + 3] = 255;
    }
    const double *s = gp_solution_exposures(sol);
    /* at the print's frames (where the print shows its schedule), at the frames placed from
     * the gamut, and, built to fool the moved frames, at its own frames moved to where it
     * shows the schedule: a picture the same at every angle has no such place */
    gp_metrics at_print = GP_METRICS_INIT, at_placed = GP_METRICS_INIT, at_own;
    double ends[2];
    GPT_OK(gp_metrics_compute(ctx, img, g, pa, conv, s, &at_print));
    GPT_OK(gp_metrics_compute(ctx, img, g, a, conv, s, &at_placed));
    moved_metrics(ctx, img, g, v, conv, s, &at_own, ends);
    const gp_seen *so = &gp_solution_metrics(sol)->seen;
    const gp_seen *conventional[] = {&at_print.seen, &at_placed.seen, &at_own.seen};
    static const char *const where[] = {"the print's frames", "the placed frames",
                                        "its own moved frames"};
    for (int k = 0; k < 3; k++) {
        const gp_seen *sc = conventional[k];
        fprintf(stderr,
                "conventional at %s: %d frames shown, %d distinct, median SSIM %.3f; print: %d "
                "shown, %d distinct, median SSIM %.3f\n",
                where[k], sc->frames_shown, sc->shown_distinct, sc->median_ssim, so->frames_shown,
                so->shown_distinct, so->median_ssim);
        GPT_CHECK_MSG(sc->frames_shown <= 6, "%s", where[k]);
        GPT_CHECK_MSG(sc->shown_distinct <= 4, "%s", where[k]);
        GPT_CHECK_MSG(so->frames_shown >= sc->frames_shown + 8, "%s", where[k]);
        GPT_CHECK_MSG(so->median_ssim > sc->median_ssim, "%s", where[k]);
    }
    GPT_CHECK(so->frames_shown >= 14 && so->shown_distinct >= 14);
    gp_inkmap_destroy(conv);
    gp_appearance_destroy(pa);
    gp_viewing_destroy(pv);
    gp_solution_destroy(sol);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* gp_optimize_config.move_frames: the same inks and exposures as without, the frames moved to
 * where the print shows them (listed, rising, within the sweep), and the print measured there
 * as gp_metrics_compute measures its ink map at those frames. */
GP_TEST(print_moves_frames)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_read(ctx, GP_SOURCE_DIR "/data/courtyard.exr", &img));
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    default_press(ctx, &g, &v, &a);
    gp_solution *placed, *moved;
    GPT_OK(gp_optimize(ctx, img, g, a, NULL, &placed));
    GPT_CHECK(gp_solution_moved_viewing(placed) == NULL);
    gp_optimize_config oc = GP_OPTIMIZE_INIT;
    oc.move_frames = v;
    GPT_OK(gp_optimize(ctx, img, g, a, &oc, &moved));
    GPT_CHECK(gp_solution_config(moved)->move_frames == NULL);
    const size_t bytes = (size_t)gp_image_width(img) * (size_t)gp_image_height(img) * 4;
    GPT_CHECK(memcmp(gp_inkmap_data_const(gp_solution_inkmap(placed)),
                     gp_inkmap_data_const(gp_solution_inkmap(moved)), bytes) == 0);
    const double *s = gp_solution_exposures(moved);
    for (int t = 0; t < 20; t++)
        GPT_CHECK(s[t] == gp_solution_exposures(placed)[t]);
    const gp_viewing_config *mc = gp_solution_moved_viewing(moved);
    GPT_REQUIRE(mc != NULL);
    GPT_CHECK(mc->frames == 20 && mc->half_angles_listed && mc->frames_where_shown);
    int differ = 0;
    for (int t = 0; t < 20; t++) {
        const double at = mc->half_angles_deg[t], was = gp_viewing_half_angle_deg(v, t);
        GPT_CHECK_MSG(at >= gp_viewing_half_angle_deg(v, 0) - 1 - 1e-9 &&
                          at <= gp_viewing_half_angle_deg(v, 19) + 3 + 1e-9,
                      "frame %d at %g", t, at);
        GPT_CHECK(t == 0 || at > mc->half_angles_deg[t - 1]);
        differ += fabs(at - was) > 1e-6;
    }
    GPT_CHECK(differ > 0);
    /* the sweep's reach: from about the first frame's exposure down past the last's, where the
     * sweep stops (courtyard's sweep passes it) */
    fprintf(stderr, "reach %.3f to %.3f stops, schedule %.3f to %.3f\n", mc->shown_reach_stops[0],
            mc->shown_reach_stops[1], s[0], s[19]);
    GPT_CHECK(mc->shown_reach_stops[1] <= s[19]);
    GPT_CHECK(mc->shown_reach_stops[0] >= s[0] - 0.5);
    gp_viewing *mv;
    gp_appearance *ma;
    GPT_OK(gp_viewing_create(ctx, mc, &mv));
    GPT_OK(gp_appearance_compute(ctx, g, mv, &ma));
    gp_metrics m = GP_METRICS_INIT;
    GPT_OK(gp_metrics_compute(ctx, img, g, ma, gp_solution_inkmap(moved), s, &m));
    const gp_seen *got = &gp_solution_metrics(moved)->seen;
    GPT_NEAR(got->median_ssim, m.seen.median_ssim, 1e-9);
    GPT_NEAR(got->coverage, m.seen.coverage, 1e-9);
    GPT_NEAR(got->median_de2000, m.seen.median_de2000, 1e-9);
    GPT_CHECK(got->frames_shown == m.seen.frames_shown);
    GPT_CHECK(got->shown_distinct == m.seen.shown_distinct);
    for (int t = 0; t < 20; t++)
        GPT_CHECK(got->shown_exposure_per_frame[t] == m.seen.shown_exposure_per_frame[t]);
    /* a viewing of another number of frames than the table's */
    gp_viewing_config three = GP_VIEWING_INIT;
    three.frames = 3;
    gp_viewing *v3;
    GPT_OK(gp_viewing_create(ctx, &three, &v3));
    oc.move_frames = v3;
    gp_solution *bad = NULL;
    GPT_CHECK(gp_optimize(ctx, img, g, a, &oc, &bad) == GP_ERR_INVALID_ARG);
    GPT_CHECK(bad == NULL);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "move_frames") != NULL);
    gp_viewing_destroy(v3);
    gp_appearance_destroy(ma);
    gp_viewing_destroy(mv);
    gp_solution_destroy(moved);
    gp_solution_destroy(placed);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(distinct_and_monotone)
{
    static const struct {
        int frames;
        double s[8];
        int distinct, monotone;
    } cases[] = {
        {5, {2, 2, 2, 2, 2}, 1, 0},                        /* constant */
        {8, {3, 2.7, 2.4, 2.1, 1.8, 1.5, 1.2, 0.9}, 8, 1}, /* falling by 0.3 */
        {6, {0, 0.2, 0.4, 0.6, 0.8, 1.0}, 1, 1},           /* rising by 0.2: one exposure */
        {5, {4, 3, 2, 2.5, 1}, 5, 0},                      /* a rise in a fall */
        {5, {5, 4.9, 4.5, 4.5, 3}, 3, 0},                  /* a tie */
        {3, {1, 0.75, 0.5}, 3, 1},                         /* exactly 0.25 apart counts */
        {1, {7}, 1, 1},                                    /* one frame */
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        gp_seen out;
        memset(&out, 0xff, sizeof out);
        gp__seen_schedule(cases[k].s, cases[k].frames, &out);
        GPT_CHECK_MSG(out.distinct_exposures == cases[k].distinct, "case %zu: %d distinct", k,
                      out.distinct_exposures);
        GPT_CHECK_MSG(out.monotone == cases[k].monotone, "case %zu: monotone %d", k, out.monotone);
    }
}

/* A report's metrics.seen. Owned by root. */
static json_object *
seen_of(json_object *root)
{
    json_object *m, *s;
    GPT_REQUIRE(root);
    GPT_REQUIRE(json_object_object_get_ex(root, "metrics", &m));
    GPT_REQUIRE(json_object_object_get_ex(m, "seen", &s));
    return s;
}

static json_object *
member(json_object *o, const char *key)
{
    json_object *v = NULL;
    if (!json_object_object_get_ex(o, key, &v)) {
        gpt_fail_at(__FILE__, __LINE__, "the report has no \"%s\"", key);
        gpt_abort();
    }
    return v;
}

static double
number(json_object *o, const char *key)
{
    return json_object_get_double(member(o, key));
}

/* Prints `name` at full size with the defaults into T/name.tif and T/name.json. */
static json_object *
print_photo(const char *name)
{
    char rel[64], args[4096];
    snprintf(rel, sizeof rel, "hdri/%s.exr", name);
    const char *in = gpt_data(rel);
    char tif[1100], json[1100];
    snprintf(tif, sizeof tif, "%s/%s.tif", gpt_tmpdir(), name);
    snprintf(json, sizeof json, "%s/%s.json", gpt_tmpdir(), name);
    snprintf(args, sizeof args, "print '%s' -o '%s' --report '%s' --quiet", in, tif, json);
    int rc = gpt_cli(args);
    GPT_CHECK_MSG(rc == 0, "print %s: %d %s", name, rc, gpt_cli_stderr());
    GPT_REQUIRE(rc == 0);
    return json_object_from_file(json);
}

GP_TEST(eval_reproduces_print)
{
    json_object *p = print_photo("sunset");
    char args[4096];
    snprintf(args, sizeof args, "eval '%s' --hdr '%s' --exposures '%s' --report '%s' --quiet",
             gpt_tmp("sunset.tif"), gpt_data("hdri/sunset.exr"), gpt_tmp("sunset.json"),
             gpt_tmp("e.json"));
    int rc = gpt_cli(args);
    GPT_CHECK_MSG(rc == 0, "eval: %d %s", rc, gpt_cli_stderr());
    GPT_REQUIRE(rc == 0);
    json_object *e = json_object_from_file(gpt_tmp("e.json"));
    json_object *sp = seen_of(p), *se = seen_of(e);
    static const char *const scalars[] = {"median_ssim",        "coverage",
                                          "median_de2000",      "informative_frames",
                                          "distinct_exposures", "monotone"};
    for (size_t k = 0; k < sizeof scalars / sizeof scalars[0]; k++)
        GPT_CHECK_MSG(fabs(number(sp, scalars[k]) - number(se, scalars[k])) <= 1e-9,
                      "%s: print %.12g, eval %.12g", scalars[k], number(sp, scalars[k]),
                      number(se, scalars[k]));
    static const char *const arrays[] = {"ssim_per_frame", "de2000_per_frame",
                                         "gain_stops_per_frame", "informative_per_frame"};
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++) {
        json_object *ap = member(sp, arrays[k]), *ae = member(se, arrays[k]);
        GPT_REQUIRE(json_object_is_type(ap, json_type_array) &&
                    json_object_is_type(ae, json_type_array));
        size_t n = json_object_array_length(ap);
        GPT_CHECK_MSG(n == 20 && json_object_array_length(ae) == n, "%s: %zu and %zu frames",
                      arrays[k], n, json_object_array_length(ae));
        for (size_t t = 0; t < n && t < json_object_array_length(ae); t++) {
            double a = json_object_get_double(json_object_array_get_idx(ap, t));
            double b = json_object_get_double(json_object_array_get_idx(ae, t));
            GPT_CHECK_MSG(fabs(a - b) <= 1e-9, "%s[%zu]: print %.12g, eval %.12g", arrays[k], t, a,
                          b);
        }
    }
    /* and the print is not trivially scored: informative frames, a real SSIM */
    GPT_CHECK(number(sp, "informative_frames") >= 1 && number(sp, "median_ssim") > 0.1);
    json_object_put(p);
    json_object_put(e);
}

/* The lowest SSIM of the informative frames. */
static double
lowest_informative_ssim(json_object *s)
{
    json_object *ssim = member(s, "ssim_per_frame"), *inf = member(s, "informative_per_frame");
    double low = 1;
    for (size_t t = 0; t < json_object_array_length(ssim); t++)
        if (json_object_get_double(json_object_array_get_idx(inf, t)) > 0)
            low = fmin(low, json_object_get_double(json_object_array_get_idx(ssim, t)));
    return low;
}

GP_TEST(thresholds_full_size)
{
    /* The sweep's floors (docs/seen.md: 14 of 20 frames at their own exposure, 14 distinct, 4
     * stops) on every photograph, the print measured at its frames moved to where it shows
     * them (at the frames placed from the gamut, night and interior missed: 18 / 13, 12 / 9) */
    static const struct {
        const char *name;
        int shown, distinct;
        double span, coverage;
    } cases[] = {{"courtyard", 14, 14, 4.0, 0.90}, {"studio", 14, 14, 4.0, 0.90},
                 {"sunrise", 14, 14, 4.0, 0.90},   {"forest", 14, 14, 4.0, 0.90},
                 {"city", 14, 14, 4.0, 0.90},      {"sunset", 14, 14, 4.0, 0.90},
                 {"night", 14, 14, 4.0, 0.90},     {"interior", 14, 14, 4.0, 0.90}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *name = cases[k].name;
        json_object *root = print_photo(name);
        json_object *s = seen_of(root);
        double ssim = number(s, "median_ssim"), cov = number(s, "coverage");
        double de = number(s, "median_de2000"), low = lowest_informative_ssim(s);
        int shown = (int)number(s, "frames_shown"), distinct = (int)number(s, "shown_distinct");
        double span = number(s, "shown_span_stops");
        int informative = (int)number(s, "informative_frames");
        fprintf(stderr,
                "%s: %d frames shown, %d distinct, %.2f stops; %d informative, coverage %.3f, "
                "ssim %.3f (lowest %.3f), de2000 %.2f\n",
                name, shown, distinct, span, informative, cov, ssim, low, de);
        GPT_CHECK_MSG(json_object_array_length(member(s, "shown_exposure_per_frame")) == 20, "%s",
                      name);
        GPT_CHECK_MSG(shown >= cases[k].shown, "%s: %d frames shown", name, shown);
        GPT_CHECK_MSG(distinct >= cases[k].distinct, "%s: %d distinct shown", name, distinct);
        GPT_CHECK_MSG(span >= cases[k].span, "%s: shown span %.2f", name, span);
        GPT_CHECK_MSG(informative >= 18, "%s: %d informative frames", name, informative);
        GPT_CHECK_MSG(cov >= cases[k].coverage, "%s: coverage %.4f", name, cov);
        GPT_CHECK_MSG(ssim >= 0.85, "%s: median SSIM %.4f", name, ssim);
        GPT_CHECK_MSG(de <= 8, "%s: median CIEDE2000 %.3f", name, de);
        GPT_CHECK_MSG(low >= 0.70, "%s: a veiled frame, SSIM %.3f", name, low);
        json_object_put(root);
    }
}

GP_TEST(moved_frames_full_size)
{
    /* print's sweep, on pass 1's samples with the sweep's quicker search, moves the frames
     * where eval --frames-where-shown's, measured on every pixel of the same ink map printed at
     * the placed frames (--keep-frames), moves them: within one step of the sweep (1/8 degree;
     * night and interior exactly, sunset 0.11 degree at most, measured) */
    static const char *const names[] = {"night", "interior", "sunset"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        const char *name = names[k];
        json_object *root = print_photo(name);
        char rel[64], tif[1100], kept[1100], kept_json[1100], moved[1100];
        snprintf(rel, sizeof rel, "hdri/%s.exr", name);
        snprintf(tif, sizeof tif, "%s/%s.tif", gpt_tmpdir(), name);
        snprintf(kept, sizeof kept, "%s/%s-kept.tif", gpt_tmpdir(), name);
        snprintf(kept_json, sizeof kept_json, "%s/%s-kept.json", gpt_tmpdir(), name);
        snprintf(moved, sizeof moved, "%s/%s-moved.json", gpt_tmpdir(), name);
        int rc = gpt_clif("print '%s' -o '%s' --keep-frames --quiet", gpt_data(rel), kept);
        GPT_REQUIRE(rc == 0);
        /* moving the frames leaves the inks as they were */
        GPT_CHECK_MSG(gpt_same_file(tif, kept), "%s: the inks differ", name);
        rc = gpt_clif("eval '%s' --hdr '%s' --exposures '%s' --frames-where-shown "
                      "--report '%s' --quiet",
                      kept, gpt_data(rel), kept_json, moved);
        GPT_CHECK_MSG(rc == 0, "eval %s: %d %s", name, rc, gpt_cli_stderr());
        GPT_REQUIRE(rc == 0);
        json_object *m = json_object_from_file(moved), *kj = json_object_from_file(kept_json);
        GPT_REQUIRE(m != NULL && kj != NULL);
        json_object *va = member(member(m, "viewing"), "half_angles_deg");
        json_object *vp = member(member(root, "viewing"), "half_angles_deg");
        json_object *vk = member(member(kj, "viewing"), "half_angles_deg");
        GPT_REQUIRE(json_object_array_length(va) == 20 && json_object_array_length(vp) == 20);
        double worst = 0;
        int differ = 0;
        for (size_t t = 0; t < 20; t++) {
            double a = json_object_get_double(json_object_array_get_idx(va, t));
            double b = json_object_get_double(json_object_array_get_idx(vp, t));
            worst = fmax(worst, fabs(a - b));
            differ += b != json_object_get_double(json_object_array_get_idx(vk, t));
            if (t > 0)
                GPT_CHECK(b > json_object_get_double(json_object_array_get_idx(vp, t - 1)));
        }
        fprintf(stderr, "%s: print's moved frames within %.3f degree of eval's\n", name, worst);
        GPT_CHECK_MSG(worst <= 0.125, "%s: %.3f degree", name, worst);
        GPT_CHECK_MSG(differ > 0, "%s: the frames did not move", name);
        GPT_CHECK(strcmp(json_object_get_string(member(member(root, "viewing"), "half_angles")),
                         "where shown") == 0);
        /* the frames' own exposures are what the frames are moved to: without them, refused */
        rc = gpt_clif("eval '%s' --hdr '%s' --frames-where-shown --report '%s' --quiet", tif,
                      gpt_data(rel), gpt_tmp("refused.json"));
        GPT_CHECK(rc != 0 && strstr(gpt_cli_stderr(), "needs --exposures") != NULL);
        json_object_put(kj);
        json_object_put(m);
        json_object_put(root);
    }
}

GP_TEST_MAIN(GPT_CASE(ssim_matches_scikit_image), GPT_CASE(ssim_between_references_same_bits),
             GPT_CASE(encode_run_same_bits), GPT_CASE(ciede2000_sharma_pairs),
             GPT_CASE(lab_matches_scikit_image), GPT_CASE(grey_scores_low_print_high),
             GPT_CASE(scaled_target_scores_perfectly), GPT_CASE(one_picture_shows_one_exposure),
             GPT_CASE(distinct_and_monotone), GPT_CASE(eval_reproduces_print),
             GPT_CASE(thresholds_full_size), GPT_CASE(shown_search_matches_whole_grid),
             GPT_CASE(conventional_print_shows_few), GPT_CASE(moved_frames_full_size),
             GPT_CASE(print_moves_frames))
