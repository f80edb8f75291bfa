/* SPDX-License-Identifier: MIT */
/* TIFF through libtiff: 8/16-bit RGB or RGB plus one extra sample (the white ink), written and
 * read row by row with per-handle error handlers so libtiff never prints (libtiff >= 4.5). The
 * whole-image gp__tiff_write and gp__tiff_read are loops over the row functions. */
#include "internal.h"

#include <string.h>
#include "formats/tiff_deflate.h"
#include "formats/tiff_open.h"
#include "checked.h"
#include "formats/fmt_tiff.h"

/* A TIFF being written: its rows gathered into whole strips; Deflate's strips are encoded on
 * the threads (tiff_deflate.c), LZW's handed to libtiff whole. */
struct gp__tiff_out {
    gp_ctx *ctx;
    const char *path; /* borrowed: names the output in messages */
    TIFF *tif;
    gp__tiff_messages msg;
    gp__tiff_layout layout;
    size_t row_bytes;
    int32_t rows_done;
    uint32_t rows_per_strip;
    uint8_t *row;                 /* rows_per_strip rows: the strip being gathered */
    gp__strip_deflater *deflater; /* NULL for LZW */
};

/* A TIFF being read: libtiff decodes the strip that holds the row asked for. */
struct gp__tiff_in {
    gp_ctx *ctx;
    const char *path; /* borrowed */
    TIFF *tif;
    gp__tiff_messages msg;
    gp__tiff_layout layout;
    uint32_t rows_per_strip;
    int32_t next; /* the row libtiff decodes next: a compressed strip is read forward only */
    uint8_t *row;
};

/* Frees what a writer or a reader owns: its libtiff handle (if open), its row and itself. */
static void
free_handle(gp_ctx *ctx, TIFF *tif, uint8_t *row, void *handle)
{
    if (tif)
        TIFFClose(tif);
    gp__free(ctx, row);
    gp__free(ctx, handle);
}

void
gp__tiff_out_destroy(gp__tiff_out *t)
{
    if (!t)
        return;
    gp__strip_deflater_destroy(t->deflater);
    free_handle(t->ctx, t->tif, t->row, t);
}

static bool
set_tags(TIFF *tif, const gp__tiff_layout *layout, size_t row_bytes)
{
    bool ok = gp__tiff_set_common_tags(tif, (uint32_t)layout->width, (uint32_t)layout->height,
                                       (uint16_t)layout->samples, (uint16_t)layout->bits,
                                       PHOTOMETRIC_RGB, layout->lzw != 0, row_bytes);
    if (ok && layout->samples == 4) {
        /* The white ink is not alpha: an unspecified extra sample keeps viewers honest. */
        uint16_t extra = EXTRASAMPLE_UNSPECIFIED;
        ok = TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, (uint16_t)1, &extra);
    }
    return ok;
}

gp_status
gp__tiff_out_begin(gp_ctx *ctx, const char *path, const char *tmp_path,
                   const gp__tiff_layout *layout, gp__tiff_out **out)
{
    *out = NULL;
    const int spp = layout->samples, bits = layout->bits;
    if ((spp != 3 && spp != 4) || (bits != 8 && bits != 16) || layout->width <= 0 ||
        layout->height <= 0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "TIFF: unsupported layout");
    size_t row_bytes, total;
    if (!gp__size_mul3((size_t)layout->width, (size_t)spp, (size_t)(bits / 8), &row_bytes) ||
        !gp__size_mul(row_bytes, (size_t)layout->height, &total))
        return gp__fail(ctx, GP_ERR_LIMIT, path, "TIFF: image size overflows");
    gp__tiff_out *t = gp__calloc_array(ctx, 1, sizeof *t);
    if (!t)
        return ctx->last_status;
    t->ctx = ctx;
    t->path = path;
    t->layout = *layout;
    t->row_bytes = row_bytes;
    t->rows_per_strip = gp__tiff_rows_per_strip(row_bytes);
    t->row = gp__alloc_array(ctx, t->rows_per_strip, row_bytes);
    gp_status made = t->row ? GP_OK : ctx->last_status;
    if (made == GP_OK && !layout->lzw)
        made = gp__strip_deflater_create(ctx, row_bytes, spp, bits, &t->deflater);
    if (made != GP_OK) {
        gp__tiff_out_destroy(t);
        return made;
    }
    /* Classic TIFF offsets are 32-bit; leave room for compression overhead and tags. */
    const char *mode = total > (size_t)3 << 30 ? "w8" : "w";
    t->tif = gp__tiff_open(&t->msg, tmp_path, mode);
    gp_status st = GP_OK;
    if (!t->tif)
        st = gp__fail(ctx, GP_ERR_IO, path, "TIFF: cannot create: %s", gp__tiff_reason(&t->msg));
    else if (!set_tags(t->tif, layout, row_bytes))
        st = gp__fail(ctx, GP_ERR_IO, path, "TIFF: cannot set tags");
    if (st != GP_OK) {
        gp__tiff_out_destroy(t);
        return st;
    }
    *out = t;
    return GP_OK;
}

