/* SPDX-License-Identifier: MIT */
/*
 * The isotropic Ward BRDF (Ward 1992; docs/design.md, "The model") and the integrals of its
 * specular lobe that the appearance table needs: importance sampling of the half vector and the
 * directional-hemispherical albedo of the lobe.
 */
#include "internal.h"
#include "appearance/ward.h"

#include <math.h>

#define PI 3.14159265358979323846

double
gp__ward_lobe(double alpha, const double l[3], const double v[3])
{
    double ci = l[2], co = v[2];
    if (ci <= 0 || co <= 0 || !(alpha > 0))
        return 0;
    double h[3] = {l[0] + v[0], l[1] + v[1], l[2] + v[2]};
    double hh = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
    if (hh <= 0)
        return 0;
    /* tan^2 of the half angle from the half vector's components, without normalizing it. */
    double hz2 = h[2] * h[2];
    double tan2 = (hh - hz2) / hz2;
    double a2 = alpha * alpha;
    return exp(-tan2 / a2) / (4.0 * PI * a2 * sqrt(ci * co));
}

bool
gp__ward_sample(double alpha, const double v[3], double u1, double u2, double l[3], double *weight)
{
    /* Walter 2005, "Notes on the Ward BRDF": the half vector's density
     * exp(-tan^2/a^2) / (pi a^2 cos^3) is sampled exactly by tan^2 = -a^2 ln(u1), phi = 2 pi u2.
     * With p(l) = p(h) / (4 v.h), lobe * cos(theta_l) / p(l) = (v.h) cos^3(theta_h)
     * sqrt(cos(theta_l) / cos(theta_v)): the exponential cancels. */
    double tan2 = -alpha * alpha * log(u1);
    double cos_h = 1.0 / sqrt(1.0 + tan2), sin_h = sqrt(tan2) * cos_h;
    double phi = 2.0 * PI * u2;
    double h[3] = {sin_h * cos(phi), sin_h * sin(phi), cos_h};
    double vh = v[0] * h[0] + v[1] * h[1] + v[2] * h[2];
    *weight = 0;
    if (vh <= 0)
        return false;
    for (int i = 0; i < 3; i++)
        l[i] = 2.0 * vh * h[i] - v[i];
    if (l[2] <= 0 || v[2] <= 0)
        return false;
    *weight = vh * cos_h * cos_h * cos_h * sqrt(l[2] / v[2]);
    return true;
}

double
gp__ward_lobe_albedo(double alpha, const double v[3], int n)
{
    /* A view in the x-z plane makes the integrand symmetric in phi, so half the azimuths with
     * twice the strata in u1 give the same estimate with better stratification. The strata
     * are those of gp__ward_sample, with its logarithm and trigonometry hoisted out of the
     * inner loop: the appearance table calls this once per roughness node and frame. */
    bool in_plane = fabs(v[1]) < 1e-12;
    int n1 = in_plane ? 2 * n : n, n2 = in_plane ? (n / 2 > 0 ? n / 2 : 1) : n;
    double span = in_plane ? 0.5 : 1.0;
    double cphi[512], sphi[512];
    if (n2 > 512)
        n2 = 512;
    for (int j = 0; j < n2; j++) {
        double phi = 2.0 * PI * (j + 0.5) / n2 * span;
        cphi[j] = cos(phi);
        sphi[j] = sin(phi);
    }
    double sum = 0;
    for (int i = 0; i < n1; i++) {
        double tan2 = -alpha * alpha * log((i + 0.5) / n1);
        double cos_h = 1.0 / sqrt(1.0 + tan2), sin_h = sqrt(tan2) * cos_h;
        double c3 = cos_h * cos_h * cos_h;
        double row = 0;
        for (int j = 0; j < n2; j++) {
            double vh = sin_h * (v[0] * cphi[j] + v[1] * sphi[j]) + v[2] * cos_h;
            if (vh <= 0)
                continue;
            double lz = 2.0 * vh * cos_h - v[2];
            if (lz <= 0)
                continue;
            row += vh * sqrt(lz);
        }
        sum += row * c3;
    }
    return v[2] > 0 ? sum / sqrt(v[2]) / ((double)n1 * (double)n2) : 0;
}

double
gp_ward_eval(const gp_ward *ward, int ch, const double l[3], const double v[3])
{
    if (!ward || ch < 0 || ch > 2 || !l || !v || l[2] <= 0 || v[2] <= 0)
        return 0;
    return ward->rho_d[ch] / PI + ward->rho_s[ch] * gp__ward_lobe(ward->alpha[ch], l, v);
}
