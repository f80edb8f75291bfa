/* SPDX-License-Identifier: MIT */
/*
 * The measures (docs/design.md, "Measures") against a per-pixel computation written here from the
 * definitions, the exposure fit of gp_evaluate, and the report JSON (keys, round trip, errors).
 */
#include "gptest.h"
#include "image/image.h"

#include <json-c/json.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void
setup(gp_ctx *ctx, int levels, int frames, gp_gamut **g, gp_viewing **v, gp_appearance **a)
{
    GPT_OK(gp_gamut_virtual(ctx, NULL, levels, g));
    gp_viewing_config vc = GP_VIEWING_INIT;
    vc.frames = frames;
    GPT_OK(gp_viewing_create(ctx, &vc, v));
    GPT_OK(gp_appearance_compute(ctx, *g, *v, a));
}

/* A random ink map: smooth in places (so neighbours share inks) and noisy elsewhere. */
static gp_inkmap *
random_inks(gp_ctx *ctx, int w, int h, unsigned seed)
{
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, w, h, &m));
    uint8_t *d = gp_inkmap_data(m);
    srand(seed);
    for (int i = 0; i < w * h; i++)
        for (int c = 0; c < 4; c++)
            d[i * 4 + c] = (uint8_t)((i % 5 == 0 && i > 0) ? d[(i - 1) * 4 + c] : rand() % 256);
    return m;
}

