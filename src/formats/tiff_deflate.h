/* SPDX-License-Identifier: MIT */
/*
 * Deflate-compressed TIFF strips encoded on the threads: libtiff compresses one strip at a time
 * on the calling thread, so a writer that has several strips at once hands them here; each is
 * differenced with TIFF's horizontal predictor and compressed by libdeflate (zlib format, as
 * COMPRESSION_ADOBE_DEFLATE stores it), and the strips are written in order as raw strips.
 * Private to the library; never installed.
 */
#ifndef GP_TIFF_DEFLATE_H
#define GP_TIFF_DEFLATE_H

#include "internal.h"

#include <tiffio.h>

typedef struct gp__strip_deflater gp__strip_deflater;

/* For strips of rows of `row_bytes` bytes: `samples` interleaved samples a pixel of `bits` (8
 * or 16) bits each, in the host's byte order (as libtiff writes them). */
gp_status gp__strip_deflater_create(gp_ctx *ctx, size_t row_bytes, int samples, int bits,
                                    gp__strip_deflater **out);
/* Encodes `count` strips, strip i being rows[i] rows at src[i], and writes them to tif as its
 * strips first, first + 1, ...; *written false when libtiff refused one (its reason in tif's
 * handler). Errors: GP_ERR_NOMEM, GP_ERR_LIMIT. */
gp_status gp__strip_deflater_write(gp__strip_deflater *d, TIFF *tif, uint32_t first, int count,
                                   const uint8_t *const *src, const uint32_t *rows, bool *written);
void gp__strip_deflater_destroy(gp__strip_deflater *d);

#endif /* GP_TIFF_DEFLATE_H */
