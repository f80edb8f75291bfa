/* SPDX-License-Identifier: MIT */
/*
 * The separation as a TIFF (TIFF 6, section 16, "CMYK Images"): Photometric separated, five
 * samples, the ICC profile (tag 34675), resolution tags, LZW or Deflate, BigTIFF past 3 GiB.
 * The white is named either as Photoshop names a spot channel (an extra sample plus image
 * resources in tag 34377; Adobe Photoshop File Formats Specification, "Image Resource Blocks",
 * IDs 1006, 1045 and 1077) or by the TIFF 6 InkSet multi-ink form with InkNames.
 */

#include <string.h>
#include "formats/tiff_open.h"
#include "checked.h"
#include "press/sep_tiff.h"
#include "press/separate.h"

/* Photoshop image resource IDs (File Formats Specification, table "Image resource IDs"). */
enum { PS_ALPHA_NAMES = 1006, PS_UNICODE_ALPHA_NAMES = 1045, PS_DISPLAY_INFO = 1077 };

/* The most bytes of the resources: the name is at most 63 bytes. */
#define PS_RESOURCES_MAX 512

/* What a TIFF job tracks while its strips go out. */
struct gp__sep_tiff {
    const gp__sep_job *job;
    TIFF *tif;
    gp__tiff_messages msg;
    int bytes;
    size_t row_bytes;
    uint8_t *row;
    int32_t rows_done;
};

/* A big-endian byte writer over a fixed buffer. */
typedef struct ps_buf {
    uint8_t data[PS_RESOURCES_MAX];
    size_t len;
} ps_buf;

static void
ps_put(ps_buf *b, const void *p, size_t n)
{
    if (b->len + n <= sizeof b->data) {
        memcpy(b->data + b->len, p, n);
        b->len += n;
    }
}

static void
ps_u8(ps_buf *b, unsigned v)
{
    uint8_t x = (uint8_t)v;
    ps_put(b, &x, 1);
}

static void
ps_u16(ps_buf *b, unsigned v)
{
    ps_u8(b, (v >> 8) & 0xffu);
    ps_u8(b, v & 0xffu);
}

static void
ps_u32(ps_buf *b, uint32_t v)
{
    ps_u16(b, (v >> 16) & 0xffffu);
    ps_u16(b, v & 0xffffu);
}

/* One image resource block: "8BIM", the ID, an empty Pascal name padded to even, the size and
 * the data padded to even. */
static void
ps_block(ps_buf *b, unsigned id, const ps_buf *data)
{
    ps_put(b, "8BIM", 4);
    ps_u16(b, id);
    ps_u16(b, 0);
    ps_u32(b, (uint32_t)data->len);
    ps_put(b, data->data, data->len);
    if (data->len % 2)
        ps_u8(b, 0);
}

/* The resources that make the extra sample a named spot channel for Photoshop and for RIPs
 * that read Photoshop TIFFs: its name (Pascal and Unicode) and DisplayInfo with kind 2 (spot),
 * solidity 100 and the alternate as a Photoshop CMYK colour (0 = 100% ink). */
static void
photoshop_resources(const gp_separation_info *info, ps_buf *out)
{
    size_t n = strlen(info->white_name);
    ps_buf names = {{0}, 0}, uni = {{0}, 0}, display = {{0}, 0};
    ps_u8(&names, (unsigned)n);
    ps_put(&names, info->white_name, n);
    ps_u32(&uni, (uint32_t)(n + 1));
    for (size_t i = 0; i < n; i++)
        ps_u16(&uni, (unsigned char)info->white_name[i]);
    ps_u16(&uni, 0);
    ps_u32(&display, 1); /* version */
    ps_u16(&display, 2); /* colour space: CMYK */
    for (int k = 0; k < 4; k++)
        ps_u16(&display, (unsigned)(65535.0 - 65535.0 * info->white_alternate[k] + 0.5));
    ps_u16(&display, 100); /* solidity, percent */
    ps_u8(&display, 2);    /* kind: spot */
    ps_block(out, PS_ALPHA_NAMES, &names);
    ps_block(out, PS_UNICODE_ALPHA_NAMES, &uni);
    ps_block(out, PS_DISPLAY_INFO, &display);
}

