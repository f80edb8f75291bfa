/* SPDX-License-Identifier: MIT */
/* The appearance table: the directional + ambient closed form, light probes against
 * brute-force Monte Carlo integration, the two scenarios where they coincide, normalization,
 * and gp_appearance_of_ward. */
#include "gptest.h"
#include "internal.h"
#include "appearance/gamut.h"
#include "appearance/viewing.h"
#include "image/image.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static void
dir_deg(double theta_deg, double d[3])
{
    double t = theta_deg * PI / 180;
    d[0] = sin(t);
    d[1] = 0;
    d[2] = cos(t);
}

/* The lobe's albedo by quadrature about the mirror direction (as tests/test_ward.c). */
static double
albedo_quadrature(double alpha, const double v[3])
{
    double r[3] = {-v[0], -v[1], v[2]};
    double a[3] = {r[2], 0, -r[0]}, b[3] = {0, 1, 0};
    const int ns = 1000, nb = 240;
    double sum = 0;
    gp_ward w = {{0, 0, 0}, {1, 1, 1}, {(float)alpha, (float)alpha, (float)alpha}};
    for (int i = 0; i < ns; i++) {
        double s = (i + 0.5) / ns, psi = PI * s * s, dpsi = 2 * PI * s / ns;
        for (int j = 0; j < nb; j++) {
            double beta = 2 * PI * (j + 0.5) / nb, l[3];
            for (int c = 0; c < 3; c++)
                l[c] = cos(psi) * r[c] + sin(psi) * (cos(beta) * a[c] + sin(beta) * b[c]);
            if (l[2] > 0)
                sum += gp_ward_eval(&w, 0, l, v) * l[2] * sin(psi) * dpsi * (2 * PI / nb);
        }
    }
    return sum;
}

/* A 2^4 gamut with the given parameters per sample (rho_s 0 for a pure diffuse one). */
static gp_gamut *
small_gamut(gp_ctx *ctx, bool specular)
{
    gp_gamut_levels lv;
    memset(&lv, 0, sizeof lv);
    for (int c = 0; c < 4; c++) {
        lv.count[c] = 2;
        lv.value[c][1] = 255;
    }
    gp_gamut *g;
    GPT_OK(gp_gamut_create(ctx, &lv, &g));
    gp_ward *s = gp_gamut_samples(g);
    for (size_t k = 0; k < 16; k++)
        for (int ch = 0; ch < 3; ch++) {
            s[k].rho_d[ch] = (float)(0.05 + 0.05 * (double)k + 0.01 * ch);
            s[k].rho_s[ch] = specular ? (float)(0.9 - 0.05 * (double)k) : 0.0f;
            s[k].alpha[ch] = (float)(0.03 * pow(1.25, (double)k) + 0.002 * ch);
        }
    return g;
}

static gp_appearance *
compute(gp_ctx *ctx, const gp_gamut *g, const gp_viewing_config *c)
{
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, c, &vw));
    gp_appearance *a;
    GPT_OK(gp_appearance_compute(ctx, g, vw, &a));
    gp_viewing_destroy(vw);
    return a;
}

/* The un-normalized value of sample k, frame t, channel ch. */
static double
value(const gp_appearance *a, size_t k, int t, int ch)
{
    int T = gp_appearance_frames(a);
    return gp_appearance_table(a)[(k * (size_t)T + (size_t)t) * 3 + (size_t)ch] *
           gp_appearance_normalizer(a, t);
}

