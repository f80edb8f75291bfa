/* SPDX-License-Identifier: MIT */
/*
 * RGB to CMYK through Little CMS, the white carried as an extra channel (sep_color.c).
 */
#ifndef GP_PRESS_SEP_COLOR_H
#define GP_PRESS_SEP_COLOR_H

#include "internal.h"

typedef struct gp__sep_color gp__sep_color;

/* Opens the profiles of `cfg` (whose defaults are already filled in), checks that the ink
 * profile is RGB and the press profile CMYK and usable for the intent, creates the transform
 * and fills the profile and limit fields of `info`. */
gp_status gp__sep_color_open(gp_ctx *ctx, const gp_separate_config *cfg, gp_separation_info *info,
                             gp__sep_color **out);
void gp__sep_color_close(gp__sep_color *color);

/* The press profile's bytes, as read from its file. Borrowed. */
const uint8_t *gp__sep_color_press_icc(const gp__sep_color *color, size_t *size);

/* Converts n pixels of r, g, b, w (8 bits) into c, m, y, k, s samples of `bits` bits, s = w
 * (or full - w with `silver`), and applies the coverage limit; adds the pixels it limited to
 * *limited and raises *max_coverage (percent) to the highest C+M+Y+K written. Thread-safe on
 * one transform (made with cmsFLAGS_NOCACHE) when each thread has its own counters. */
void gp__sep_color_convert(const gp__sep_color *color, const uint8_t *rgbw, size_t n, void *out,
                           uint64_t *limited, double *max_coverage);

#endif /* GP_PRESS_SEP_COLOR_H */