static int
set_tags(gp__sep_tiff *w)
{
    const gp__sep_job *job = w->job;
    const gp_separation_info *info = job->info;
    TIFF *tif = w->tif;
    int ok = gp__tiff_set_common_tags(tif, (uint32_t)job->width, (uint32_t)job->height, 5,
                                      (uint16_t)info->bits, PHOTOMETRIC_SEPARATED,
                                      job->cfg->tiff_lzw != 0, w->row_bytes) &&
             TIFFSetField(tif, TIFFTAG_XRESOLUTION, (float)info->dpi) &&
             TIFFSetField(tif, TIFFTAG_YRESOLUTION, (float)info->dpi) &&
             TIFFSetField(tif, TIFFTAG_RESOLUTIONUNIT, RESUNIT_INCH) &&
             TIFFSetField(tif, TIFFTAG_ICCPROFILE, (uint32_t)job->icc_size, job->icc);
    if (!ok)
        return 0;
    if (info->tiff_form == GP_SEPARATE_TIFF_MULTIINK) {
        char names[128];
        int len = snprintf(names, sizeof names, "Cyan%cMagenta%cYellow%cBlack%c%s", 0, 0, 0, 0,
                           info->white_name);
        return len > 0 && (size_t)len < sizeof names &&
               TIFFSetField(tif, TIFFTAG_INKSET, INKSET_MULTIINK) &&
               TIFFSetField(tif, TIFFTAG_NUMBEROFINKS, (uint16_t)5) &&
               TIFFSetField(tif, TIFFTAG_INKNAMES, (uint16_t)(len + 1), names);
    }
    uint16_t extra = EXTRASAMPLE_UNSPECIFIED;
    ps_buf res = {{0}, 0};
    photoshop_resources(info, &res);
    return TIFFSetField(tif, TIFFTAG_INKSET, INKSET_CMYK) &&
           TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, (uint16_t)1, &extra) &&
           TIFFSetField(tif, TIFFTAG_PHOTOSHOP, (uint32_t)res.len, res.data);
}

gp_status
gp__sep_tiff_begin(const gp__sep_job *job, gp__sep_tiff **out)
{
    gp_ctx *ctx = job->ctx;
    *out = NULL;
    gp__sep_tiff *w = gp__calloc_array(ctx, 1, sizeof *w);
    if (!w)
        return ctx->last_status;
    w->job = job;
    w->bytes = job->info->bits / 8;
    size_t total;
    if (!gp__size_mul3((size_t)job->width, 5, (size_t)w->bytes, &w->row_bytes) ||
        !gp__size_mul(w->row_bytes, (size_t)job->height, &total)) {
        gp__free(ctx, w);
        return gp__fail(ctx, GP_ERR_LIMIT, job->path, "TIFF: image size overflows");
    }
    w->row = gp__alloc(ctx, w->row_bytes);
    if (!w->row) {
        gp__free(ctx, w);
        return ctx->last_status;
    }
    /* Classic TIFF offsets are 32-bit: past 3 GiB of samples, BigTIFF. */
    const char *mode = total > (size_t)3 << 30 ? "w8" : "w";
    w->tif = gp__tiff_open(&w->msg, job->tmp_path, mode);
    gp_status st = GP_OK;
    if (!w->tif)
        st = gp__fail(ctx, GP_ERR_IO, job->path, "TIFF: cannot create: %s",
                      gp__tiff_reason(&w->msg));
    else if (!set_tags(w))
        st = gp__fail(ctx, GP_ERR_IO, job->path, "TIFF: cannot set tags: %s",
                      gp__tiff_reason(&w->msg));
    if (st != GP_OK) {
        gp__sep_tiff_destroy(w);
        return st;
    }
    *out = w;
    return GP_OK;
}

gp_status
gp__sep_tiff_rows(gp__sep_tiff *w, const void *samples, int32_t rows)
{
    const uint8_t *src = samples;
    bool invert = w->job->info->tiff_form == GP_SEPARATE_TIFF_PHOTOSHOP;
    size_t width = (size_t)w->job->width;
    for (int32_t r = 0; r < rows; r++, w->rows_done++) {
        /* libtiff's predictor works in place, so each row is copied first */
        memcpy(w->row, src + (size_t)r * w->row_bytes, w->row_bytes);
        if (invert && w->bytes == 1)
            for (size_t x = 0; x < width; x++)
                w->row[x * 5 + 4] = (uint8_t)(255u - w->row[x * 5 + 4]);
        else if (invert)
            for (size_t x = 0; x < width; x++) {
                uint16_t *p = (uint16_t *)(void *)(w->row + x * 10 + 8);
                *p = (uint16_t)(65535u - *p);
            }
        if (TIFFWriteScanline(w->tif, w->row, (uint32_t)w->rows_done, 0) != 1)
            return gp__fail(w->job->ctx, GP_ERR_IO, w->job->path, "TIFF: cannot write row %d: %s",
                            (int)w->rows_done, gp__tiff_reason(&w->msg));
    }
    return GP_OK;
}

gp_status
gp__sep_tiff_finish(gp__sep_tiff *w)
{
    if (!gp__tiff_finish(&w->tif))
        return gp__fail(w->job->ctx, GP_ERR_IO, w->job->path, "TIFF: cannot write: %s",
                        gp__tiff_reason(&w->msg));
    return GP_OK;
}

void
gp__sep_tiff_destroy(gp__sep_tiff *w)
{
    if (!w)
        return;
    if (w->tif)
        TIFFClose(w->tif);
    gp__free(w->job->ctx, w->row);
    gp__free(w->job->ctx, w);
}