GP_TEST(closed_form_diffuse)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g = small_gamut(ctx, false);
    gp_viewing_config c = GP_VIEWING_INIT;
    c.light_rgb[0] = 2;
    c.light_rgb[2] = 0.5;
    c.ambient_ratio = 0.03;
    c.ambient_rgb[1] = 3;
    gp_appearance *a = compute(ctx, g, &c);
    const gp_ward *s = gp_gamut_samples_const(g);
    for (size_t k = 0; k < 16; k++)
        for (int t = 0; t < 20; t++) {
            double th_l = 2 * (45.0 * t / 19) - 45;
            for (int ch = 0; ch < 3; ch++) {
                /* E cos(theta_l) rho_d / pi + L rho_d */
                double want = c.light_rgb[ch] * cos(th_l * PI / 180) * s[k].rho_d[ch] / PI +
                              c.ambient_ratio * c.ambient_rgb[ch] * s[k].rho_d[ch];
                GPT_NEAR(value(a, k, t, ch), want, 1e-6 * want);
            }
        }
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(closed_form_specular)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g = small_gamut(ctx, true);
    const gp_ward *s = gp_gamut_samples_const(g);
    for (int scenario = 0; scenario < 2; scenario++) {
        gp_viewing_config c = GP_VIEWING_INIT;
        c.scenario = (gp_scenario)scenario;
        c.frames = 5;
        c.ambient_ratio = 0.2; /* large, so the ambient term weighs */
        gp_appearance *a = compute(ctx, g, &c);
        for (size_t k = 0; k < 16; k += 3)
            for (int t = 0; t < 5; t++) {
                double th = 45.0 * t / 4, tl, tv;
                if (scenario == 0) {
                    tv = 45;
                    tl = 2 * th - 45;
                } else {
                    tv = 22.5 - th;
                    tl = -(22.5 + th);
                }
                double l[3], v[3];
                dir_deg(tl, l);
                dir_deg(tv, v);
                for (int ch = 0; ch < 3; ch += 2) {
                    double al = s[k].alpha[ch];
                    double want =
                        l[2] * gp_ward_eval(&s[k], ch, l, v) +
                        0.2 * (s[k].rho_d[ch] + s[k].rho_s[ch] * albedo_quadrature(al, v));
                    double got = value(a, k, t, ch);
                    GPT_CHECK_MSG(fabs(got / want - 1) < 2e-3,
                                  "scenario %d sample %zu frame %d ch %d: %.6g vs %.6g", scenario,
                                  k, t, ch, got, want);
                }
            }
        gp_appearance_destroy(a);
    }
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(light_and_tilt_agree)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g = small_gamut(ctx, true);
    /* tilt, separation s, half angle h: view s/2 - h, light -(s/2 + h). The light scenario
     * with view -(s/2 - h) at the same half angle puts light and view at the mirror image,
     * which an isotropic BRDF under uniform ambient cannot tell apart. */
    const double seps[] = {60, 30, 45};
    const double halves[] = {10, 5, 20};
    for (int i = 0; i < 3; i++) {
        gp_viewing_config ct = GP_VIEWING_INIT, cl = GP_VIEWING_INIT;
        ct.scenario = GP_SCENARIO_TILT;
        ct.separation_deg = seps[i];
        ct.frames = cl.frames = 1;
        ct.half_angle_min_deg = ct.half_angle_max_deg = halves[i];
        cl.half_angle_min_deg = cl.half_angle_max_deg = halves[i];
        cl.view_angle_deg = -(seps[i] / 2 - halves[i]);
        ct.ambient_ratio = cl.ambient_ratio = 0.1;
        gp_appearance *at = compute(ctx, g, &ct), *al = compute(ctx, g, &cl);
        for (size_t k = 0; k < 16; k++)
            for (int ch = 0; ch < 3; ch++)
                GPT_NEAR(value(at, k, 0, ch), value(al, k, 0, ch), 1e-5 * value(al, k, 0, ch));
        gp_appearance_destroy(at);
        gp_appearance_destroy(al);
    }
    /* With a probe the two coincide where the print has not turned: half angle 0. */
    gp_viewing_config ct = GP_VIEWING_INIT, cl = GP_VIEWING_INIT;
    ct.probe_path = cl.probe_path = gpt_data("hdri/studio.exr");
    ct.scenario = GP_SCENARIO_TILT;
    ct.separation_deg = 60;
    cl.view_angle_deg = 30;
    ct.frames = cl.frames = 1;
    ct.ambient_ratio = cl.ambient_ratio = 1;
    gp_appearance *at = compute(ctx, g, &ct), *al = compute(ctx, g, &cl);
    for (size_t k = 0; k < 16; k++)
        for (int ch = 0; ch < 3; ch++)
            GPT_NEAR(value(at, k, 0, ch), value(al, k, 0, ch), 1e-5 * value(al, k, 0, ch));
    gp_appearance_destroy(at);
    gp_appearance_destroy(al);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

