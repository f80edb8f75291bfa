/* SPDX-License-Identifier: MIT */
/*
 * The gamut's CSV (gamut_csv.c): the parser of a file in memory.
 */
#ifndef GP_APPEARANCE_GAMUT_CSV_H
#define GP_APPEARANCE_GAMUT_CSV_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* Parses a gamut CSV held in memory (borrowed for the call); `path` names it in messages.
 * What gp_gamut_load does after reading the file; the fuzz target's entry point. */
gp_status gp__gamut_parse(gp_ctx *ctx, const char *path, const uint8_t *data, size_t size,
                          gp_gamut **out);

#endif /* GP_APPEARANCE_GAMUT_CSV_H */
