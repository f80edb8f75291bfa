/* SPDX-License-Identifier: MIT */
/*
 * Overflow-checked size arithmetic. Every width, stride, count and byte total in the library
 * goes through these: a hostile header must not wrap a size (docs/style.md, item 10).
 */
#ifndef GP_CHECKED_H
#define GP_CHECKED_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Sets *out = a * b; returns false on overflow. */
static inline bool
gp__size_mul(size_t a, size_t b, size_t *out)
{
#if defined(__GNUC__) || defined(__clang__)
    return !__builtin_mul_overflow(a, b, out);
#else
    if (a != 0 && b > SIZE_MAX / a)
        return false;
    *out = a * b;
    return true;
#endif
}

/* Sets *out = a + b; returns false on overflow. */
static inline bool
gp__size_add(size_t a, size_t b, size_t *out)
{
#if defined(__GNUC__) || defined(__clang__)
    return !__builtin_add_overflow(a, b, out);
#else
    if (b > SIZE_MAX - a)
        return false;
    *out = a + b;
    return true;
#endif
}

/* Sets *out = a * b * c; returns false on overflow. */
static inline bool
gp__size_mul3(size_t a, size_t b, size_t c, size_t *out)
{
    size_t ab;
    return gp__size_mul(a, b, &ab) && gp__size_mul(ab, c, out);
}

#endif /* GP_CHECKED_H */
