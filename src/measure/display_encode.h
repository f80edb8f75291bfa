/* SPDX-License-Identifier: MIT */
/*
 * The display's sRGB encoding, tabulated for the measures' inner loops (display_encode.c).
 */
#ifndef GP_MEASURE_DISPLAY_ENCODE_H
#define GP_MEASURE_DISPLAY_ENCODE_H

#include "internal.h"

#include <string.h>

/* The sRGB encoding above its linear toe, tabulated on the float's exponent and top 7 mantissa
 * bits and interpolated linearly in the rest (within an octave a float is linear in its
 * mantissa): a relative error below 2e-6, against a powf per pixel and frame otherwise. */
#define GP__ENCODE_LOW_BITS 16
#define GP__ENCODE_FIRST                                                                           \
    (0x3B000000u >> GP__ENCODE_LOW_BITS)                     /* 2^-9, below the toe's 0.0031308    \
                                                              */
#define GP__ENCODE_LAST (0x3F800000u >> GP__ENCODE_LOW_BITS) /* 1 */
#define GP__ENCODE_SIZE (GP__ENCODE_LAST - GP__ENCODE_FIRST + 2)

typedef struct gp__encode_table {
    float v[GP__ENCODE_SIZE];
} gp__encode_table;

void gp__encode_table_init(gp__encode_table *tab);

static inline float
gp__encode(const gp__encode_table *tab, float x)
{
    /* without branches (the table index clamped before it is used, both segments computed and
     * one selected), so that a loop over pixels vectorizes */
    int32_t bits;
    memcpy(&bits, &x, sizeof bits);
    int32_t i = (bits >> GP__ENCODE_LOW_BITS) - (int32_t)GP__ENCODE_FIRST;
    i = i < 0 ? 0 : (i > (int32_t)GP__ENCODE_SIZE - 2 ? (int32_t)GP__ENCODE_SIZE - 2 : i);
    const float f =
        (float)(bits & ((1 << GP__ENCODE_LOW_BITS) - 1)) * (1.0f / (1 << GP__ENCODE_LOW_BITS));
    const float node = tab->v[i], next = tab->v[i + 1], linear = 12.92f * x;
    const float power = x >= 1 ? 1.0f : node + f * (next - node);
    const float toe = x > 0 ? linear : 0.0f;
    return x > 0.0031308f ? power : toe;
}

/* gp__encode of v[0 .. n), in place: the same bits, faster where the processor gathers. */
void gp__encode_run(const gp__encode_table *tab, float *v, size_t n);

/* The display luminance of a linear colour: clamped into [0, 1], Rec. 709 luminance (as
 * gp_luminance), sRGB-encoded. */
static inline float
gp__display_luminance(const gp__encode_table *tab, const float rgb[3])
{
    float c[3];
    for (int i = 0; i < 3; i++)
        c[i] = rgb[i] < 0 ? 0 : (rgb[i] > 1 ? 1 : rgb[i]);
    return gp__encode(tab, 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]);
}

#endif /* GP_MEASURE_DISPLAY_ENCODE_H */