/* Writes `count` whole strips from strip `first` on: Deflate's on the threads, LZW's through
 * libtiff. */
static gp_status
write_strips(gp__tiff_out *t, uint32_t first, int count, const uint8_t *const *src,
             const uint32_t *rows)
{
    bool written = true;
    gp_status st = GP_OK;
    if (t->deflater) {
        st = gp__strip_deflater_write(t->deflater, t->tif, first, count, src, rows, &written);
    } else {
        /* libtiff differences a strip on its own copy (checked with libtiff 4.5): the rows
         * stay the caller's */
        for (int i = 0; written && i < count; i++) {
            const tmsize_t size = (tmsize_t)((size_t)rows[i] * t->row_bytes);
            written =
                TIFFWriteEncodedStrip(t->tif, first + (uint32_t)i, (void *)src[i], size) == size;
        }
    }
    if (st == GP_OK && !written)
        st = gp__fail(t->ctx, GP_ERR_IO, t->path, "TIFF: cannot write rows %d on: %s",
                      (int)(first * t->rows_per_strip), gp__tiff_reason(&t->msg));
    return st;
}

/* The strips the rows complete go out together (the pending strip first, then those wholly in
 * the rows, straight from them); the rows of an incomplete last strip wait in t->row. */
gp_status
gp__tiff_out_rows(gp__tiff_out *t, int32_t rows, const void *pixels)
{
    enum { BATCH = 64 };
    const uint8_t *bytes = pixels;
    const int32_t height = t->layout.height;
    const uint32_t per = t->rows_per_strip;
    if (rows < 0 || rows > height - t->rows_done)
        return gp__fail(t->ctx, GP_ERR_INVALID_ARG, t->path, "TIFF: %d rows after %d of %d",
                        (int)rows, (int)t->rows_done, (int)height);
    int32_t r = 0;
    while (r < rows) {
        const uint8_t *src[BATCH];
        uint32_t n[BATCH];
        int count = 0;
        const uint32_t first = (uint32_t)t->rows_done / per;
        uint32_t in_strip = (uint32_t)t->rows_done % per;
        if (in_strip > 0) {
            /* finish the pending strip */
            for (; r < rows && in_strip < per && t->rows_done < height; r++, in_strip++) {
                memcpy(t->row + in_strip * t->row_bytes, bytes + (size_t)r * t->row_bytes,
                       t->row_bytes);
                t->rows_done++;
            }
            if (in_strip < per && t->rows_done < height)
                return GP_OK;
            src[count] = t->row;
            n[count++] = in_strip;
        }
        while (count < BATCH && r < rows) {
            const uint32_t left = (uint32_t)(height - t->rows_done);
            const uint32_t want = left < per ? left : per;
            if ((uint32_t)(rows - r) < want)
                break;
            src[count] = bytes + (size_t)r * t->row_bytes;
            n[count++] = want;
            r += (int32_t)want;
            t->rows_done += (int32_t)want;
        }
        gp_status st = write_strips(t, first, count, src, n);
        if (st != GP_OK)
            return st;
        if (count < BATCH && r < rows) {
            /* the start of a strip the rows do not complete */
            const int32_t tail = rows - r;
            memcpy(t->row, bytes + (size_t)r * t->row_bytes, (size_t)tail * t->row_bytes);
            t->rows_done += tail;
            r = rows;
        }
    }
    return GP_OK;
}

gp_status
gp__tiff_out_finish(gp__tiff_out *t)
{
    gp_status st = gp__tiff_finish(&t->tif)
                       ? GP_OK
                       : gp__fail(t->ctx, GP_ERR_IO, t->path, "TIFF: cannot write: %s",
                                  gp__tiff_reason(&t->msg));
    gp__tiff_out_destroy(t);
    return st;
}

