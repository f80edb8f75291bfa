/* SPDX-License-Identifier: MIT */
/*
 * The PDF/X-4 job (sep_pdf.c).
 */
#ifndef GP_PRESS_SEP_PDF_H
#define GP_PRESS_SEP_PDF_H

#include "internal.h"
#include "press/separate.h"

typedef struct gp__sep_pdf gp__sep_pdf;
gp_status gp__sep_pdf_begin(const gp__sep_job *job, gp__sep_pdf **out);

/* Appends `rows` rows of width * 5 samples. */
gp_status gp__sep_pdf_rows(gp__sep_pdf *w, const void *samples, int32_t rows);

/* Writes the rest of the file; the job's FILE stays open for the atomic commit. */
gp_status gp__sep_pdf_finish(gp__sep_pdf *w);
void gp__sep_pdf_destroy(gp__sep_pdf *w);

#endif /* GP_PRESS_SEP_PDF_H */
