/* SPDX-License-Identifier: MIT */
/* What the separation's tests share: a TIFF reader that counts libtiff's warnings, file bytes,
 * and the real print of a photograph they separate. */
#ifndef SEPTEST_H
#define SEPTEST_H

#include "gptest.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <tiffio.h>

/* A TIFF as read back: its samples (8- or 16-bit values, unscaled) and the tags the tests
 * check. Free with sep_tiff_free. */
typedef struct sep_tiff {
    uint32_t width, height;
    uint16_t spp, bits, photometric, inkset, extra_count, extra0, numberofinks;
    uint16_t *px; /* width * height * spp */
    float xres;
    uint32_t icc_size, ps_size;
    uint8_t *icc, *ps; /* copies of the ICC profile and Photoshop resources, or NULL */
    char inknames[256];
    int inknames_len;
    int warnings, errors;
    char last_warning[256];
} sep_tiff;

static inline int
sep_tiff_warn(TIFF *tif, void *user, const char *module, const char *fmt, va_list ap)
{
    (void)tif;
    (void)module;
    sep_tiff *t = user;
    t->warnings++;
    vsnprintf(t->last_warning, sizeof t->last_warning, fmt, ap);
    fprintf(stderr, "libtiff warning: %s\n", t->last_warning);
    return 1;
}

static inline int
sep_tiff_err(TIFF *tif, void *user, const char *module, const char *fmt, va_list ap)
{
    (void)tif;
    (void)module;
    sep_tiff *t = user;
    t->errors++;
    fprintf(stderr, "libtiff error: ");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    return 1;
}

static inline uint8_t *
sep_copy(const void *p, uint32_t n)
{
    uint8_t *c = malloc(n ? n : 1);
    GPT_REQUIRE(c != NULL);
    memcpy(c, p, n);
    return c;
}

/* Reads a contiguous 8- or 16-bit TIFF whole; fails the case if libtiff cannot. */
static inline void
sep_tiff_read(const char *path, sep_tiff *t)
{
    memset(t, 0, sizeof *t);
    TIFFOpenOptions *o = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetWarningHandlerExtR(o, sep_tiff_warn, t);
    TIFFOpenOptionsSetErrorHandlerExtR(o, sep_tiff_err, t);
    TIFF *tif = TIFFOpenExt(path, "r", o);
    TIFFOpenOptionsFree(o);
    GPT_REQUIRE(tif != NULL);
    TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &t->width);
    TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &t->height);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &t->spp);
    TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &t->bits);
    TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &t->photometric);
    TIFFGetField(tif, TIFFTAG_INKSET, &t->inkset);
    TIFFGetField(tif, TIFFTAG_NUMBEROFINKS, &t->numberofinks);
    TIFFGetField(tif, TIFFTAG_XRESOLUTION, &t->xres);
    uint16_t *extra = NULL;
    if (TIFFGetField(tif, TIFFTAG_EXTRASAMPLES, &t->extra_count, &extra) && t->extra_count)
        t->extra0 = extra[0];
    void *data = NULL;
    if (TIFFGetField(tif, TIFFTAG_ICCPROFILE, &t->icc_size, &data))
        t->icc = sep_copy(data, t->icc_size);
    if (TIFFGetField(tif, TIFFTAG_PHOTOSHOP, &t->ps_size, &data))
        t->ps = sep_copy(data, t->ps_size);
    const char *names = NULL;
    if (TIFFGetField(tif, TIFFTAG_INKNAMES, &names) && names) {
        /* the tag holds NUL-separated names; libtiff keeps its byte count in the field */
        int len = 0;
        for (int k = 0; k < 5 && len < 200; k++)
            len += (int)strlen(names + len) + 1;
        memcpy(t->inknames, names, (size_t)len);
        t->inknames_len = len;
    }
    GPT_REQUIRE(t->bits == 8 || t->bits == 16);
    size_t row = (size_t)TIFFScanlineSize(tif);
    GPT_REQUIRE(row == (size_t)t->width * t->spp * (t->bits / 8u));
    t->px = malloc((size_t)t->width * t->height * t->spp * sizeof *t->px);
    uint8_t *buf = malloc(row);
    GPT_REQUIRE(t->px && buf);
    for (uint32_t y = 0; y < t->height; y++) {
        GPT_REQUIRE(TIFFReadScanline(tif, buf, y, 0) == 1);
        size_t n = (size_t)t->width * t->spp;
        for (size_t i = 0; i < n; i++)
            t->px[y * n + i] = t->bits == 8 ? buf[i] : ((const uint16_t *)(const void *)buf)[i];
    }
    free(buf);
    TIFFClose(tif);
}

static inline void
sep_tiff_free(sep_tiff *t)
{
    free(t->px);
    free(t->icc);
    free(t->ps);
    memset(t, 0, sizeof *t);
}

/* A whole file in memory (malloc); NULL if it cannot be read. */
static inline uint8_t *
sep_slurp(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    uint8_t *buf = malloc((size_t)(n > 0 ? n : 1) + 1);
    *size = buf ? fread(buf, 1, (size_t)(n > 0 ? n : 0), fp) : 0;
    if (buf)
        buf[*size] = 0;
    fclose(fp);
    return buf;
}

/* The Photoshop image resource `id` in `ps` (8BIM blocks); its data and size, or NULL. */
static inline const uint8_t *
sep_ps_resource(const uint8_t *ps, uint32_t size, unsigned id, uint32_t *len)
{
    uint32_t pos = 0;
    while (ps && pos + 12 <= size && memcmp(ps + pos, "8BIM", 4) == 0) {
        unsigned rid = (unsigned)ps[pos + 4] << 8 | ps[pos + 5];
        uint32_t name = ps[pos + 6];
        uint32_t npad = (name + 2) & ~1u; /* length byte + name, padded to even */
        uint32_t at = pos + 6 + npad;
        if (at + 4 > size)
            return NULL;
        uint32_t n = (uint32_t)ps[at] << 24 | (uint32_t)ps[at + 1] << 16 |
                     (uint32_t)ps[at + 2] << 8 | ps[at + 3];
        if (at + 4 + n > size)
            return NULL;
        if (rid == id) {
            *len = n;
            return ps + at + 4;
        }
        pos = at + 4 + ((n + 1) & ~1u);
    }
    return NULL;
}

/* The real print the tests separate: ../shared/data's city.exr printed at full size (1024 x
 * 512) by `glossprint print`, with `extra` arguments (e.g. "--separate JOB.pdf"). Returns the
 * ink map's path (in the case's folder). */
static inline const char *
sep_real_print(const char *extra)
{
    static char inks[1024];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("city-inks.tif"));
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "print '%s' -o '%s' --quiet %s", gpt_data("hdri/city.exr"), inks,
             extra ? extra : "");
    int rc = gpt_cli(cmd);
    GPT_CHECK_MSG(rc == 0, "%s", gpt_cli_stderr());
    GPT_REQUIRE(rc == 0);
    return inks;
}

#endif /* SEPTEST_H */
