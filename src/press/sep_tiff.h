/* SPDX-License-Identifier: MIT */
/*
 * The separated TIFF (sep_tiff.c).
 */
#ifndef GP_PRESS_SEP_TIFF_H
#define GP_PRESS_SEP_TIFF_H

#include "internal.h"
#include "press/separate.h"

typedef struct gp__sep_tiff gp__sep_tiff;
gp_status gp__sep_tiff_begin(const gp__sep_job *job, gp__sep_tiff **out);
gp_status gp__sep_tiff_rows(gp__sep_tiff *w, const void *samples, int32_t rows);
gp_status gp__sep_tiff_finish(gp__sep_tiff *w);
void gp__sep_tiff_destroy(gp__sep_tiff *w);

#endif /* GP_PRESS_SEP_TIFF_H */
