/* SPDX-License-Identifier: MIT */
/* The Ward BRDF: reciprocity, non-negativity, the lobe's peak, and the lobe's albedo from the
 * importance-sampling integrator against an independent quadrature. */
#include "gptest.h"
#include "internal.h"
#include "appearance/ward.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

static void
dir(double theta_deg, double phi_deg, double d[3])
{
    double t = theta_deg * PI / 180, p = phi_deg * PI / 180;
    d[0] = sin(t) * cos(p);
    d[1] = sin(t) * sin(p);
    d[2] = cos(t);
}

static gp_ward
ward_of(double rd, double rs, double alpha)
{
    gp_ward w;
    for (int c = 0; c < 3; c++) {
        w.rho_d[c] = (float)rd;
        w.rho_s[c] = (float)rs;
        w.alpha[c] = (float)alpha;
    }
    return w;
}

/* The lobe's albedo by brute-force quadrature in polar coordinates about the mirror
 * direction (psi = pi s^2 puts the points where the lobe is), independent of the half-vector
 * sampling the library uses. */
static double
albedo_quadrature(double alpha, const double v[3])
{
    double r[3] = {-v[0], -v[1], v[2]};
    double a[3] = {r[2], 0, -r[0]}, b[3] = {0, 1, 0};
    const int ns = 1500, nb = 360;
    double sum = 0;
    for (int i = 0; i < ns; i++) {
        double s = (i + 0.5) / ns, psi = PI * s * s, dpsi = 2 * PI * s / ns;
        for (int j = 0; j < nb; j++) {
            double beta = 2 * PI * (j + 0.5) / nb, l[3];
            for (int c = 0; c < 3; c++)
                l[c] = cos(psi) * r[c] + sin(psi) * (cos(beta) * a[c] + sin(beta) * b[c]);
            if (l[2] <= 0)
                continue;
            gp_ward w = ward_of(0, 1, alpha);
            sum += gp_ward_eval(&w, 0, l, v) * l[2] * sin(psi) * dpsi * (2 * PI / nb);
        }
    }
    return sum;
}

GP_TEST(reciprocity)
{
    gp_ward w = ward_of(0.3, 0.6, 0.15);
    double l[3], v[3];
    for (int i = 0; i < 200; i++) {
        dir(89.0 * ((i * 37) % 100) / 100.0, (i * 53) % 360, l);
        dir(89.0 * ((i * 71) % 100) / 100.0, (i * 29) % 360, v);
        for (int ch = 0; ch < 3; ch++) {
            double a = gp_ward_eval(&w, ch, l, v), b = gp_ward_eval(&w, ch, v, l);
            GPT_CHECK_MSG(fabs(a - b) <= 1e-12 * fabs(a), "%g vs %g", a, b);
        }
    }
}

GP_TEST(non_negative)
{
    const double alphas[] = {0.01, 0.1, 1.0};
    double l[3], v[3];
    for (size_t k = 0; k < 3; k++) {
        gp_ward w = ward_of(0.1, 0.9, alphas[k]);
        for (int i = 0; i < 500; i++) {
            dir(180.0 * ((i * 37) % 101) / 100.0, (i * 53) % 360, l);
            dir(180.0 * ((i * 71) % 101) / 100.0, (i * 29) % 360, v);
            double f = gp_ward_eval(&w, 1, l, v);
            GPT_CHECK(f >= 0 && isfinite(f));
            if (l[2] <= 0 || v[2] <= 0)
                GPT_CHECK(f == 0);
        }
    }
    /* The diffuse term alone is rho_d / pi everywhere above the surface. */
    gp_ward d = ward_of(0.5, 0, 0.1);
    dir(30, 0, l);
    dir(60, 90, v);
    GPT_NEAR(gp_ward_eval(&d, 2, l, v), 0.5 / PI, 1e-7);
}

GP_TEST(peak_at_mirror)
{
    gp_ward w = ward_of(0, 1, 0.1);
    double v[3], l[3];
    dir(40, 0, v);
    dir(40, 180, l);
    double peak = gp_ward_eval(&w, 0, l, v);
    /* At the mirror direction tan(theta_h) = 0: 1 / (4 pi a^2 cos(40 deg)) (alpha is a
     * float, hence the tolerance). */
    GPT_NEAR(peak, 1 / (4 * PI * 0.01 * cos(40 * PI / 180)), 1e-6 * peak);
    /* The half vector leaves the normal in every other direction nearby: the lobe falls. */
    for (int i = 1; i <= 10; i++) {
        double l2[3];
        dir(40 + i, 180, l2);
        GPT_CHECK(w.rho_s[0] * gp__ward_lobe(0.1, l2, v) < w.rho_s[0] * gp__ward_lobe(0.1, l, v));
        dir(40, 180 + 2 * i, l2);
        GPT_CHECK(gp_ward_eval(&w, 0, l2, v) < peak);
    }
}

GP_TEST(albedo_vs_quadrature)
{
    const double alphas[] = {0.02, 0.05, 0.1, 0.2, 0.5, 1.0};
    const double views[] = {0, 45, 75};
    for (size_t i = 0; i < sizeof alphas / sizeof alphas[0]; i++)
        for (size_t j = 0; j < sizeof views / sizeof views[0]; j++) {
            double v[3];
            dir(views[j], 0, v);
            double mine = gp__ward_lobe_albedo(alphas[i], v, 64);
            double ref = albedo_quadrature(alphas[i], v);
            GPT_CHECK_MSG(fabs(mine / ref - 1) < 0.01, "alpha %g view %g: %.6f vs %.6f", alphas[i],
                          views[j], mine, ref);
            fprintf(stderr, "alpha %.2f view %2.0f: integrator %.6f quadrature %.6f (%+.2e)\n",
                    alphas[i], views[j], mine, ref, mine / ref - 1);
        }
}

GP_TEST(energy_warning)
{
    gp_ctx *ctx = gpt_ctx();
    const char *path = gpt_tmp("bright.csv");
    FILE *fp = fopen(path, "w");
    GPT_REQUIRE(fp != NULL);
    fputs("r,g,b,w,rd_r,rd_g,rd_b,rs_r,rs_g,rs_b,alpha_r,alpha_g,alpha_b\n", fp);
    for (int i = 0; i < 16; i++)
        fprintf(fp, "%d,%d,%d,%d,0.5,0.5,0.5,%s,0.4,0.4,0.1,0.1,0.1\n", (i >> 3) & 1 ? 255 : 0,
                (i >> 2) & 1 ? 255 : 0, (i >> 1) & 1 ? 255 : 0, i & 1 ? 255 : 0,
                i == 5 ? "0.6" : "0.4");
    fclose(fp);
    gp_gamut *g;
    GPT_OK(gp_gamut_load(ctx, path, &g));
    GPT_CHECK_MSG(strstr(gpt_last_warning(), "line 7: rd_r + rs_r > 1") != NULL, "%s",
                  gpt_last_warning());
    GPT_CHECK(strstr(gpt_last_warning(), "bright.csv") != NULL);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(reciprocity), GPT_CASE(non_negative), GPT_CASE(peak_at_mirror),
             GPT_CASE(albedo_vs_quadrature), GPT_CASE(energy_warning))
