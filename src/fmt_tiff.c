/* SPDX-License-Identifier: MIT */
/* TIFF through libtiff: 8/16-bit RGB or RGB plus one extra sample (the white ink), read and
 * written with per-handle error handlers so libtiff never prints (libtiff >= 4.5). */
#include "internal.h"

#include <string.h>
#include "tiff_open.h"

gp_status
gp__tiff_write(gp_ctx *ctx, const char *path, const char *tmp_path, const gp__tiff_layout *layout,
               const void *pixels)
{
    const int spp = layout->samples, bits = layout->bits;
    if ((spp != 3 && spp != 4) || (bits != 8 && bits != 16) || layout->width <= 0 ||
        layout->height <= 0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "TIFF: unsupported layout");
    size_t row_bytes, total;
    if (!gp__size_mul3((size_t)layout->width, (size_t)spp, (size_t)(bits / 8), &row_bytes) ||
        !gp__size_mul(row_bytes, (size_t)layout->height, &total))
        return gp__fail(ctx, GP_ERR_LIMIT, path, "TIFF: image size overflows");
    /* Classic TIFF offsets are 32-bit; leave room for compression overhead and tags. */
    const char *mode = total > (size_t)3 << 30 ? "w8" : "w";
    gp__tiff_messages msg;
    TIFF *tif = gp__tiff_open(&msg, tmp_path, mode);
    if (!tif)
        return gp__fail(ctx, GP_ERR_IO, path, "TIFF: cannot create: %s", gp__tiff_reason(&msg));
    uint32_t rows_per_strip = (uint32_t)(65536 / row_bytes > 0 ? 65536 / row_bytes : 1);
    int ok = TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, (uint32_t)layout->width) &&
             TIFFSetField(tif, TIFFTAG_IMAGELENGTH, (uint32_t)layout->height) &&
             TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, (uint16_t)spp) &&
             TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, (uint16_t)bits) &&
             TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT) &&
             TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_RGB) &&
             TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) &&
             TIFFSetField(tif, TIFFTAG_ORIENTATION, ORIENTATION_TOPLEFT) &&
             TIFFSetField(tif, TIFFTAG_COMPRESSION,
                          layout->lzw ? COMPRESSION_LZW : COMPRESSION_ADOBE_DEFLATE) &&
             TIFFSetField(tif, TIFFTAG_PREDICTOR, PREDICTOR_HORIZONTAL) &&
             TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, rows_per_strip) &&
             TIFFSetField(tif, TIFFTAG_SOFTWARE, "glossprint " GP_VERSION_STRING);
    if (ok && spp == 4) {
        /* The white ink is not alpha: an unspecified extra sample keeps viewers honest. */
        uint16_t extra = EXTRASAMPLE_UNSPECIFIED;
        ok = TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, (uint16_t)1, &extra);
    }
    /* libtiff's predictor differences the row in place, so it gets a copy, not our pixels. */
    uint8_t *row = ok ? gp__alloc(ctx, row_bytes) : NULL;
    if (!row) {
        TIFFClose(tif);
        return ok ? ctx->last_status : gp__fail(ctx, GP_ERR_IO, path, "TIFF: cannot set tags");
    }
    const uint8_t *bytes = pixels;
    for (int32_t y = 0; ok && y < layout->height; y++) {
        memcpy(row, bytes + (size_t)y * row_bytes, row_bytes);
        ok = TIFFWriteScanline(tif, row, (uint32_t)y, 0) == 1;
    }
    gp__free(ctx, row);
    if (ok)
        ok = TIFFWriteDirectory(tif) == 1;
    TIFFClose(tif);
    if (!ok)
        return gp__fail(ctx, GP_ERR_IO, path, "TIFF: cannot write: %s", gp__tiff_reason(&msg));
    return GP_OK;
}

gp_status
gp__tiff_read(gp_ctx *ctx, const char *path, gp__tiff_layout *layout, uint16_t **pixels)
{
    *pixels = NULL;
    memset(layout, 0, sizeof *layout);
    gp__tiff_messages msg;
    TIFF *tif = gp__tiff_open(&msg, path, "r");
    if (!tif)
        return gp__fail(ctx, msg.reason[0] ? GP_ERR_BAD_INPUT : GP_ERR_IO, path,
                        "cannot open as TIFF: %s", gp__tiff_reason(&msg));
    uint32_t w = 0, h = 0;
    uint16_t spp = 0, bits = 0, planar = PLANARCONFIG_CONTIG, format = SAMPLEFORMAT_UINT;
    TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &w);
    TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &h);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &spp);
    TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &format);
    gp_status st = GP_OK;
    if ((spp != 3 && spp != 4) || (bits != 8 && bits != 16) || format != SAMPLEFORMAT_UINT ||
        planar != PLANARCONFIG_CONTIG)
        st = gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                      "TIFF with %u samples of %u bits (format %u, planar %u): an ink map "
                      "needs 3 or 4 contiguous unsigned samples of 8 or 16 bits",
                      spp, bits, format, planar);
    if (st == GP_OK)
        st = gp__image_check_size(ctx, path, w, h);
    size_t row_bytes = 0, count = 0;
    if (st == GP_OK &&
        (!gp__size_mul3(w, spp, (size_t)bits / 8, &row_bytes) || !gp__size_mul3(w, h, spp, &count)))
        st = gp__fail(ctx, GP_ERR_LIMIT, path, "TIFF: image size overflows");
    if (st == GP_OK && (tmsize_t)row_bytes != TIFFScanlineSize(tif))
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "TIFF: inconsistent scanline size");
    uint16_t *out = NULL;
    uint8_t *row = NULL;
    if (st == GP_OK) {
        out = gp__alloc_array(ctx, count, sizeof *out);
        row = out ? gp__alloc(ctx, row_bytes) : NULL;
        if (!row)
            st = ctx->last_status;
    }
    for (uint32_t y = 0; st == GP_OK && y < h; y++) {
        if (TIFFReadScanline(tif, row, y, 0) != 1) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "TIFF: cannot read row %u: %s", y,
                          gp__tiff_reason(&msg));
            break;
        }
        uint16_t *dst = out + (size_t)y * w * spp;
        size_t n = (size_t)w * spp;
        if (bits == 8) {
            for (size_t i = 0; i < n; i++)
                dst[i] = (uint16_t)(row[i] * 257u);
        } else {
            memcpy(dst, row, n * 2);
        }
    }
    TIFFClose(tif);
    gp__free(ctx, row);
    if (st != GP_OK) {
        gp__free(ctx, out);
        return st;
    }
    layout->width = (int32_t)w;
    layout->height = (int32_t)h;
    layout->samples = spp;
    layout->bits = bits;
    *pixels = out;
    return GP_OK;
}
