/* SPDX-License-Identifier: MIT */
/*
 * The ink map: one 8-bit ink combination (r, g, b, w) per pixel, what the press prints
 * (docs/design.md, "Formats"), and its TIFF file (four samples, the white ink an extra sample).
 */
#include "optimize_internal.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

gp_status
gp_inkmap_create(gp_ctx *ctx, int32_t width, int32_t height, gp_inkmap **out)
{
    if (!ctx || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_inkmap_create: bad arguments")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    gp_status st = gp__image_check_size(ctx, NULL, width, height);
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
gp_inkmap_read(gp_ctx *ctx, const char *path, gp_inkmap **out)
{
    if (!ctx || !path || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_inkmap_read: bad arguments")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    /* libtiff reports a missing file as a format error, blocks on a FIFO and needs to seek:
     * open it our way first, which tells these apart and remembers it as an input. */
    int fd;
    bool regular;
    uint64_t bytes;
    gp_status st = gp__input_open(ctx, path, true, &fd, &regular, &bytes);
    if (st != GP_OK)
        return st;
    close(fd);
    gp__tiff_layout layout;
    uint16_t *px = NULL;
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, path, saved);
    st = gp__tiff_read(ctx, path, &layout, &px);
    gp__subject_restore(ctx, saved);
    if (st != GP_OK)
        return st;
    if (layout.samples != 3 && layout.samples != 4) {
        gp__free(ctx, px);
        return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                        "%d samples per pixel: an ink map has 4 (r, g, b, white) or 3",
                        layout.samples);
    }
    gp_inkmap *m = NULL;
    st = gp__image_check_size(ctx, path, layout.width, layout.height);
    if (st == GP_OK)
        st = gp_inkmap_create(ctx, layout.width, layout.height, &m);
    if (st != GP_OK) {
        gp__free(ctx, px);
        return st;
    }
    size_t n = (size_t)layout.width * (size_t)layout.height;
    int spp = layout.samples;
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 4; c++) {
            /* 16-bit files were scaled by 257 from 8 bits: round back to the nearest */
            unsigned v = c < spp ? px[i * (size_t)spp + (size_t)c] : 0;
            m->data[i * 4 + (size_t)c] = (uint8_t)((v + 128) / 257);
        }
    gp__free(ctx, px);
    if (spp == 3)
        gp__note(ctx, path, "3 samples: read as an ink map without white ink (w = 0)");
    *out = m;
    return GP_OK;
}

gp_status
gp_inkmap_write(gp_ctx *ctx, const gp_inkmap *inkmap, const char *path)
{
    if (!ctx || !inkmap || !path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_inkmap_write: bad arguments")
                   : GP_ERR_INVALID_ARG;
    /* An ink map is a TIFF whatever the name says: a .png name would be a lie. */
    gp_format named = gp_format_from_path(path);
    if (named != GP_FORMAT_UNKNOWN && named != GP_FORMAT_TIFF)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "an ink map is written as TIFF: name it .tif or .tiff, not .%s",
                        gp_format_name(named));
    gp__atomic a;
    gp_status st = gp__atomic_begin(ctx, path, &a);
    if (st != GP_OK)
        return st;
    /* libtiff writes by path, so the stream is closed first (as gp_image_write does) */
    fclose(a.fp);
    a.fp = NULL;
    gp__tiff_layout layout = {inkmap->width, inkmap->height, 4, 8, 0};
    st = gp__tiff_write(ctx, path, a.tmp_path, &layout, inkmap->data);
    if (st != GP_OK) {
        gp__atomic_abort(ctx, &a);
        return st;
    }
    return gp__atomic_commit(ctx, &a);
}
