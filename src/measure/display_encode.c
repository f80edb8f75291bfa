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

/* The gathers of AVX2 where the compiler and the processor have them (GCC 12 loads each table
 * value on its own in its vectorized loop, and in a function cloned for AVX2 does not vectorize
 * the loop at all: 12 us for the 8,192 luminances of a small copy, 4 us with the gathers). */
#ifdef GP__AVX2_PATHS
#include <immintrin.h>

/* gp__encode of v[0 .. n) in place, 8 at a time, with its arithmetic (the same bits). */
__attribute__((target("avx2"))) static void
encode_run_avx2(const gp__encode_table *tab, float *v, size_t n)
{
    const __m256i first = _mm256_set1_epi32((int32_t)GP__ENCODE_FIRST);
    const __m256i last = _mm256_set1_epi32((int32_t)GP__ENCODE_SIZE - 2);
    const __m256i low = _mm256_set1_epi32((1 << GP__ENCODE_LOW_BITS) - 1);
    const __m256 scale = _mm256_set1_ps(1.0f / (1 << GP__ENCODE_LOW_BITS));
    const __m256 one = _mm256_set1_ps(1.0f), slope = _mm256_set1_ps(12.92f);
    const __m256 knee = _mm256_set1_ps(0.0031308f), zero = _mm256_setzero_ps();
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        const __m256 x = _mm256_loadu_ps(v + i);
        const __m256i bits = _mm256_castps_si256(x);
        __m256i k = _mm256_sub_epi32(_mm256_srai_epi32(bits, GP__ENCODE_LOW_BITS), first);
        k = _mm256_min_epi32(_mm256_max_epi32(k, _mm256_setzero_si256()), last);
        const __m256 f = _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(bits, low)), scale);
        const __m256 node = _mm256_i32gather_ps(tab->v, k, 4);
        const __m256 next = _mm256_i32gather_ps(tab->v + 1, k, 4);
        __m256 power = _mm256_add_ps(node, _mm256_mul_ps(f, _mm256_sub_ps(next, node)));
        power = _mm256_blendv_ps(power, one, _mm256_cmp_ps(x, one, _CMP_GE_OQ));
        const __m256 toe =
            _mm256_and_ps(_mm256_mul_ps(slope, x), _mm256_cmp_ps(x, zero, _CMP_GT_OQ));
        _mm256_storeu_ps(v + i, _mm256_blendv_ps(toe, power, _mm256_cmp_ps(x, knee, _CMP_GT_OQ)));
    }
    for (; i < n; i++)
        v[i] = gp__encode(tab, v[i]);
}
#endif

void
gp__encode_run(const gp__encode_table *tab, float *v, size_t n)
{
#ifdef GP__AVX2_PATHS
    if (__builtin_cpu_supports("avx2")) {
        encode_run_avx2(tab, v, n);
        return;
    }
#endif
    for (size_t i = 0; i < n; i++)
        v[i] = gp__encode(tab, v[i]);
}