gp_status
gp__tiff_write(gp_ctx *ctx, const char *path, const char *tmp_path, const gp__tiff_layout *layout,
               const void *pixels)
{
    gp__tiff_out *t;
    gp_status st = gp__tiff_out_begin(ctx, path, tmp_path, layout, &t);
    if (st != GP_OK)
        return st;
    st = gp__tiff_out_rows(t, layout->height, pixels);
    if (st != GP_OK) {
        gp__tiff_out_destroy(t);
        return st;
    }
    return gp__tiff_out_finish(t);
}

/* Where a classic or big TIFF's first directory starts, from its header; 0 if not a TIFF. */
static uint64_t
first_directory(const char *path)
{
    uint8_t h[16];
    FILE *fp = fopen(path, "rb");
    size_t n = fp ? fread(h, 1, sizeof h, fp) : 0;
    if (fp)
        fclose(fp);
    bool le = n >= 8 && h[0] == 'I' && h[1] == 'I', be = n >= 8 && h[0] == 'M' && h[1] == 'M';
    if (!le && !be)
        return 0;
    unsigned version =
        le ? (unsigned)h[2] | (unsigned)h[3] << 8 : (unsigned)h[3] | (unsigned)h[2] << 8;
    int bytes = version == 42 ? 4 : (version == 43 && n >= 16 ? 8 : 0);
    uint64_t at = 0;
    for (int i = 0; i < bytes; i++) {
        int k = le ? bytes - 1 - i : i;
        at = at << 8 | h[(bytes == 4 ? 4 : 8) + k];
    }
    return at;
}

/* Checks that every strip lies inside the file, so that a truncated file is named as such
 * before any row is decoded instead of failing somewhere in the middle. */
static gp_status
check_strips(gp__tiff_in *t, uint64_t file_size)
{
    uint32_t n = TIFFNumberOfStrips(t->tif);
    for (uint32_t s = 0; s < n; s++) {
        int err = 0;
        uint64_t off = TIFFGetStrileOffsetWithErr(t->tif, s, &err);
        uint64_t len = err ? 0 : TIFFGetStrileByteCountWithErr(t->tif, s, &err);
        if (err)
            return gp__fail(t->ctx, GP_ERR_BAD_INPUT, t->path,
                            "TIFF: cannot read the place of strip %u: %s", s,
                            gp__tiff_reason(&t->msg));
        if (off > file_size || len > file_size - off)
            return gp__fail(t->ctx, GP_ERR_BAD_INPUT, t->path,
                            "truncated: strip %u of %u ends at byte %llu, the file has %llu", s, n,
                            (unsigned long long)(off + len), (unsigned long long)file_size);
    }
    return GP_OK;
}

void
gp__tiff_in_close(gp__tiff_in *t)
{
    if (t)
        free_handle(t->ctx, t->tif, t->row, t);
}

