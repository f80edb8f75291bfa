/* SPDX-License-Identifier: MIT */
/*
 * The isotropic Ward BRDF's specular lobe and its integrals (ward.c).
 */
#ifndef GP_APPEARANCE_WARD_H
#define GP_APPEARANCE_WARD_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* The specular lobe of the isotropic Ward BRDF without rho_s, for unit l and v about the
 * normal (0, 0, 1): exp(-tan^2(th)/a^2) / (4 pi a^2 sqrt(cos(ti) cos(to))); 0 below. */
double gp__ward_lobe(double alpha, const double l[3], const double v[3]);

/* One importance sample of the lobe from (u1, u2) in (0, 1]: sets l and the weight
 * lobe * cos(theta_l) / pdf(l); false (weight 0) if l falls below the surface. */
bool gp__ward_sample(double alpha, const double v[3], double u1, double u2, double l[3],
                     double *weight);

/* The directional-hemispherical albedo of the lobe (rho_s = 1) seen from v: the integral of
 * lobe * cos(theta_l) over the hemisphere, by n x n stratified importance samples. */
double gp__ward_lobe_albedo(double alpha, const double v[3], int n);

#endif /* GP_APPEARANCE_WARD_H */
