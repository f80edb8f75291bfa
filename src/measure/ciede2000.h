/* SPDX-License-Identifier: MIT */
/*
 * CIELAB and CIEDE2000 (ciede2000.c, Sharma et al. 2005).
 */
#ifndef GP_MEASURE_CIEDE2000_H
#define GP_MEASURE_CIEDE2000_H

#include "internal.h"

#include <string.h>

/* CIELAB (D65 white, CIE 15) of linear Rec.709 RGB, clamped into [0, 1] first. */
void gp__lab_from_linear(const float rgb[3], double lab[3]);

/* The CIEDE2000 colour difference of two CIELAB colours (kL = kC = kH = 1). */
double gp__ciede2000(const double lab1[3], const double lab2[3]);

#endif /* GP_MEASURE_CIEDE2000_H */