gp_status
gp__tiff_in_open(gp_ctx *ctx, const char *path, uint64_t file_size, gp__tiff_in **out,
                 gp__tiff_layout *layout)
{
    *out = NULL;
    memset(layout, 0, sizeof *layout);
    gp__tiff_in *t = gp__calloc_array(ctx, 1, sizeof *t);
    if (!t)
        return ctx->last_status;
    t->ctx = ctx;
    t->path = path;
    /* "m": read, not mapped: libtiff maps the whole file by default, and every strip read
     * would then stay resident, so a wall-sized map would take its size in memory. */
    t->tif = gp__tiff_open(&t->msg, path, "rm");
    if (!t->tif) {
        /* Our own files keep their directory at the end: cut short, they lose it first. */
        uint64_t dir = file_size > 0 ? first_directory(path) : 0;
        gp_status st =
            dir >= file_size && dir > 0
                ? gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                           "truncated: the TIFF directory starts at byte %llu, the file has %llu",
                           (unsigned long long)dir, (unsigned long long)file_size)
                : gp__fail(ctx, t->msg.reason[0] ? GP_ERR_BAD_INPUT : GP_ERR_IO, path,
                           "cannot open as TIFF: %s", gp__tiff_reason(&t->msg));
        gp__tiff_in_close(t);
        return st;
    }
    gp__tiff_fields f;
    gp__tiff_get_fields(t->tif, &f);
    gp_status st = GP_OK;
    if ((f.samples != 3 && f.samples != 4) || (f.bits != 8 && f.bits != 16) ||
        f.format != SAMPLEFORMAT_UINT || f.planar != PLANARCONFIG_CONTIG)
        st = gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                      "TIFF with %u samples of %u bits (format %u, planar %u): an ink map "
                      "needs 3 or 4 contiguous unsigned samples of 8 or 16 bits",
                      f.samples, f.bits, f.format, f.planar);
    /* Four samples are also a CMYK image's: the photometric interpretation tells them apart. */
    const char *model = st == GP_OK ? gp__tiff_not_rgb(&f) : NULL;
    if (model)
        st = gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                      "the TIFF is %s: an ink map is RGB with the white as an extra sample", model);
    if (st == GP_OK)
        st = gp__ctx_check_image(ctx, path, f.width, f.height);
    size_t row_bytes = 0;
    if (st == GP_OK && !gp__size_mul3(f.width, f.samples, (size_t)f.bits / 8, &row_bytes))
        st = gp__fail(ctx, GP_ERR_LIMIT, path, "TIFF: image size overflows");
    if (st == GP_OK && (tmsize_t)row_bytes != TIFFScanlineSize(t->tif))
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "TIFF: inconsistent scanline size");
    if (st == GP_OK && file_size > 0)
        st = check_strips(t, file_size);
    if (st == GP_OK) {
        t->row = gp__alloc(ctx, row_bytes);
        if (!t->row)
            st = ctx->last_status;
    }
    if (st != GP_OK) {
        gp__tiff_in_close(t);
        return st;
    }
    t->layout = (gp__tiff_layout){(int32_t)f.width, (int32_t)f.height, f.samples, f.bits, 0};
    TIFFGetFieldDefaulted(t->tif, TIFFTAG_ROWSPERSTRIP, &t->rows_per_strip);
    if (t->rows_per_strip == 0 || t->rows_per_strip > f.height)
        t->rows_per_strip = f.height;
    *layout = t->layout;
    *out = t;
    return GP_OK;
}

gp_status
gp__tiff_in_row(gp__tiff_in *t, int32_t y, const void **row)
{
    *row = NULL;
    /* libtiff's codecs decode a strip forward only: a row elsewhere than the next one is
     * reached by decoding from the start of its strip (or from the next row, if that is in the
     * same strip and before it). */
    uint32_t from = (uint32_t)y;
    if (y != t->next) {
        uint32_t first = (uint32_t)y - (uint32_t)y % t->rows_per_strip;
        from = t->next > (int32_t)first && t->next < y ? (uint32_t)t->next : first;
    }
    for (uint32_t r = from; r <= (uint32_t)y; r++) {
        if (TIFFReadScanline(t->tif, t->row, r, 0) != 1) {
            t->next = -1;
            return gp__fail(t->ctx, GP_ERR_BAD_INPUT, t->path, "TIFF: cannot read row %u: %s", r,
                            gp__tiff_reason(&t->msg));
        }
    }
    t->next = y + 1;
    *row = t->row;
    return GP_OK;
}

gp_status
gp__tiff_read(gp_ctx *ctx, const char *path, gp__tiff_layout *layout, uint16_t **pixels)
{
    *pixels = NULL;
    gp__tiff_in *t;
    gp_status st = gp__tiff_in_open(ctx, path, 0, &t, layout);
    if (st != GP_OK)
        return st;
    const size_t n = (size_t)layout->width * (size_t)layout->samples;
    uint16_t *out = gp__alloc_array(ctx, n * (size_t)layout->height, sizeof *out);
    if (!out)
        st = ctx->last_status;
    for (int32_t y = 0; st == GP_OK && y < layout->height; y++) {
        const void *row;
        st = gp__tiff_in_row(t, y, &row);
        if (st != GP_OK)
            break;
        uint16_t *dst = out + (size_t)y * n;
        if (layout->bits == 8) {
            const uint8_t *src = row;
            for (size_t i = 0; i < n; i++)
                dst[i] = (uint16_t)(src[i] * 257u);
        } else {
            memcpy(dst, row, n * 2);
        }
    }
    gp__tiff_in_close(t);
    if (st != GP_OK) {
        gp__free(ctx, out);
        memset(layout, 0, sizeof *layout);
        return st;
    }
    *pixels = out;
    return GP_OK;
}
