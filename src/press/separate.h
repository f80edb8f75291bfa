/* SPDX-License-Identifier: MIT */
/*
 * The separation writer (separate.c): the job every press writer is given, and the job's
 * identifiers.
 */
#ifndef GP_PRESS_SEPARATE_H
#define GP_PRESS_SEPARATE_H

#include "internal.h"

/* Rows converted at once: small enough that a 48 MP job stays far under its memory budget,
 * large enough to keep the threads busy. */
#define GP_SEP_STRIP_ROWS 64

typedef struct gp__sep_job {
    gp_ctx *ctx;
    const char *path;     /* the final path, for messages */
    const char *tmp_path; /* the atomic temporary file */
    FILE *fp;             /* open on tmp_path (the PDF writer writes here; TIFF reopens) */
    const gp_separate_config *cfg;
    gp_separation_info *info;
    const uint8_t *icc; /* the press profile, embedded byte for byte */
    size_t icc_size;
    int32_t width, height; /* the image without bleed */
    int32_t bleed_px;      /* edge pixels repeated on each side (PDF) */
    uint8_t doc_id[16];    /* the document's id (PDF trailer, XMP) */
} gp__sep_job;

#endif /* GP_PRESS_SEPARATE_H */
