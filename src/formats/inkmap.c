/* SPDX-License-Identifier: MIT */
/*
 * The ink map: one 8-bit ink combination (r, g, b, w) per pixel, what the press prints
 * (docs/design.md, "Formats"), and its TIFF file (four samples, the white ink an extra sample),
 * written and read strip by strip; the whole-map read and write are loops over those.
 */
#include "internal.h"
#include "core/row_sink.h"
#include "core/input.h"
#include "formats/fmt_tiff.h"
#include "formats/inkmap.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

struct gp_inkmap {
    gp_ctx *ctx;
    int32_t width;
    int32_t height;
    uint8_t *data; /* width * height * 4 */
};

/* An ink map TIFF being written: its output (the atomic temporary, the rows so far) and
 * libtiff's row writer on it. */
struct gp_inkmap_writer {
    gp__row_sink sink;
    gp__tiff_out *tiff;
};

/* An ink map TIFF being read row by row. */
struct gp_inkmap_reader {
    gp_ctx *ctx;
    char *path; /* copied */
    gp__tiff_in *tiff;
    gp__tiff_layout layout;
};

gp_status
gp_inkmap_create(gp_ctx *ctx, int32_t width, int32_t height, gp_inkmap **out)
{
    if (!ctx || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_inkmap_create: bad arguments")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    gp_status st = gp__ctx_check_image(ctx, NULL, width, height);
    if (st != GP_OK)
        return st;
    gp_inkmap *m = gp__alloc(ctx, sizeof *m);
    if (!m)
        return ctx->last_status;
    m->ctx = ctx;
    m->width = width;
    m->height = height;
    m->data = gp__calloc_array(ctx, (size_t)width * (size_t)height, 4);
    if (!m->data) {
        gp__free(ctx, m);
        return ctx->last_status;
    }
    *out = m;
    return GP_OK;
}

void
gp_inkmap_destroy(gp_inkmap *inkmap)
{
    if (!inkmap)
        return;
    gp__free(inkmap->ctx, inkmap->data);
    gp__free(inkmap->ctx, inkmap);
}

int32_t
gp_inkmap_width(const gp_inkmap *inkmap)
{
    return inkmap ? inkmap->width : 0;
}

int32_t
gp_inkmap_height(const gp_inkmap *inkmap)
{
    return inkmap ? inkmap->height : 0;
}

uint8_t *
gp_inkmap_data(gp_inkmap *inkmap)
{
    return inkmap ? inkmap->data : NULL;
}

const uint8_t *
gp_inkmap_data_const(const gp_inkmap *inkmap)
{
    return inkmap ? inkmap->data : NULL;
}

gp_status
gp__inkmap_get_rows(void *map, int32_t y0, int32_t rows, uint8_t *inks)
{
    const gp_inkmap *m = map;
    memcpy(inks, m->data + (size_t)y0 * (size_t)m->width * 4, (size_t)rows * (size_t)m->width * 4);
    return GP_OK;
}

gp_status
gp__inkmap_put_rows(void *map, int32_t y0, int32_t rows, const uint8_t *inks)
{
    gp_inkmap *m = map;
    memcpy(m->data + (size_t)y0 * (size_t)m->width * 4, inks, (size_t)rows * (size_t)m->width * 4);
    return GP_OK;
}

/* Frees the writer, committing its file when `commit` and `st` is GP_OK (else removing it);
 * returns st or the commit's failure. */
static gp_status
free_writer(gp_inkmap_writer *w, int commit, gp_status st)
{
    gp_ctx *ctx = w->sink.ctx;
    gp__tiff_out_destroy(w->tiff);
    st = gp__row_sink_close(&w->sink, commit, st);
    gp__free(ctx, w);
    return st;
}

static void
free_reader(gp_inkmap_reader *r)
{
    gp__tiff_in_close(r->tiff);
    gp__free(r->ctx, r->path);
    gp__free(r->ctx, r);
}

gp_status
gp_inkmap_read(gp_ctx *ctx, const char *path, gp_inkmap **out)
{
    if (!ctx || !path || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_inkmap_read: bad arguments")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    gp_inkmap_reader *r;
    gp_status st = gp_inkmap_reader_open(ctx, path, &r);
    if (st != GP_OK)
        return st;
    gp_inkmap *m = NULL;
    st = gp_inkmap_create(ctx, r->layout.width, r->layout.height, &m);
    if (st == GP_OK)
        st = gp_inkmap_reader_read(r, 0, m->height, m->data);
    gp_inkmap_reader_close(r);
    if (st != GP_OK) {
        gp_inkmap_destroy(m);
        return st;
    }
    *out = m;
    return GP_OK;
}

gp_status
gp_inkmap_write(gp_ctx *ctx, const gp_inkmap *inkmap, const char *path)
{
    if (!ctx || !inkmap || !path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_inkmap_write: bad arguments")
                   : GP_ERR_INVALID_ARG;
    gp_inkmap_writer *w;
    gp_status st = gp_inkmap_writer_open(ctx, path, inkmap->width, inkmap->height, &w);
    if (st != GP_OK)
        return st;
    st = gp_inkmap_writer_write(w, inkmap->height, inkmap->data);
    gp_status closed = gp_inkmap_writer_close(w, st == GP_OK);
    return st != GP_OK ? st : closed;
}

gp_status
gp_inkmap_writer_open(gp_ctx *ctx, const char *path, int32_t width, int32_t height,
                      gp_inkmap_writer **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !path || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_inkmap_writer_open: bad arguments")
                   : GP_ERR_INVALID_ARG;
    /* An ink map is a TIFF whatever the name says: a .png name would be a lie. */
    gp_format named = gp_format_from_path(path);
    if (named != GP_FORMAT_UNKNOWN && named != GP_FORMAT_TIFF)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "an ink map is written as TIFF: name it .tif or .tiff, not .%s",
                        gp_format_name(named));
    if (width <= 0 || height <= 0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "cannot write an ink map of %dx%d pixels",
                        (int)width, (int)height);
    gp_inkmap_writer *w = gp__calloc_array(ctx, 1, sizeof *w);
    if (!w)
        return ctx->last_status;
    gp_status st = gp__row_sink_init(ctx, path, &w->sink);
    if (st == GP_OK)
        st = gp__row_sink_begin(&w->sink, height, true); /* libtiff writes by path */
    if (st == GP_OK) {
        gp__tiff_layout layout = {width, height, 4, 8, 0};
        st = gp__tiff_out_begin(ctx, w->sink.path, w->sink.atomic.tmp_path, &layout, &w->tiff);
    }
    if (st != GP_OK)
        return free_writer(w, 0, st);
    *out = w;
    return GP_OK;
}

gp_status
gp_inkmap_writer_write(gp_inkmap_writer *writer, int32_t rows, const uint8_t *inks)
{
    if (!writer)
        return GP_ERR_INVALID_ARG;
    gp__row_sink *s = &writer->sink;
    gp_status st = gp__row_sink_check(s, "gp_inkmap_writer_write", rows, inks);
    if (st != GP_OK)
        return st;
    return gp__row_sink_count(s, rows, gp__tiff_out_rows(writer->tiff, rows, inks));
}

gp_status
gp_inkmap_writer_close(gp_inkmap_writer *writer, int commit)
{
    if (!writer)
        return commit ? GP_ERR_INVALID_ARG : GP_OK;
    gp_status st = commit ? gp__row_sink_complete(&writer->sink) : GP_OK;
    if (commit && st == GP_OK) {
        st = gp__tiff_out_finish(writer->tiff);
        writer->tiff = NULL;
    }
    return free_writer(writer, commit, st);
}

gp_status
gp_inkmap_reader_open(gp_ctx *ctx, const char *path, gp_inkmap_reader **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !path || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_inkmap_reader_open: bad arguments")
                   : GP_ERR_INVALID_ARG;
    /* libtiff reports a missing file as a format error, blocks on a FIFO and needs to seek:
     * open it our way first, which tells these apart and remembers it as an input. */
    int fd;
    bool regular;
    uint64_t bytes;
    gp_status st = gp__input_open(ctx, path, true, &fd, &regular, &bytes);
    if (st != GP_OK)
        return st;
    close(fd);
    gp_inkmap_reader *r = gp__calloc_array(ctx, 1, sizeof *r);
    if (!r)
        return ctx->last_status;
    r->ctx = ctx;
    r->path = gp__strdup(ctx, path);
    if (!r->path) {
        gp__free(ctx, r);
        return ctx->last_status;
    }
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, path, saved);
    st = gp__tiff_in_open(ctx, r->path, bytes, &r->tiff, &r->layout);
    gp__subject_restore(ctx, saved);
    if (st != GP_OK) {
        free_reader(r);
        return st;
    }
    if (r->layout.samples == 3)
        gp__note(ctx, path, "3 samples: read as an ink map without white ink (w = 0)");
    *out = r;
    return GP_OK;
}

int32_t
gp_inkmap_reader_width(const gp_inkmap_reader *reader)
{
    return reader ? reader->layout.width : 0;
}

int32_t
gp_inkmap_reader_height(const gp_inkmap_reader *reader)
{
    return reader ? reader->layout.height : 0;
}

gp_status
gp_inkmap_reader_read(gp_inkmap_reader *reader, int32_t y0, int32_t rows, uint8_t *inks)
{
    if (!reader)
        return GP_ERR_INVALID_ARG;
    gp_inkmap_reader *r = reader;
    const int32_t h = r->layout.height;
    if (y0 < 0 || rows < 0 || y0 > h || rows > h - y0 || (rows > 0 && !inks))
        return gp__fail(r->ctx, GP_ERR_INVALID_ARG, r->path,
                        "gp_inkmap_reader_read: rows %d to %d are outside the map's 0 to %d",
                        (int)y0, (int)y0 + (int)rows - 1, (int)h - 1);
    const size_t w = (size_t)r->layout.width;
    const int spp = r->layout.samples;
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(r->ctx, r->path, saved);
    gp_status st = GP_OK;
    for (int32_t k = 0; st == GP_OK && k < rows; k++) {
        const void *row;
        st = gp__tiff_in_row(r->tiff, y0 + k, &row);
        if (st != GP_OK)
            break;
        uint8_t *dst = inks + (size_t)k * w * 4;
        if (r->layout.bits == 8 && spp == 4) {
            memcpy(dst, row, w * 4);
            continue;
        }
        const uint8_t *b8 = row;
        const uint16_t *b16 = row;
        for (size_t x = 0; x < w; x++)
            for (int c = 0; c < 4; c++) {
                size_t i = x * (size_t)spp + (size_t)c;
                /* 16-bit files were scaled by 257 from 8 bits: round back to the nearest */
                unsigned v = c >= spp ? 0 : (r->layout.bits == 8 ? b8[i] : (b16[i] + 128u) / 257u);
                dst[x * 4 + (size_t)c] = (uint8_t)v;
            }
    }
    gp__subject_restore(r->ctx, saved);
    return st;
}

void
gp_inkmap_reader_close(gp_inkmap_reader *reader)
{
    if (reader)
        free_reader(reader);
}
