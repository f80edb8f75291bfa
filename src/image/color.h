/* SPDX-License-Identifier: MIT */
/*
 * Colour conversions (color.c): primaries to Rec.709 through XYZ, and the sRGB encoding of rows.
 */
#ifndef GP_IMAGE_COLOR_H
#define GP_IMAGE_COLOR_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* The matrix from the RGB space of `chromaticities` (rx ry gx gy bx by wx wy) to linear
 * Rec.709 through XYZ, as OpenEXR's RGBtoXYZ and XYZtoRGB do: no white-point adaptation unless
 * the context's config asks for Bradford's. *apply is false for Rec.709 itself (the pixels are
 * left as they are). Returns BAD_INPUT for degenerate primaries. */
gp_status gp__primaries_matrix(gp_ctx *ctx, const char *path, const float chromaticities[8],
                               bool *apply, double m[3][3]);

/* The matrix from CIE XYZ to linear Rec.709 (D65). */
void gp__xyz_matrix(double m[3][3]);

/* Multiplies `pixels` RGB pixels by m, in double, each result rounded to float. */
void gp__rgb_apply_matrix(float *p, size_t pixels, const double m[3][3]);

/* The 3x3 matrix from the RGB space of `chromaticities` to XYZ; false if degenerate. */
bool gp__rgb_to_xyz_matrix(const float chromaticities[8], double m[3][3]);

/* The 3x3 matrix from linear Rec.709 to the RGB space of `chromaticities` (the writer's
 * inverse of gp__image_convert_primaries without adaptation); false if degenerate. */
bool gp__rec709_to_rgb_matrix(const float chromaticities[8], double m[3][3]);

/* Encodes linear float RGB (3 per pixel) as sRGB 8- or 16-bit samples after `scale`. */
void gp__encode_srgb(const float *rgb, size_t pixels, double scale, int bits, void *out);

#endif /* GP_IMAGE_COLOR_H */