/* What the reference integrates: a probe as piecewise-constant pixels. */
typedef struct ref_probe {
    int w, h;
    const float *px;
    double mean; /* mean luminance over the sphere */
} ref_probe;

/* Brute-force Monte Carlo over the probe's pixels: each pixel's solid angle is integrated by
 * jittered samples (9 where the lobes are, near the mirror direction; 1 elsewhere), the BRDF
 * times the cosine evaluated at each, for `nk` inks at once. Independent of the library's
 * importance sampling, node table and bright-pixel split. */
static void
reference(const ref_probe *p, double rotate, double tilt, const double v[3], const gp_ward *inks,
          int nk, double scale, double (*out)[3])
{
    double ct = cos(tilt), st = sin(tilt);
    double r[3] = {-v[0], -v[1], v[2]}; /* mirror direction, print frame */
    double rw[3] = {ct * r[0] + st * r[2], r[1], -st * r[0] + ct * r[2]};
    for (int k = 0; k < nk; k++)
        out[k][0] = out[k][1] = out[k][2] = 0;
    unsigned seed = 12345;
    for (int j = 0; j < p->h; j++)
        for (int i = 0; i < p->w; i++) {
            double th = PI * (j + 0.5) / p->h, ph = 2 * PI * ((i + 0.5) / p->w - 0.5) + rotate;
            double d[3] = {sin(th) * cos(ph), sin(th) * sin(ph), cos(th)};
            double near = d[0] * rw[0] + d[1] * rw[1] + d[2] * rw[2];
            int n = near > cos(0.25) ? 3 : 1;
            double omega_sub = (2 * PI / p->w) * (PI / p->h) / (n * n);
            const float *L = p->px + 3 * ((size_t)j * (size_t)p->w + (size_t)i);
            for (int a = 0; a < n; a++)
                for (int b = 0; b < n; b++) {
                    double uu = (i + (a + rand_r(&seed) / (RAND_MAX + 1.0)) / n) / p->w;
                    double vv = (j + (b + rand_r(&seed) / (RAND_MAX + 1.0)) / n) / p->h;
                    double t2 = PI * vv, p2 = 2 * PI * (uu - 0.5) + rotate;
                    double dw[3] = {sin(t2) * cos(p2), sin(t2) * sin(p2), cos(t2)};
                    double l[3] = {ct * dw[0] - st * dw[2], dw[1], st * dw[0] + ct * dw[2]};
                    if (l[2] <= 0)
                        continue;
                    double wgt = l[2] * sin(t2) * omega_sub * scale / p->mean;
                    for (int k = 0; k < nk; k++)
                        for (int ch = 0; ch < 3; ch++)
                            out[k][ch] += gp_ward_eval(&inks[k], ch, l, v) * wgt * L[ch];
                }
        }
}