static double
lum(double r, double g, double b)
{
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

GP_TEST(measures_match_definition)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "interior", 40, 20);
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    setup(ctx, 5, 6, &g, &v, &a);
    gp_inkmap *m = random_inks(ctx, 40, 20, 3);
    double s[6] = {3.5, 2, 0.5, -1, -2.5, -4};
    gp_metrics got = GP_METRICS_INIT;
    GPT_OK(gp_metrics_compute(ctx, img, g, a, m, s, &got));
    gp_image_stats st = GP_IMAGE_STATS_INIT;
    GPT_OK(gp_image_compute_stats(img, &st));
    const float *px = gp_image_pixels_const(img);
    const uint8_t *q = gp_inkmap_data_const(m);
    int n = 40 * 20;
    double *real = malloc(sizeof(double) * 18 * (size_t)n);
    GPT_REQUIRE(real);
    double frame_sq[6] = {0}, total = 0;
    for (int i = 0; i < n; i++) {
        gpt_realize(g, a, q + i * 4, real + i * 18);
        for (int t = 0; t < 6; t++)
            for (int c = 0; c < 3; c++) {
                double target = fmin(exp2(s[t]) * px[i * 3 + c] / st.key, 1);
                double e = real[i * 18 + t * 3 + c] - target;
                frame_sq[t] += e * e;
                total += e * e;
            }
    }
    GPT_NEAR(got.rmse, sqrt(total / (n * 18.0)), 1e-6);
    for (int t = 0; t < 6; t++)
        GPT_NEAR(got.rmse_per_frame[t], sqrt(frame_sq[t] / (n * 3.0)), 1e-6);
    GPT_NEAR(got.exposure_span_stops, 7.5, 1e-12);
    GPT_NEAR(got.image_range_stops, st.range_stops, 1e-12);
    /* inversions: 4-neighbour pairs, HDR luminances more than 5% apart, print order opposite */
    long pairs = 0, inverted = 0;
    for (int y = 0; y < 20; y++)
        for (int x = 0; x < 40; x++)
            for (int dir = 0; dir < 2; dir++) {
                int nx = x + (dir == 0), ny = y + (dir == 1);
                if (nx >= 40 || ny >= 20)
                    continue;
                int i = y * 40 + x, j = ny * 40 + nx;
                double ya = lum(px[i * 3], px[i * 3 + 1], px[i * 3 + 2]);
                double yb = lum(px[j * 3], px[j * 3 + 1], px[j * 3 + 2]);
                if (!(fabs(ya - yb) > 0.05 * fmax(ya, yb)))
                    continue;
                pairs++;
                for (int t = 0; t < 6; t++) {
                    double pa = lum(real[i * 18 + t * 3], real[i * 18 + t * 3 + 1],
                                    real[i * 18 + t * 3 + 2]);
                    double pb = lum(real[j * 18 + t * 3], real[j * 18 + t * 3 + 1],
                                    real[j * 18 + t * 3 + 2]);
                    if ((ya - yb) * (pa - pb) < 0 && fabs(pa - pb) > 1e-6)
                        inverted++;
                }
            }
    GPT_REQUIRE(pairs > 100);
    /* float rounding may flip pairs whose print luminances are within 1e-6: allow them */
    GPT_NEAR(got.inversion_rate, (double)inverted / ((double)pairs * 6.0),
             2.0 / ((double)pairs * 6.0) + 1e-3);
    GPT_CHECK(got.inversion_rate > 0.05); /* random inks invert often */
    free(real);
    gp_inkmap_destroy(m);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(evaluate_fit_is_optimal)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "sunset", 48, 24);
    /* The fit is exact over the colour table (every cell at its mean colour): with each pixel
     * at its cell's centre, 2^(k / 4), every cell holds one colour and the fit is the per-pixel
     * optimum that the nudges below test. */
    float *px = gp_image_pixels(img);
    for (int i = 0; i < 48 * 24 * 3; i++)
        if (px[i] > 0)
            px[i] = exp2f(rintf(log2f(px[i]) * 4) / 4);
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    setup(ctx, 5, 5, &g, &v, &a);
    gp_optimize_config c = GP_OPTIMIZE_INIT;
    c.iterations = 3;
    gp_solution *opt;
    GPT_OK(gp_optimize(ctx, img, g, a, &c, &opt));
    gp_solution *fit, *given;
    GPT_OK(gp_evaluate(ctx, img, g, a, gp_solution_inkmap(opt), NULL, &fit));
    GPT_OK(
        gp_evaluate(ctx, img, g, a, gp_solution_inkmap(opt), gp_solution_exposures(opt), &given));
    /* given exposures reproduce the optimizer's measures exactly */
    GPT_NEAR(gp_solution_metrics(given)->rmse, gp_solution_metrics(opt)->rmse, 1e-12);
    GPT_NEAR(gp_solution_metrics(given)->inversion_rate, gp_solution_metrics(opt)->inversion_rate,
             1e-12);
    GPT_CHECK(gp_solution_exposures_given(given) == 1 && gp_solution_exposures_given(fit) == 0);
    /* the free fit is at least as good in every frame, and no nudge improves it */
    const gp_metrics *mf = gp_solution_metrics(fit);
    GPT_CHECK(mf->rmse <= gp_solution_metrics(opt)->rmse + 1e-12);
    for (int t = 0; t < 5; t++) {
        for (int sign = -1; sign <= 1; sign += 2) {
            double e[5];
            memcpy(e, gp_solution_exposures(fit), sizeof e);
            e[t] += sign * 0.02;
            gp_metrics m = GP_METRICS_INIT;
            GPT_OK(gp_metrics_compute(ctx, img, g, a, gp_solution_inkmap(opt), e, &m));
            GPT_CHECK_MSG(m.rmse_per_frame[t] >= mf->rmse_per_frame[t] - 1e-7, "%.9f < %.9f",
                          m.rmse_per_frame[t], mf->rmse_per_frame[t]);
        }
    }
    GPT_CHECK(strcmp(gp_solution_method(fit), "eval") == 0);
    GPT_CHECK(gp_solution_iteration_count(fit) == 0);
    gp_solution_destroy(fit);
    gp_solution_destroy(given);
    gp_solution_destroy(opt);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(sizes_differ)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 4, 3, &img));
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    setup(ctx, 3, 4, &g, &v, &a);
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, 3, 4, &m));
    gp_solution *s = (gp_solution *)1;
    GPT_CHECK(gp_evaluate(ctx, img, g, a, m, NULL, &s) == GP_ERR_INVALID_ARG);
    GPT_CHECK(s == NULL);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "sizes differ") != NULL);
    double e[4] = {0, 0, 0, 0};
    gp_metrics mm = GP_METRICS_INIT;
    GPT_CHECK(gp_metrics_compute(ctx, img, g, a, m, e, &mm) == GP_ERR_INVALID_ARG);
    gp_inkmap_destroy(m);
    GPT_OK(gp_inkmap_create(ctx, 4, 3, &m));
    e[2] = NAN;
    GPT_CHECK(gp_evaluate(ctx, img, g, a, m, e, &s) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "frame 2") != NULL);
    gp_inkmap_destroy(m);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

static char *
slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp);
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    GPT_REQUIRE(s && fread(s, 1, (size_t)n, fp) == (size_t)n);
    s[n] = 0;
    fclose(fp);
    return s;
}

