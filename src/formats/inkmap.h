/* SPDX-License-Identifier: MIT */
/*
 * Ink maps in memory (inkmap.c): their rows as the passes' read and write callbacks.
 */
#ifndef GP_FORMATS_INKMAP_H
#define GP_FORMATS_INKMAP_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* Rows [y0, y0 + rows) of a gp_inkmap, read (a gp_read_inks_fn) or written (a gp_write_inks_fn). */
gp_status gp__inkmap_get_rows(void *map, int32_t y0, int32_t rows, uint8_t *inks);
gp_status gp__inkmap_put_rows(void *map, int32_t y0, int32_t rows, const uint8_t *inks);

#endif /* GP_FORMATS_INKMAP_H */
