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

#endif /* GP_APPEARANCE_GAMUT_H */
