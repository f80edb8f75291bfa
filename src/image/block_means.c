/* SPDX-License-Identifier: MIT */
#include "image/block_means.h"

void
gp__block_sums_add_row(const float *rgb, int32_t width, int32_t factor, double *sum)
{
    const int32_t blocks = (width + factor - 1) / factor;
    for (int32_t bx = 0; bx < blocks; bx++) {
        const int32_t x0 = bx * factor, x1 = x0 + factor < width ? x0 + factor : width;
        double a[3] = {0, 0, 0};
        for (int32_t x = x0; x < x1; x++)
            for (int c = 0; c < 3; c++)
                a[c] += rgb[(size_t)x * 3 + (size_t)c];
        for (int c = 0; c < 3; c++)
            sum[(size_t)bx * 3 + (size_t)c] += a[c];
    }
}

void
gp__block_sums_to_means(double *sum, int32_t width, int32_t height, int32_t factor)
{
    const int32_t bw = (width + factor - 1) / factor, bh = (height + factor - 1) / factor;
    for (int32_t by = 0; by < bh; by++)
        for (int32_t bx = 0; bx < bw; bx++) {
            const int32_t rows = height - by * factor < factor ? height - by * factor : factor;
            const int32_t cols = width - bx * factor < factor ? width - bx * factor : factor;
            double *s = sum + ((size_t)by * (size_t)bw + (size_t)bx) * 3;
            for (int c = 0; c < 3; c++)
                s[c] /= (double)rows * (double)cols;
        }
}