GP_TEST(report_round_trip)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "city", 32, 16);
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    setup(ctx, 4, 7, &g, &v, &a);
    gp_optimize_config c = GP_OPTIMIZE_INIT;
    c.iterations = 3;
    gp_solution *s;
    GPT_OK(gp_optimize(ctx, img, g, a, &c, &s));
    gp_report_source src = GP_REPORT_SOURCE_INIT;
    src.input_path = "dir/\"quoted\"\\name\n.exr";
    src.image = img;
    src.gamut = g;
    src.viewing = v;
    const char *path = gpt_tmp("r.json");
    GPT_OK(gp_report_write(ctx, path, &src, s));
    char *text = slurp(path);
    json_object *root = json_tokener_parse(text);
    GPT_REQUIRE(root && json_object_is_type(root, json_type_object));
    static const char *const keys[8] = {"input",      "gamut",     "viewing", "method",
                                        "iterations", "exposures", "metrics", "timing_s"};
    int k = 0;
    json_object_object_foreach(root, key, val)
    {
        (void)val;
        GPT_CHECK_MSG(k < 8 && strcmp(key, keys[k]) == 0, "key %d is %s", k, key);
        k++;
    }
    GPT_CHECK(k == 8);
    json_object *input, *pathv, *metrics, *rmse, *iters;
    GPT_REQUIRE(json_object_object_get_ex(root, "input", &input));
    GPT_REQUIRE(json_object_object_get_ex(input, "path", &pathv));
    GPT_CHECK(strcmp(json_object_get_string(pathv), src.input_path) == 0);
    GPT_REQUIRE(json_object_object_get_ex(root, "metrics", &metrics));
    GPT_REQUIRE(json_object_object_get_ex(metrics, "rmse", &rmse));
    GPT_CHECK(json_object_get_double(rmse) == gp_solution_metrics(s)->rmse);
    GPT_REQUIRE(json_object_object_get_ex(root, "iterations", &iters));
    GPT_CHECK((int)json_object_array_length(iters) == gp_solution_iteration_count(s));
    /* no non-finite value (as a value: "informative_frames" is a key) */
    GPT_CHECK(strstr(text, ": nan") == NULL && strstr(text, ": inf") == NULL &&
              strstr(text, ": -inf") == NULL && strstr(text, "-nan") == NULL);
    json_object *seen, *ssim;
    GPT_REQUIRE(json_object_object_get_ex(metrics, "seen", &seen));
    GPT_REQUIRE(json_object_object_get_ex(seen, "median_ssim", &ssim));
    GPT_CHECK(json_object_get_double(ssim) == gp_solution_metrics(s)->seen.median_ssim);
    json_object_put(root);
    free(text);
    /* the exposures read back exactly */
    double e[16];
    int n = 0;
    GPT_OK(gp_report_read_exposures(ctx, path, e, 16, &n));
    GPT_REQUIRE(n == 7);
    for (int t = 0; t < 7; t++)
        GPT_CHECK(e[t] == gp_solution_exposures(s)[t]);
    gp_solution_destroy(s);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(read_exposures_errors)
{
    gp_ctx *ctx = gpt_ctx();
    double e[4];
    int n = -1;
    const char *p = gpt_tmp("bad.json");
    struct {
        const char *text, *needle;
    } cases[] = {{"{\"exposures\": [1, 2", "not JSON"},
                 {"{\"other\": 1}", "no \"exposures\""},
                 {"{\"exposures\": {\"a\": 1}}", "not an array"},
                 {"[1, \"x\"]", "exposure 1 is not a number"},
                 {"[1, 2, 3, 4, 5]", "5 exposures"},
                 {"[]", "0 exposures"},
                 {"[1e308, 0]", "exposure 0 is"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        gpt_write_file(p, cases[i].text, strlen(cases[i].text));
        GPT_CHECK(gp_report_read_exposures(ctx, p, e, 4, &n) == GP_ERR_BAD_INPUT);
        GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), p) != NULL &&
                          strstr(gp_ctx_last_error(ctx), cases[i].needle) != NULL,
                      "%s -> %s", cases[i].text, gp_ctx_last_error(ctx));
    }
    GPT_CHECK(gp_report_read_exposures(ctx, gpt_tmp("missing.json"), e, 4, &n) == GP_ERR_IO);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "missing.json") != NULL);
    gpt_write_file(p, "[1.5, -2, 3]", 12);
    GPT_OK(gp_report_read_exposures(ctx, p, e, 4, &n));
    GPT_CHECK(n == 3 && e[0] == 1.5 && e[1] == -2 && e[2] == 3);
    gpt_ctx_destroy(ctx);
}

GP_TEST(black_report_has_no_nan)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_create(ctx, 5, 5, &img));
    gp_gamut *g;
    gp_viewing *v;
    gp_appearance *a;
    setup(ctx, 3, 1, &g, &v, &a);
    gp_solution *s;
    GPT_OK(gp_optimize(ctx, img, g, a, NULL, &s));
    gp_report_source src = GP_REPORT_SOURCE_INIT;
    src.input_path = "black";
    src.image = img;
    src.gamut = g;
    src.viewing = v;
    const char *path = gpt_tmp("b.json");
    GPT_OK(gp_report_write(ctx, path, &src, s));
    char *text = slurp(path);
    GPT_CHECK(strstr(text, "nan") == NULL && strstr(text, "\"rmse\": null") == NULL);
    json_object *root = json_tokener_parse(text);
    GPT_CHECK(root != NULL);
    json_object_put(root);
    free(text);
    gp_solution_destroy(s);
    gp_appearance_destroy(a);
    gp_viewing_destroy(v);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(measures_match_definition), GPT_CASE(evaluate_fit_is_optimal),
             GPT_CASE(sizes_differ), GPT_CASE(report_round_trip), GPT_CASE(read_exposures_errors),
             GPT_CASE(black_report_has_no_nan))
