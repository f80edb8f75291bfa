/* SPDX-License-Identifier: MIT */
/* libtiff opened with per-handle message handlers, and a file's layout tags (tiff_open.h). */
#include "formats/tiff_open.h"
#include "glossprint.h"

#include <stdio.h>

static int
on_tiff_error(TIFF *tif, void *user, const char *module, const char *fmt, va_list ap)
{
    (void)tif;
    (void)module;
    gp__tiff_messages *msg = user;
    if (!msg->reason[0])
        vsnprintf(msg->reason, sizeof msg->reason, fmt, ap);
    return 1;
}

static int
on_tiff_warning(TIFF *tif, void *user, const char *module, const char *fmt, va_list ap)
{
    (void)tif;
    (void)user;
    (void)module;
    (void)fmt;
    (void)ap;
    return 1;
}

TIFF *
gp__tiff_open(gp__tiff_messages *msg, const char *file, const char *mode)
{
    msg->reason[0] = '\0';
    TIFFOpenOptions *opts = TIFFOpenOptionsAlloc();
    if (!opts)
        return NULL;
    TIFFOpenOptionsSetErrorHandlerExtR(opts, on_tiff_error, msg);
    TIFFOpenOptionsSetWarningHandlerExtR(opts, on_tiff_warning, msg);
    TIFF *tif = TIFFOpenExt(file, mode, opts);
    TIFFOpenOptionsFree(opts);
    return tif;
}

const char *
gp__tiff_reason(const gp__tiff_messages *msg)
{
    return msg->reason[0] ? msg->reason : "unknown error";
}

bool
gp__tiff_set_common_tags(TIFF *tif, uint32_t width, uint32_t height, uint16_t samples,
                         uint16_t bits, uint16_t photometric, bool lzw, size_t row_bytes)
{
    return TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, width) &&
           TIFFSetField(tif, TIFFTAG_IMAGELENGTH, height) &&
           TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, samples) &&
           TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, bits) &&
           TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT) &&
           TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, photometric) &&
           TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) &&
           TIFFSetField(tif, TIFFTAG_ORIENTATION, ORIENTATION_TOPLEFT) &&
           TIFFSetField(tif, TIFFTAG_COMPRESSION,
                        lzw ? COMPRESSION_LZW : COMPRESSION_ADOBE_DEFLATE) &&
           TIFFSetField(tif, TIFFTAG_PREDICTOR, PREDICTOR_HORIZONTAL) &&
           /* Deflate's fastest level: 5% larger than its default, a third of its time */
           (lzw || TIFFSetField(tif, TIFFTAG_ZIPQUALITY, 1)) &&
           TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, gp__tiff_rows_per_strip(row_bytes)) &&
           TIFFSetField(tif, TIFFTAG_SOFTWARE, "glossprint " GP_VERSION_STRING);
}

uint32_t
gp__tiff_rows_per_strip(size_t row_bytes)
{
    return (uint32_t)(65536 / row_bytes > 0 ? 65536 / row_bytes : 1);
}

bool
gp__tiff_finish(TIFF **tif)
{
    bool ok = TIFFWriteDirectory(*tif) == 1;
    TIFFClose(*tif);
    *tif = NULL;
    return ok;
}

void
gp__tiff_get_fields(TIFF *tif, gp__tiff_fields *f)
{
    *f = (gp__tiff_fields){0, 0, 0, 0, PLANARCONFIG_CONTIG, SAMPLEFORMAT_UINT, PHOTOMETRIC_RGB};
    TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &f->photometric);
    TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &f->width);
    TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &f->height);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &f->samples);
    TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &f->bits);
    TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &f->planar);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &f->format);
}

const char *
gp__tiff_not_rgb(const gp__tiff_fields *f)
{
    switch (f->photometric) {
    case PHOTOMETRIC_RGB:
        return NULL;
    case PHOTOMETRIC_SEPARATED:
        return "CMYK (photometric interpretation 5, separated)";
    case PHOTOMETRIC_MINISBLACK:
    case PHOTOMETRIC_MINISWHITE:
        return "greyscale (photometric interpretation 0 or 1)";
    case PHOTOMETRIC_PALETTE:
        return "a palette image (photometric interpretation 3)";
    case PHOTOMETRIC_YCBCR:
        return "YCbCr (photometric interpretation 6)";
    case PHOTOMETRIC_CIELAB:
    case PHOTOMETRIC_ICCLAB:
    case PHOTOMETRIC_ITULAB:
        return "Lab (photometric interpretation 8, 9 or 10)";
    default:
        return "not RGB (an unusual photometric interpretation)";
    }
}
