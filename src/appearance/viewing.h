/* SPDX-License-Identifier: MIT */
/*
 * Viewing conditions (viewing.c): what the appearance and the viewer read of a viewing.
 */
#ifndef GP_APPEARANCE_VIEWING_H
#define GP_APPEARANCE_VIEWING_H

#include "internal.h"
#include "appearance/probe.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* The viewing's probe (NULL if none). Borrowed. */
const gp__probe *gp__viewing_probe(const gp_viewing *viewing);

/* How far the print has turned in frame t (radians; 0 in the light scenario). */
double gp__viewing_tilt(const gp_viewing *viewing, int t);

#endif /* GP_APPEARANCE_VIEWING_H */
