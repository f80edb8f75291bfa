/* SPDX-License-Identifier: MIT */
/*
 * The slug of a PDF job (sep_slug.c): a strip below the bleed with the job's settings, in a
 * Type 3 font drawn in the file (PDF/X-4 wants every font embedded).
 */
#ifndef GP_PRESS_SEP_SLUG_H
#define GP_PRESS_SEP_SLUG_H

#include "internal.h"
#include "press/pdf_writer.h"

/* Writes the slug's Type 3 font as object `font` (reserved), with its glyphs' objects. */
gp_status gp__sep_slug_font(gp__pdf *pdf, int font);
/* The slug's content (font /F0) into `ops`: five lines of the job's title, profile and
 * condition, ink limit, white and `date`, sized to fit `page_w` points, in the bottom
 * GP_SEPARATE_SLUG_MM of the page. Its length; 0 if `cap` is too small. */
size_t gp__sep_slug_text(const gp_separation_info *info, const char *title, const char *date,
                         double page_w, char *ops, size_t cap);

#endif