static void
probe_case(const char *name, gp_scenario scenario, double rotate_deg, double *worst)
{
    gp_ctx *ctx = gpt_ctx();
    char rel[64];
    snprintf(rel, sizeof rel, "hdri/%s.exr", name);
    const char *path = gpt_data(rel);
    gp_image *img;
    GPT_OK(gp_image_read(ctx, path, &img));
    ref_probe rp = {gp_image_width(img), gp_image_height(img), gp_image_pixels_const(img), 0};
    for (int j = 0; j < rp.h; j++) {
        double omega = 2 * PI / rp.w * (cos(PI * j / rp.h) - cos(PI * (j + 1) / rp.h));
        for (int i = 0; i < rp.w; i++)
            rp.mean += gp_luminance(rp.px + 3 * ((size_t)j * (size_t)rp.w + (size_t)i)) * omega;
    }
    rp.mean /= 4 * PI;
    gp_gamut *g;
    GPT_OK(gp_gamut_virtual(ctx, NULL, 4, &g));
    gp_viewing_config c = GP_VIEWING_INIT;
    c.scenario = scenario;
    c.probe_path = path;
    c.probe_rotate_deg = rotate_deg;
    c.light_rgb[0] = c.light_rgb[1] = c.light_rgb[2] = 0; /* the probe alone */
    c.ambient_ratio = 1;
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    gp_appearance *a;
    GPT_OK(gp_appearance_compute(ctx, g, vw, &a));
    /* bare foil, cyan on foil, half white, full white, white under black, a mixture */
    /* k = ((ir * 4 + ig) * 4 + ib) * 4 + iw */
    const size_t ks[] = {252, 60, 254, 255, 3, 158};
    enum { NK = sizeof ks / sizeof ks[0] };
    gp_ward inks[NK];
    for (int k = 0; k < NK; k++)
        inks[k] = gp_gamut_samples_const(g)[ks[k]];
    const int frames[] = {0, 9, 19};
    for (int f = 0; f < 3; f++) {
        int t = frames[f];
        double tl, tv;
        gp_viewing_angles_deg(vw, t, &tl, &tv);
        double v[3];
        dir_deg(tv, v);
        double ref[NK][3];
        reference(&rp, rotate_deg * PI / 180, gp__viewing_tilt(vw, t), v, inks, NK, 1.0, ref);
        for (int k = 0; k < NK; k++)
            for (int ch = 0; ch < 3; ch++) {
                double got = value(a, ks[k], t, ch), rel_err = got / ref[k][ch] - 1;
                if (fabs(rel_err) > *worst)
                    *worst = fabs(rel_err);
                GPT_CHECK_MSG(fabs(rel_err) < 0.02,
                              "%s scenario %d frame %d sample %zu ch %d: %.6g vs brute force "
                              "%.6g (%+.2f%%)",
                              name, (int)scenario, t, ks[k], ch, got, ref[k][ch], 100 * rel_err);
            }
    }
    gp_appearance_destroy(a);
    gp_viewing_destroy(vw);
    gp_gamut_destroy(g);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(probe_vs_monte_carlo)
{
    double worst = 0;
    probe_case("studio", GP_SCENARIO_LIGHT, 0, &worst);
    probe_case("sunset", GP_SCENARIO_LIGHT, 90, &worst);
    probe_case("studio", GP_SCENARIO_TILT, 30, &worst);
    probe_case("sunrise", GP_SCENARIO_TILT, 0, &worst);
    fprintf(stderr, "largest difference from brute force: %.3f%%\n", 100 * worst);
}

GP_TEST(normalization)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g = small_gamut(ctx, true);
    gp_viewing_config c = GP_VIEWING_INIT;
    /* The default, white: the gamut's white (its last sample) has luminance 1 in every frame,
     * what brighter samples reach is kept (the display clips it), and the divisor is the
     * white's own luminance, falling away from the mirror. */
    GPT_CHECK(c.normalize == GP_NORMALIZE_WHITE);
    gp_appearance *a = compute(ctx, g, &c);
    const float *A = gp_appearance_table(a);
    float above = 0;
    for (int t = 0; t < 20; t++) {
        GPT_NEAR(gp_luminance(A + (15 * 20 + (size_t)t) * 3), 1.0, 1e-6);
        for (size_t k = 0; k < 16; k++)
            for (int ch = 0; ch < 3; ch++)
                above = fmaxf(above, A[(k * 20 + (size_t)t) * 3 + (size_t)ch]);
    }
    GPT_CHECK(above > 1.0f);
    GPT_CHECK(gp_appearance_normalizer(a, 0) > gp_appearance_normalizer(a, 19));
    gp_appearance_destroy(a);
    c.normalize = GP_NORMALIZE_GLOBAL;
    a = compute(ctx, g, &c);
    A = gp_appearance_table(a);
    float top = 0;
    for (size_t i = 0; i < 16 * 20 * 3; i++)
        top = A[i] > top ? A[i] : top;
    GPT_NEAR(top, 1.0, 1e-6);
    for (int t = 1; t < 20; t++)
        GPT_CHECK(gp_appearance_normalizer(a, t) == gp_appearance_normalizer(a, 0));
    gp_appearance_destroy(a);
    c.normalize = GP_NORMALIZE_FRAME;
    a = compute(ctx, g, &c);
    A = gp_appearance_table(a);
    for (int t = 0; t < 20; t++) {
        float m = 0;
        for (size_t k = 0; k < 16; k++)
            for (int ch = 0; ch < 3; ch++)
                m = fmaxf(m, A[(k * 20 + (size_t)t) * 3 + (size_t)ch]);
        GPT_NEAR(m, 1.0, 1e-6);
    }
    GPT_CHECK(gp_appearance_normalizer(a, 0) > gp_appearance_normalizer(a, 19));
    gp_appearance_destroy(a);
    /* A gamut that reflects nothing cannot be normalized. */
    gp_ward *s = gp_gamut_samples(g);
    memset(s, 0, 16 * sizeof *s);
    for (size_t k = 0; k < 16; k++)
        s[k].alpha[0] = s[k].alpha[1] = s[k].alpha[2] = 0.1f;
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    gp_appearance *none = (gp_appearance *)1;
    GPT_CHECK(gp_appearance_compute(ctx, g, vw, &none) == GP_ERR_INVALID_ARG && none == NULL);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "frame 0: no gamut sample reflects") != NULL);
    gp_viewing_destroy(vw);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(of_ward)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g = small_gamut(ctx, true);
    gp_viewing_config c = GP_VIEWING_INIT;
    c.ambient_ratio = 0.2;
    gp_appearance *a = compute(ctx, g, &c);
    const gp_ward *s = gp_gamut_samples_const(g);
    float out[20 * 3];
    for (size_t k = 0; k < 16; k++) {
        gp_appearance_of_ward(a, &s[k], out);
        for (int i = 0; i < 60; i++)
            GPT_NEAR(out[i], gp_appearance_table(a)[k * 60 + (size_t)i],
                     1e-6 * gp_appearance_table(a)[k * 60 + (size_t)i] + 1e-12);
    }
    /* A rougher lobe than any sample: computed, not clamped to the table. */
    gp_ward rough = {{0.1f, 0.1f, 0.1f}, {0.5f, 0.5f, 0.5f}, {1.5f, 1.5f, 1.5f}};
    gp_appearance_of_ward(a, &rough, out);
    for (int t = 0; t < 20; t += 6) {
        double l[3], v[3];
        dir_deg(2 * (45.0 * t / 19) - 45, l);
        dir_deg(45, v);
        double want =
            l[2] * gp_ward_eval(&rough, 1, l, v) + 0.2 * (0.1 + 0.5 * albedo_quadrature(1.5, v));
        GPT_NEAR(out[t * 3 + 1] * gp_appearance_normalizer(a, t), want, 2e-3 * want);
    }
    gp_appearance_destroy(a);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(allocation_failures)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g = small_gamut(ctx, true);
    gp_viewing_config c = GP_VIEWING_INIT;
    gp_viewing *vw;
    GPT_OK(gp_viewing_create(ctx, &c, &vw));
    for (long n = 1; n < 20; n++) {
        gpt_fail_allocation(n);
        gp_appearance *a = NULL;
        gp_status st = gp_appearance_compute(ctx, g, vw, &a);
        gpt_fail_allocation(0);
        GPT_CHECK(st == GP_OK || st == GP_ERR_NOMEM);
        GPT_CHECK((st == GP_OK) == (a != NULL));
        gp_appearance_destroy(a);
        if (st == GP_OK)
            break;
    }
    gp_viewing_destroy(vw);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

