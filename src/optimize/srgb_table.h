/* SPDX-License-Identifier: MIT */
/*
 * A fast sRGB encoding (IEC 61966-2-1) for the optimizer's inner loops: the power segment read
 * from a table of gp_srgb_encode indexed by a float's exponent and top 7 mantissa bits, with
 * linear interpolation between the nodes; the linear toe is exact. The nodes are 2^-7 of their
 * value apart, so the interpolation error is at most (2^-7 x)^2 / 8 |f''(x)|, which for
 * f(x) = 1.055 x^(1/2.4) - 0.055 is below 2e-6 on [0, 1] (1.5e-6 measured with the table's own
 * float rounding; tests/test_optimize.c checks 2e-6 against the formula in double): a
 * two-thousandth of an 8-bit display step. The slope returned is that of the interpolant
 * itself, so a Jacobian built from it is the exact derivative of the function minimized; it is
 * within 0.3% of the formula's above 0.0035 and 2% in the segment that holds the toe.
 * Never installed.
 */
#ifndef GP_SRGB_TABLE_H
#define GP_SRGB_TABLE_H

#include "glossprint.h"

#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#define GP__SRGB_LOW_BITS 16
/* The first node, 2^-9, is below the toe's 0.0031308; the last is 1. */
#define GP__SRGB_FIRST (0x3B000000u >> GP__SRGB_LOW_BITS)
#define GP__SRGB_LAST (0x3F800000u >> GP__SRGB_LOW_BITS)
#define GP__SRGB_SIZE (GP__SRGB_LAST - GP__SRGB_FIRST + 2)
/* Where the encoding leaves its linear toe. */
#define GP__SRGB_TOE 0.0031308f

/* The nodes' values and each segment's slope (4.6 KB each); filled by gp__srgb_table_init,
 * read-only after, so one table may serve every thread. */
typedef struct gp__srgb_table {
    float v[GP__SRGB_SIZE];
    float slope[GP__SRGB_SIZE];
} gp__srgb_table;

static inline float
gp__srgb_node(uint32_t i)
{
    uint32_t b = (GP__SRGB_FIRST + i) << GP__SRGB_LOW_BITS;
    float x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static inline void
gp__srgb_table_init(gp__srgb_table *tab)
{
    for (uint32_t i = 0; i < GP__SRGB_SIZE; i++) {
        float x = gp__srgb_node(i);
        tab->v[i] = gp_srgb_encode(x < 1 ? x : 1);
    }
    for (uint32_t i = 0; i + 1 < GP__SRGB_SIZE; i++) {
        float w = gp__srgb_node(i + 1) - gp__srgb_node(i);
        tab->slope[i] = (tab->v[i + 1] - tab->v[i]) / w;
    }
    tab->slope[GP__SRGB_SIZE - 1] = 0;
}

/* The encoding of x (clamped to [0, 1], as gp_srgb_encode) and its derivative: 0 below 0 and
 * at 1 or above (the display clips there), 12.92 on the toe (0 included). */
static inline float
gp__srgb_fast_slope(const gp__srgb_table *tab, float x, float *slope)
{
    if (!(x > GP__SRGB_TOE)) {
        bool neg = !(x >= 0);
        *slope = neg ? 0.0f : 12.92f;
        return neg ? 0.0f : 12.92f * x;
    }
    if (x >= 1.0f) {
        *slope = 0;
        return 1.0f;
    }
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    uint32_t i = (b >> GP__SRGB_LOW_BITS) - GP__SRGB_FIRST;
    float node = gp__srgb_node(i);
    *slope = tab->slope[i];
    return tab->v[i] + (x - node) * tab->slope[i];
}

/* The encoding of x alone. */
static inline float
gp__srgb_fast(const gp__srgb_table *tab, float x)
{
    float slope;
    return gp__srgb_fast_slope(tab, x, &slope);
}

#endif /* GP_SRGB_TABLE_H */
