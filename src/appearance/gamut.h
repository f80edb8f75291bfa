/* SPDX-License-Identifier: MIT */
/*
 * The gamut (gamut.c): what the library asks of it beyond the public accessors.
 */
#ifndef GP_APPEARANCE_GAMUT_H
#define GP_APPEARANCE_GAMUT_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* The gamut's white: the sample with the highest level of every ink, that is the most white ink
 * and no colour ink (r = g = b at their top: C = M = Y = 0). Levels rise, so it is the last. */
size_t gp__gamut_white_sample(const gp_gamut *gamut);

/* gp_appearance_compute for the samples with needed[k] set only (and the white, which the
 * default normalization divides by): the table holds their rows only, sample k's at row
 * gp__appearance_rows(...)[k] (the virtual press's print of courtyard needs 7,209 of 65,536).
 * needed NULL, or a normalization other than GP_NORMALIZE_WHITE (by the largest value of
 * every sample), computes every row, in the sample's order. *inout NULL: into a new table;
 * else into the table of *inout, made by this function for the same gamut (unchanged since: its
 * roughness is checked, and its range found, when the table is made), needed samples and at
 * least as many frames (a few frames at a time, the table made once: its memory is touched
 * once). On failure *inout, new or not, is the caller's to destroy. */
gp_status gp__appearance_compute_some(gp_ctx *ctx, const gp_gamut *gamut, const gp_viewing *viewing,
                                      const uint8_t *needed, gp_appearance **inout);
/* The row of each sample in the table (UINT32_MAX: none), or NULL where row k is sample k's. */
const uint32_t *gp__appearance_rows(const gp_appearance *appearance);

#endif /* GP_APPEARANCE_GAMUT_H */