/* The table for some samples only: those rows, and the white's, bit for bit the whole table's,
 * the others absent; under another normalization than the white's, the whole table. The same
 * when the table is made again into one made before, for other frames, as many (5) and fewer
 * (3). */
GP_TEST(some_samples_only)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    GPT_OK(gp_gamut_virtual(ctx, NULL, 6, &g));
    const size_t n = gp_gamut_sample_count(g), white = gp__gamut_white_sample(g);
    uint8_t *needed = calloc(n, 1);
    GPT_REQUIRE(needed != NULL);
    for (size_t k = 3; k < n; k += 97)
        needed[k] = 1;
    for (int normalize = 0; normalize < 3; normalize++) {
        gp_appearance *some = NULL;
        static const struct {
            int frames;
            double lo, hi;
        } views[] = {{5, 4, 12}, {5, 6, 20}, {3, 5, 9}};
        for (size_t i = 0; i < sizeof views / sizeof views[0]; i++) {
            const int frames = views[i].frames;
            const size_t dims = 3 * (size_t)frames;
            gp_viewing_config vc = GP_VIEWING_INIT;
            vc.frames = frames;
            vc.half_angle_min_deg = views[i].lo;
            vc.half_angle_max_deg = views[i].hi;
            vc.normalize = (gp_normalize)normalize;
            gp_viewing *v;
            GPT_OK(gp_viewing_create(ctx, &vc, &v));
            gp_appearance *all;
            GPT_OK(gp_appearance_compute(ctx, g, v, &all));
            GPT_OK(gp__appearance_compute_some(ctx, g, v, needed, &some));
            GPT_CHECK(gp_appearance_frames(some) == frames);
            const float *ta = gp_appearance_table(all), *ts = gp_appearance_table(some);
            const uint32_t *rows = gp__appearance_rows(some);
            const bool masked = vc.normalize == GP_NORMALIZE_WHITE;
            GPT_CHECK(masked ? rows != NULL : rows == NULL);
            size_t same = 0, want = 0, absent = 0, missing = 0;
            for (size_t k = 0; k < n; k++) {
                const bool kept = !masked || needed[k] || k == white;
                const size_t r = rows ? rows[k] : k;
                absent += !kept && r == UINT32_MAX;
                missing += kept && r == UINT32_MAX;
                if (!kept || r == UINT32_MAX)
                    continue;
                want += dims;
                for (size_t d = 0; d < dims; d++)
                    same += ts[r * dims + d] == ta[k * dims + d];
            }
            GPT_CHECK_MSG(same == want, "normalize %d, viewing %zu: %zu of %zu values", normalize,
                          i, same, want);
            GPT_CHECK(missing == 0);
            GPT_CHECK(masked ? absent > 0 && want < n * dims : want == n * dims);
            for (int t = 0; t < frames; t++)
                GPT_CHECK(gp_appearance_normalizer(some, t) == gp_appearance_normalizer(all, t));
            gp_appearance_destroy(all);
            gp_viewing_destroy(v);
        }
        /* more frames than the table was made for: refused */
        gp_viewing_config vc = GP_VIEWING_INIT;
        vc.frames = 6;
        gp_viewing *v;
        GPT_OK(gp_viewing_create(ctx, &vc, &v));
        GPT_CHECK(gp__appearance_compute_some(ctx, g, v, needed, &some) == GP_ERR_INVALID_ARG);
        gp_viewing_destroy(v);
        gp_appearance_destroy(some);
    }
    free(needed);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(closed_form_diffuse), GPT_CASE(closed_form_specular),
             GPT_CASE(light_and_tilt_agree), GPT_CASE(probe_vs_monte_carlo),
             GPT_CASE(normalization), GPT_CASE(of_ward), GPT_CASE(allocation_failures),
             GPT_CASE(some_samples_only))
