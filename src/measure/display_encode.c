/* SPDX-License-Identifier: MIT */
/* The display's sRGB encoding as a table on the float's exponent and top mantissa bits, which
 * the measures' inner loops interpolate (display_encode.h) instead of calling pow per sample. */
#include "measure/display_encode.h"

#include <string.h>

void
gp__encode_table_init(gp__encode_table *tab)
{
    for (uint32_t i = 0; i < GP__ENCODE_SIZE; i++) {
        uint32_t b = (GP__ENCODE_FIRST + i) << GP__ENCODE_LOW_BITS;
        float x;
        memcpy(&x, &b, sizeof x);
        tab->v[i] = gp_srgb_encode(x < 1 ? x : 1);
    }
}
