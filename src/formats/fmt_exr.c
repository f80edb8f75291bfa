/* SPDX-License-Identifier: MIT */
/*
 * OpenEXR through the library's C core (openexr.h): reading rows of a file in place or in
 * memory (scanline and tiled parts, half/float/uint channels, every compression, RGB,
 * luminance/chroma and luminance-only pixels, the chromaticities attribute, the first RGB part
 * or default view of multi-part and multi-view files, the top level of mip- and rip-maps) and
 * writing RGB half or float with ZIP compression (fmt_exr_write.c). Which part and channels
 * are read is chosen in exr_select.c; DWA parts are decoded by exr_dwa.c.
 *
 * Rows are decoded a window at a time: the chunks (scanline blocks or rows of tiles, "bands")
 * that cover the rows asked, in parallel, into a window of a few bands that the next request
 * reuses when it asks for the rows that follow.
 *
 * The library is never trusted with more than it needs: the chunk table is read and checked
 * against the file's size before any pixel buffer is allocated, every chunk's geometry is
 * checked before pixels are decoded into our buffers, and the library's own messages go to
 * our context (its default handler prints to stderr).
 */
#include "formats/exr_source.h"
#include "formats/decoder.h"
#include "formats/fmt_exr.h"
#include "formats/source.h"
#include "image/color.h"
#include "formats/exr_dwa.h"
#include "formats/exr_select.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Every chunk needs an 8-byte entry in the offset table and at least an 8-byte header. */
#define MIN_CHUNK_BYTES 16
/*
 * The largest believable ratio of decoded to stored bytes. zlib stops near 1032:1; RLE, PIZ's
 * run codes, B44A's flat blocks and DWA's end-of-block codes are all below it, so four times
 * zlib's bound only refuses headers that promise far more pixels than the file can hold.
 */
#define MAX_EXPANSION 4096
/* Decoded bytes always allowed, whatever the file size (a small constant-colour image). */
#define EXPANSION_SLACK ((uint64_t)1 << 24)
/* The rows a window holds at least (more when a band is taller, or to give every thread a
 * chunk). */
#define WINDOW_ROWS 64

/* The decoded geometry and where the window's chunks are decoded to. */
typedef struct exr_target {
    int32_t min_x, min_y;
    int64_t width, height;
    int tiled;
    int32_t tile_w, tile_h;
    int32_t lines_per_chunk;
    int64_t row0;          /* the data-window row (from 0) of the window's first row */
    float *rgb;            /* the window: R, G, B interleaved (Y goes into R) */
    int64_t plane_row0[2]; /* the plane row of each plane's first row in the window */
    float *plane[2];       /* RY and BY samples, planar, for MODEL_YC */
    int32_t plane_w[2];    /* samples per row of each plane */
    int32_t xs[2], ys[2];
} exr_target;

/* The reader's state: the open library context, the chosen part and its chunk table, and the
 * window of decoded bands. */
typedef struct exr_reader {
    gp_ctx *ctx;
    const char *path;
    gp__exr_source s;
    exr_context_t e;
    exr_selection sel;
    exr_target t;
    exr_chunk_info_t *infos; /* every chunk of the top level, in band order */
    int64_t count;
    int64_t chunks_per_band;
    int32_t band_h; /* rows per band: lines per chunk, or the tile height */
    int64_t nbands;
    int64_t window_bands; /* bands a window holds */
    int64_t wb0, wb1;     /* the bands in the window; wb0 == wb1: none */
    float *scratch;       /* where skipped channels go, one chunk per thread */
    size_t scratch_floats;
    exr_decode_pipeline_t *pipes; /* one per thread, kept from one request to the next */
    uint8_t *pipe_ready;          /* pipes[i] is initialized */
    int threads;
    double weights[3]; /* MODEL_YC: the luminance weights of the file's primaries */
    gp__exr_dwa *dwa;  /* DWA parts: the C++ reader */
} exr_reader;

/* ---- decoding through the core ---- */

static int
thread_index(void)
{
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}

/* Points the pipeline's channels at where this chunk's pixels go; all others are skipped. */
static void
point_channels(exr_decode_pipeline_t *d, const exr_selection *sel, const exr_target *t,
               const exr_chunk_info_t *ci, int64_t x0, int64_t y0, float *scratch)
{
    /* Channels we do not want still get somewhere to go: OpenEXR 3.1.5 writes subsampled
     * channels through a NULL pointer instead of skipping them (found by fuzz_exr). */
    for (int c = 0; c < d->channel_count; c++) {
        exr_coding_channel_info_t *o = &d->channels[c];
        o->user_bytes_per_element = 4;
        o->user_data_type = EXR_PIXEL_FLOAT;
        o->user_pixel_stride = 4;
        o->user_line_stride = ci->width * 4;
        o->decode_to_ptr = (uint8_t *)scratch;
    }
    const size_t row = (size_t)t->width * 3 * sizeof(float);
    for (int k = 0; k < 3; k++) {
        int idx = sel->index[k];
        if (idx < 0 || idx >= d->channel_count)
            continue;
        exr_coding_channel_info_t *c = &d->channels[idx];
        c->user_bytes_per_element = 4;
        c->user_data_type = EXR_PIXEL_FLOAT;
        if (sel->model == MODEL_YC && k > 0) {
            /* A subsampled plane: sample rows are those with y % ys == 0 (OpenEXR's rule),
             * and the library advances one plane row per sampled line of the chunk. */
            int p = k - 1;
            int64_t first = ((int64_t)ci->start_y - t->min_y + t->ys[p] - 1) / t->ys[p];
            c->user_pixel_stride = 4;
            c->user_line_stride = t->plane_w[p] * 4;
            c->decode_to_ptr = (uint8_t *)(t->plane[p] + (size_t)(first - t->plane_row0[p]) *
                                                             (size_t)t->plane_w[p]);
        } else {
            c->user_pixel_stride = 3 * (int32_t)sizeof(float);
            c->user_line_stride = (int32_t)row;
            c->decode_to_ptr =
                (uint8_t *)(t->rgb + ((size_t)(y0 - t->row0) * (size_t)t->width + (size_t)x0) * 3 +
                            (sel->model == MODEL_RGB ? (size_t)k : 0));
        }
    }
}

/* Where a chunk's pixels go in the image, checked against the image: a damaged table or a
 * library bug must not send the decoder outside our buffers. */
static bool
chunk_origin(const exr_target *t, const exr_chunk_info_t *ci, int64_t *x0, int64_t *y0)
{
    if (t->tiled) {
        *x0 = (int64_t)ci->start_x * t->tile_w;
        *y0 = (int64_t)ci->start_y * t->tile_h;
    } else {
        *x0 = 0;
        *y0 = (int64_t)ci->start_y - t->min_y;
        if (ci->width != t->width)
            return false;
    }
    return ci->width > 0 && ci->height > 0 && *x0 >= 0 && *y0 >= 0 && *x0 + ci->width <= t->width &&
           *y0 + ci->height <= t->height;
}

/* Reads the info of every chunk of level 0, so that the table is read (once, on this thread)
 * and checked before anything is allocated for the pixels. */
static gp_status
read_chunk_infos(gp_ctx *ctx, const char *path, exr_context_t e, gp__exr_source *s, int part,
                 const exr_target *t, exr_chunk_info_t *infos, int64_t count)
{
    int64_t tiles_x = t->tiled ? (t->width + t->tile_w - 1) / t->tile_w : 1;
    for (int64_t i = 0; i < count; i++) {
        exr_result_t rv;
        if (t->tiled)
            rv = exr_read_tile_chunk_info(e, part, (int)(i % tiles_x), (int)(i / tiles_x), 0, 0,
                                          &infos[i]);
        else
            rv = exr_read_scanline_chunk_info(
                e, part, (int)(t->min_y + i * (int64_t)t->lines_per_chunk), &infos[i]);
        if (rv != EXR_ERR_SUCCESS) {
            char doing[64];
            snprintf(doing, sizeof doing, "chunk %lld of %lld", (long long)i, (long long)count);
            return gp__exr_fail(ctx, path, s, rv, doing);
        }
        int64_t x0, y0;
        if (!chunk_origin(t, &infos[i], &x0, &y0))
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "chunk %lld (%dx%d at %d,%d) lies outside the %lldx%lld data window",
                            (long long)i, (int)infos[i].width, (int)infos[i].height,
                            (int)infos[i].start_x, (int)infos[i].start_y, (long long)t->width,
                            (long long)t->height);
        if (infos[i].packed_size > s->size)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "chunk %lld claims %llu bytes, more than the file's %llu", (long long)i,
                            (unsigned long long)infos[i].packed_size, (unsigned long long)s->size);
    }
    return GP_OK;
}

/* Decodes chunk i through thread me's pipeline, which is set up on its first chunk. */
static exr_result_t
decode_chunk(exr_reader *x, const exr_target *t, int64_t i, int me)
{
    const exr_chunk_info_t *ci = &x->infos[i];
    exr_decode_pipeline_t *d = &x->pipes[me];
    int part = x->sel.part;
    int64_t x0, y0;
    chunk_origin(t, ci, &x0, &y0);
    exr_result_t rv = x->pipe_ready[me] ? exr_decoding_update(x->e, part, ci, d)
                                        : exr_decoding_initialize(x->e, part, ci, d);
    if (rv == EXR_ERR_SUCCESS) {
        x->pipe_ready[me] = 1;
        point_channels(d, &x->sel, t, ci, x0, y0, x->scratch + (size_t)me * x->scratch_floats);
        rv = exr_decoding_choose_default_routines(x->e, part, d);
    }
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_decoding_run(x->e, part, d);
    return rv;
}

/* A pipeline that failed starts afresh. */
static void
reset_pipes(exr_reader *x)
{
    for (int i = 0; i < x->threads; i++)
        if (x->pipe_ready[i]) {
            exr_decoding_destroy(x->e, &x->pipes[i]);
            x->pipes[i] = (exr_decode_pipeline_t)EXR_DECODE_PIPELINE_INITIALIZER;
            x->pipe_ready[i] = 0;
        }
}

/*
 * Whether the memory a chunk's decoding needs could be had now. OpenEXR 3.1's Huffman decoder
 * (PIZ) answers EXR_ERR_OUT_OF_MEMORY when the bit count in a chunk runs past the chunk's
 * bytes (internal_huf.c), which is damaged data, not a short memory. What a chunk's decoding
 * allocates is bounded by its sizes: its packed and unpacked bytes, the same again for the
 * wavelet's planes, and the Huffman tables (well under DECODE_SPARE). When that much can be
 * allocated right after the failure, the memory was there and the chunk is damaged.
 */
#define DECODE_SPARE ((uint64_t)8 << 20)

static bool
memory_was_there(gp_ctx *ctx, const exr_chunk_info_t *ci)
{
    uint64_t need = ci->packed_size + 2 * ci->unpacked_size + DECODE_SPARE;
    if (need > SIZE_MAX || need > ctx->config.max_alloc_bytes)
        return false;
    void *p = ctx->config.alloc(ctx->config.alloc_user, (size_t)need);
    if (!p)
        return false;
    ctx->config.free(ctx->config.alloc_user, p);
    return true;
}

/* Decodes chunks [first, end) into `t` (the window, or the caller's rows), in parallel, each
 * thread with its own pipeline. */
static gp_status
decode_chunks(exr_reader *x, const exr_target *t, int64_t first, int64_t end)
{
    int64_t failed_chunk = -1;
    exr_result_t failed_rv = EXR_ERR_SUCCESS;
#pragma omp parallel num_threads(x->threads)
    {
        const int me = thread_index();
#pragma omp for schedule(dynamic, 1)
        for (int64_t i = first; i < end; i++) {
            int64_t stop;
#pragma omp atomic read
            stop = failed_chunk;
            /* Chunks before a failed one still run: the lowest failure is the one reported. */
            if (stop >= 0 && i > stop)
                continue;
            exr_result_t rv = decode_chunk(x, t, i, me);
            if (rv != EXR_ERR_SUCCESS) {
#pragma omp critical(gp_exr_fail)
                if (failed_chunk < 0 || i < failed_chunk) {
                    failed_rv = rv;
#pragma omp atomic write
                    failed_chunk = i;
                }
            }
        }
    }
    if (failed_chunk >= 0) {
        reset_pipes(x);
        /* The library's message is of whichever chunk failed first in time, which depends on
         * the threads; decoding the lowest failed chunk again, alone, gives its own reason, so
         * that a damaged file reads the same on any number of cores. */
        x->s.has_error = 0;
        exr_result_t rv = decode_chunk(x, t, failed_chunk, 0);
        if (rv != EXR_ERR_SUCCESS)
            failed_rv = rv;
        reset_pipes(x);
        if (failed_rv == EXR_ERR_OUT_OF_MEMORY && memory_was_there(x->ctx, &x->infos[failed_chunk]))
            return gp__fail(x->ctx, GP_ERR_BAD_INPUT, x->path,
                            "cannot decode chunk %lld of %lld: damaged data (the decoder "
                            "said %s, but the memory it needs is free)",
                            (long long)failed_chunk, (long long)x->count,
                            exr_get_error_code_as_string(failed_rv));
        char doing[80];
        snprintf(doing, sizeof doing, "cannot decode chunk %lld of %lld", (long long)failed_chunk,
                 (long long)x->count);
        return gp__exr_fail(x->ctx, x->path, &x->s, failed_rv, doing);
    }
    return GP_OK;
}

/* The luminance weights of the file's primaries: row Y of their RGB-to-XYZ matrix. */
static void
luminance_weights(const float chroma[8], double w[3])
{
    double m[3][3];
    if (!gp__rgb_to_xyz_matrix(chroma, m)) {
        w[0] = 0.2126;
        w[1] = 0.7152;
        w[2] = 0.0722;
        return;
    }
    double sum = m[1][0] + m[1][1] + m[1][2];
    for (int k = 0; k < 3; k++)
        w[k] = m[1][k] / sum;
}

/* Checks the sampling of the selected channels and sizes the chroma planes. */
static gp_status
check_sampling(gp_ctx *ctx, const char *path, const exr_attr_chlist_t *ch, const exr_selection *sel,
               exr_target *t)
{
    for (int k = 0; k < 3; k++) {
        int idx = sel->index[k];
        if (idx < 0)
            continue;
        const exr_attr_chlist_entry_t *c = &ch->entries[idx];
        bool chroma = sel->model == MODEL_YC && k > 0;
        if (!chroma && (c->x_sampling != 1 || c->y_sampling != 1))
            return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                            "channel %s is subsampled %dx%d (only RY and BY may be)", c->name.str,
                            (int)c->x_sampling, (int)c->y_sampling);
        if (!chroma)
            continue;
        int32_t xs = c->x_sampling, ys = c->y_sampling;
        /* The decoder's row arithmetic assumes chunks start on sampled lines. */
        if (xs < 1 || ys < 1 || xs > 64 || ys > 64 || t->tiled || t->min_x % xs != 0 ||
            t->min_y % ys != 0 || (t->lines_per_chunk > 1 && t->lines_per_chunk % ys != 0))
            return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                            "channel %s: sampling %dx%d with a data window at %d,%d and %d lines "
                            "per chunk is not supported",
                            c->name.str, (int)xs, (int)ys, (int)t->min_x, (int)t->min_y,
                            (int)t->lines_per_chunk);
        t->xs[k - 1] = xs;
        t->ys[k - 1] = ys;
        /* One spare sample per row and column: the library counts samples its own way. */
        t->plane_w[k - 1] = (int32_t)(t->width / xs + 1);
    }
    return GP_OK;
}

/* Geometry of the chosen part: data window, tiling, lines per chunk, chunk count. */
static gp_status
read_geometry(gp_ctx *ctx, const char *path, exr_context_t e, gp__exr_source *s, int part,
              exr_target *t, int64_t *chunks, gp_image_info *info)
{
    exr_attr_box2i_t dw, disp;
    exr_result_t rv = exr_get_data_window(e, part, &dw);
    if (rv != EXR_ERR_SUCCESS)
        return gp__exr_fail(ctx, path, s, rv, "no data window");
    t->min_x = dw.min.x;
    t->min_y = dw.min.y;
    t->width = (int64_t)dw.max.x - dw.min.x + 1;
    t->height = (int64_t)dw.max.y - dw.min.y + 1;
    gp_status st = gp__ctx_check_image(ctx, path, t->width, t->height);
    if (st != GP_OK)
        return st;
    if (exr_get_display_window(e, part, &disp) == EXR_ERR_SUCCESS &&
        (disp.min.x != dw.min.x || disp.min.y != dw.min.y || disp.max.x != dw.max.x ||
         disp.max.y != dw.max.y)) {
        char text[200];
        snprintf(text, sizeof text,
                 "data window (%d,%d)-(%d,%d) differs from display window (%d,%d)-(%d,%d); the "
                 "image is the data window",
                 (int)dw.min.x, (int)dw.min.y, (int)dw.max.x, (int)dw.max.y, (int)disp.min.x,
                 (int)disp.min.y, (int)disp.max.x, (int)disp.max.y);
        gp__exr_note_append(info, text);
    }
    exr_storage_t storage;
    rv = exr_get_storage(e, part, &storage);
    if (rv != EXR_ERR_SUCCESS)
        return gp__exr_fail(ctx, path, s, rv, "no storage type");
    t->tiled = storage == EXR_STORAGE_TILED;
    if (t->tiled) {
        uint32_t tw, th;
        exr_tile_level_mode_t mode;
        exr_tile_round_mode_t round;
        int32_t lw, lh, nlx = 1, nly = 1;
        rv = exr_get_tile_descriptor(e, part, &tw, &th, &mode, &round);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_get_level_sizes(e, part, 0, 0, &lw, &lh);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_get_tile_levels(e, part, &nlx, &nly);
        if (rv != EXR_ERR_SUCCESS)
            return gp__exr_fail(ctx, path, s, rv, "bad tile description");
        if (tw == 0 || th == 0 || tw > GP__EXR_MAX_TILE_SIDE || th > GP__EXR_MAX_TILE_SIDE ||
            lw != t->width || lh != t->height)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "tiles of %ux%u over a %dx%d top level do not fit the %lldx%lld data "
                            "window",
                            tw, th, (int)lw, (int)lh, (long long)t->width, (long long)t->height);
        t->tile_w = (int32_t)tw;
        t->tile_h = (int32_t)th;
        if (mode != EXR_TILE_ONE_LEVEL) {
            char text[96];
            /* A mip-map's levels shrink both sides at once; a rip-map's each side apart. */
            if (mode == EXR_TILE_MIPMAP_LEVELS)
                snprintf(text, sizeof text, "mip-map with %d levels: read the top level", (int)nlx);
            else
                snprintf(text, sizeof text, "rip-map with %dx%d levels: read the top level",
                         (int)nlx, (int)nly);
            gp__exr_note_append(info, text);
        }
        *chunks = ((t->width + tw - 1) / tw) * ((t->height + th - 1) / th);
    } else {
        int32_t lpc = 0;
        rv = exr_get_scanlines_per_chunk(e, part, &lpc);
        if (rv != EXR_ERR_SUCCESS)
            return gp__exr_fail(ctx, path, s, rv, "bad compression");
        if (lpc < 1 || lpc > 256)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "%d scanlines per chunk", (int)lpc);
        t->lines_per_chunk = lpc;
        *chunks = (t->height + lpc - 1) / lpc;
    }
    int32_t declared = 0;
    rv = exr_get_chunk_count(e, part, &declared);
    if (rv != EXR_ERR_SUCCESS)
        return gp__exr_fail(ctx, path, s, rv, "no chunk count");
    if (declared < *chunks)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "%d chunks declared, but the top level needs %lld", (int)declared,
                        (long long)*chunks);
    /* A cheap bound before any table is read: a damaged header can claim billions of
     * chunks, and the library would read (or reconstruct) a table that large. */
    uint64_t need = (uint64_t)declared * MIN_CHUNK_BYTES;
    if (need > s->size)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "%d chunks need at least %llu bytes, but the file has %llu (truncated?)",
                        (int)declared, (unsigned long long)need, (unsigned long long)s->size);
    return GP_OK;
}

/* Linear interpolation of a sampled plane at pixel (x, y) of the data window; the plane rows
 * it needs are in the window. */
static double
plane_sample(const exr_target *t, int p, int64_t x, int64_t y)
{
    int32_t pw = t->plane_w[p];
    int64_t ph = (t->height - 1) / t->ys[p] + 1, pwn = (t->width - 1) / t->xs[p] + 1;
    double fx = (double)x / t->xs[p], fy = (double)y / t->ys[p];
    int64_t ix = (int64_t)fx, iy = (int64_t)fy;
    double tx = fx - (double)ix, ty = fy - (double)iy;
    int64_t ix1 = ix + 1 < pwn ? ix + 1 : ix, iy1 = iy + 1 < ph ? iy + 1 : iy;
    const float *r0 = t->plane[p] + (size_t)(iy - t->plane_row0[p]) * (size_t)pw;
    const float *r1 = t->plane[p] + (size_t)(iy1 - t->plane_row0[p]) * (size_t)pw;
    double top = r0[ix] * (1 - tx) + r0[ix1] * tx;
    double bot = r1[ix] * (1 - tx) + r1[ix1] * tx;
    return top * (1 - ty) + bot * ty;
}

/*
 * Luminance/chroma to RGB for row y of the window, as OpenEXR's RgbaYca does: RY = (R - Y) / Y,
 * BY = (B - Y) / Y, so R = (RY + 1) Y, B = (BY + 1) Y, and G follows from Y = wr R + wg G + wb B.
 * The chroma planes are subsampled; they are interpolated linearly between samples (OpenEXR
 * uses a longer filter; the difference is far below what a print shows).
 */
static void
yc_row(const exr_target *t, const double w[3], int64_t y, float *out)
{
    const float *row = t->rgb + (size_t)(y - t->row0) * (size_t)t->width * 3;
    for (int64_t x = 0; x < t->width; x++) {
        double lum = row[x * 3];
        double ry = plane_sample(t, 0, x, y), by = plane_sample(t, 1, x, y);
        double r = (ry + 1) * lum, b = (by + 1) * lum;
        double g = (lum - r * w[0] - b * w[2]) / w[1];
        out[x * 3] = (float)r;
        out[x * 3 + 1] = (float)g;
        out[x * 3 + 2] = (float)b;
    }
}

/* The rows of the image a window's bands cover. */
static void
band_rows(const exr_reader *x, int64_t b0, int64_t b1, int64_t *y0, int64_t *y1)
{
    *y0 = b0 * x->band_h;
    *y1 = b1 * x->band_h < x->t.height ? b1 * x->band_h : x->t.height;
}

/* The rows of the window that row y needs: itself, and for luminance/chroma the plane rows it
 * interpolates between. */
static void
needed_rows(const exr_reader *x, int64_t y, int64_t *lo, int64_t *hi)
{
    *lo = *hi = y;
    if (x->sel.model != MODEL_YC || x->dwa)
        return;
    for (int p = 0; p < 2; p++) {
        int64_t ys = x->t.ys[p], ph = (x->t.height - 1) / ys + 1;
        int64_t iy = y / ys, iy1 = iy + 1 < ph ? iy + 1 : iy;
        if (iy * ys < *lo)
            *lo = iy * ys;
        if (iy1 * ys > *hi)
            *hi = iy1 * ys;
    }
}

/* Decodes the window of bands from the one holding row `lo` on, covering at least row `hi`. */
static gp_status
fill_window(exr_reader *x, int64_t lo, int64_t hi)
{
    exr_target *t = &x->t;
    int64_t b0 = lo / x->band_h, b1 = b0 + x->window_bands;
    if (b1 <= hi / x->band_h)
        b1 = hi / x->band_h + 1;
    if (b1 > x->nbands)
        b1 = x->nbands;
    x->wb0 = x->wb1 = 0;
    int64_t y0, y1;
    band_rows(x, b0, b1, &y0, &y1);
    t->row0 = y0;
    gp_status st;
    if (x->dwa) {
        st = gp__exr_dwa_read(x->dwa, x->path, t->min_x, t->min_y, t->width, y0, y1 - y0, t->rgb);
    } else {
        /* The first plane row at or after the window's first row: chunks start on sampled
         * lines, so it is the first the window's chunks hold. */
        for (int p = 0; p < 2 && x->sel.model == MODEL_YC; p++)
            t->plane_row0[p] = (y0 + t->ys[p] - 1) / t->ys[p];
        x->s.has_error = 0;
        st = decode_chunks(x, t, b0 * x->chunks_per_band,
                           b1 * x->chunks_per_band < x->count ? b1 * x->chunks_per_band : x->count);
    }
    if (st == GP_OK) {
        x->wb0 = b0;
        x->wb1 = b1;
    }
    return st;
}

/* Serves rows [y, end) through the window, decoding it as needed. */
static gp_status
read_windowed(exr_reader *x, int64_t y0, int64_t y, int64_t stop, float *out)
{
    const exr_target *t = &x->t;
    const size_t row_floats = (size_t)t->width * 3;
    for (; y < stop;) {
        int64_t lo, hi, w0, w1;
        needed_rows(x, y, &lo, &hi);
        band_rows(x, x->wb0, x->wb1, &w0, &w1);
        if (x->wb0 == x->wb1 || lo < w0 || hi >= w1) {
            gp_status st = fill_window(x, lo, hi);
            if (st != GP_OK)
                return st;
            band_rows(x, x->wb0, x->wb1, &w0, &w1);
        }
        /* Every row the window can give, from y on. */
        int64_t end = y;
        for (; end < stop; end++) {
            needed_rows(x, end, &lo, &hi);
            if (lo < w0 || hi >= w1)
                break;
        }
        float *dst = out + (size_t)(y - y0) * row_floats;
        const float *src = t->rgb + (size_t)(y - w0) * row_floats;
        if (x->dwa || x->sel.model == MODEL_RGB) {
            memcpy(dst, src, (size_t)(end - y) * row_floats * sizeof *dst);
        } else if (x->sel.model == MODEL_Y) {
            for (size_t i = 0; i < (size_t)(end - y) * (size_t)t->width; i++)
                dst[i * 3] = dst[i * 3 + 1] = dst[i * 3 + 2] = src[i * 3];
        } else {
#pragma omp parallel for schedule(static) num_threads(x->threads)
            for (int64_t r = y; r < end; r++)
                yc_row(t, x->weights, r, out + (size_t)(r - y0) * row_floats);
        }
        y = end;
    }
    return GP_OK;
}

static gp_status
exr_read(void *state, int32_t y0, int32_t rows, float *out)
{
    exr_reader *x = state;
    const int64_t y1 = (int64_t)y0 + rows, bh = x->band_h;
    /* The bands wholly inside the request: decoded straight into the caller's rows, all in one
     * parallel run, when every channel is there to be written (absent ones must read as 0). */
    int64_t b0 = (y0 + bh - 1) / bh, b1 = y1 == x->t.height ? x->nbands : y1 / bh;
    bool direct = !x->dwa && x->sel.model == MODEL_RGB && x->sel.index[0] >= 0 &&
                  x->sel.index[1] >= 0 && x->sel.index[2] >= 0 && b1 > b0 &&
                  !(x->wb0 <= b0 && b1 <= x->wb1);
    if (!direct)
        return read_windowed(x, y0, y0, y1, out);
    int64_t d0 = b0 * bh, d1 = b1 * bh < y1 ? b1 * bh : y1;
    gp_status st = read_windowed(x, y0, y0, d0, out);
    if (st != GP_OK)
        return st;
    exr_target t = x->t;
    t.rgb = out;
    t.row0 = y0;
    x->s.has_error = 0;
    int64_t c1 = b1 * x->chunks_per_band;
    st = decode_chunks(x, &t, b0 * x->chunks_per_band, c1 < x->count ? c1 : x->count);
    if (st != GP_OK)
        return st;
    return read_windowed(x, y0, d1, y1, out);
}

static void
exr_close(void *state)
{
    exr_reader *x = state;
    gp_ctx *ctx = x->ctx;
    gp__exr_dwa_close(x->dwa);
    for (int i = 0; x->pipe_ready && i < x->threads; i++)
        if (x->pipe_ready[i])
            exr_decoding_destroy(x->e, &x->pipes[i]);
    gp__free(ctx, x->pipes);
    gp__free(ctx, x->pipe_ready);
    if (x->e)
        exr_finish(&x->e);
    gp__free(ctx, x->infos);
    gp__free(ctx, x->scratch);
    gp__free(ctx, x->t.rgb);
    gp__free(ctx, x->t.plane[0]);
    gp__free(ctx, x->t.plane[1]);
    gp__free(ctx, x);
}

/* Checks the chunk table against the file: no header may promise far more pixels than its
 * bytes can hold. */
static gp_status
check_expansion(exr_reader *x)
{
    uint64_t packed = 0, unpacked = 0;
    for (int64_t i = 0; i < x->count; i++) {
        packed += x->infos[i].packed_size;
        unpacked += x->infos[i].unpacked_size;
    }
    const exr_target *t = &x->t;
    uint64_t image_bytes = (uint64_t)t->width * (uint64_t)t->height * 3 * sizeof(float);
    uint64_t claim = unpacked > image_bytes ? unpacked : image_bytes;
    uint64_t allowed = x->s.size * MAX_EXPANSION + EXPANSION_SLACK;
    if (claim > allowed)
        return gp__fail(x->ctx, GP_ERR_LIMIT, x->path,
                        "%lldx%lld pixels would expand %llu stored bytes to %llu, more than "
                        "%d times the file's %llu bytes",
                        (long long)t->width, (long long)t->height, (unsigned long long)packed,
                        (unsigned long long)claim, MAX_EXPANSION, (unsigned long long)x->s.size);
    return GP_OK;
}

/* Sizes the window and allocates it, with the scratch for skipped channels (allocated here
 * because the context's allocator need not be thread-safe). */
static gp_status
alloc_window(exr_reader *x)
{
    gp_ctx *ctx = x->ctx;
    exr_target *t = &x->t;
    x->threads = gp__threads(ctx);
    x->chunks_per_band = t->tiled ? (t->width + t->tile_w - 1) / t->tile_w : 1;
    x->band_h = t->tiled ? t->tile_h : t->lines_per_chunk;
    x->nbands = (t->height + x->band_h - 1) / x->band_h;
    int64_t bands = (WINDOW_ROWS + x->band_h - 1) / x->band_h;
    /* Scanline chunks are decoded one per thread: give every thread one. */
    if (!t->tiled && !x->dwa && bands < x->threads)
        bands = x->threads;
    /* Luminance/chroma rows interpolate with the next plane row, up to ys rows further. */
    if (x->sel.model == MODEL_YC) {
        int32_t ys = t->ys[0] > t->ys[1] ? t->ys[0] : t->ys[1];
        bands += (ys + x->band_h - 1) / x->band_h + 1;
    }
    if (bands > x->nbands)
        bands = x->nbands;
    x->window_bands = bands;
    /* fill_window may add bands to reach a row's plane rows; never more than these. */
    int64_t rows = (bands + 1) * (int64_t)x->band_h;
    if (rows > t->height + x->band_h)
        rows = t->height + x->band_h;
    /* DWA's window rows are all written (by gp__exr_dwa_read's threads) before any is read;
     * the core's chunks may leave an absent channel, which must read as 0 */
    t->rgb = x->dwa ? gp__alloc_array(ctx, (size_t)rows * (size_t)t->width, 3 * sizeof(float))
                    : gp__calloc_array(ctx, (size_t)rows * (size_t)t->width, 3 * sizeof(float));
    if (!t->rgb)
        return ctx->last_status;
    if (x->sel.model == MODEL_YC && !x->dwa) {
        for (int p = 0; p < 2; p++) {
            t->plane[p] = gp__calloc_array(
                ctx, (size_t)(rows / t->ys[p] + 2) * (size_t)t->plane_w[p], sizeof(float));
            if (!t->plane[p])
                return ctx->last_status;
        }
    }
    if (x->dwa)
        return GP_OK;
    x->scratch_floats = 1;
    for (int64_t i = 0; i < x->count; i++) {
        size_t n = (size_t)x->infos[i].width * (size_t)x->infos[i].height;
        if (n > x->scratch_floats)
            x->scratch_floats = n;
    }
    x->scratch = gp__alloc_array(ctx, (size_t)x->threads, x->scratch_floats * sizeof(float));
    x->pipes = x->scratch ? gp__alloc_array(ctx, (size_t)x->threads, sizeof *x->pipes) : NULL;
    x->pipe_ready = x->pipes ? gp__calloc_array(ctx, (size_t)x->threads, 1) : NULL;
    if (!x->pipe_ready)
        return ctx->last_status;
    for (int i = 0; i < x->threads; i++)
        x->pipes[i] = (exr_decode_pipeline_t)EXR_DECODE_PIPELINE_INITIALIZER;
    return GP_OK;
}

/* Everything after the header: choose, check, describe, and set up the decoding. */
static gp_status
setup(exr_reader *x, gp__decoder *out)
{
    gp_ctx *ctx = x->ctx;
    const char *path = x->path;
    exr_context_t e = x->e;
    gp__exr_source *s = &x->s;
    int parts = 0;
    exr_result_t rv = exr_get_count(e, &parts);
    if (rv != EXR_ERR_SUCCESS || parts < 1)
        return gp__exr_fail(ctx, path, s, rv ? rv : EXR_ERR_FILE_BAD_HEADER, "no parts");
    const exr_attr_chlist_t *ch = NULL;
    char view[64];
    gp_status st = gp__exr_choose_part(ctx, path, e, s, parts, &x->sel, &ch, view, sizeof view);
    if (st != GP_OK)
        return st;
    exr_selection *sel = &x->sel;
    gp_image_info *info = &out->info;
    st = read_geometry(ctx, path, e, s, sel->part, &x->t, &x->count, info);
    if (st == GP_OK)
        st = check_sampling(ctx, path, ch, sel, &x->t);
    if (st != GP_OK)
        return st;
    x->infos = gp__alloc_array(ctx, (size_t)x->count, sizeof *x->infos);
    if (!x->infos)
        return ctx->last_status;
    s->has_error = 0;
    st = read_chunk_infos(ctx, path, e, s, sel->part, &x->t, x->infos, x->count);
    if (st == GP_OK)
        st = check_expansion(x);
    if (st != GP_OK)
        return st;
    exr_compression_t comp = EXR_COMPRESSION_NONE;
    exr_get_compression(e, sel->part, &comp);
    bool dwa = comp == EXR_COMPRESSION_DWAA || comp == EXR_COMPRESSION_DWAB;
    if (dwa && (sel->part != 0 || sel->layer[0]))
        return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                        "%s in part %d%s%s is not supported by OpenEXR 3.1's C core",
                        gp__exr_compression_name(comp), sel->part, sel->layer[0] ? ", layer " : "",
                        sel->layer);
    if (dwa) {
        st = gp__exr_dwa_open(ctx, path, s, x->t.width, &x->dwa);
        if (st != GP_OK)
            return st;
    }
    float chroma[8];
    gp__exr_read_chromaticities(e, sel->part, info, chroma);
    bool wide = false;
    for (int k = 0; k < 3; k++)
        if (sel->index[k] >= 0 && ch->entries[sel->index[k]].pixel_type != EXR_PIXEL_HALF)
            wide = true;
    if (dwa && wide)
        gp__exr_note_append(info, "float channels read at half precision (DWA keeps lossy "
                                  "channels as half)");
    if (sel->model == MODEL_YC)
        luminance_weights(chroma, x->weights);
    gp__exr_describe(ctx, path, e, ch, sel, parts, view, info);
    if (info->has_chromaticities) {
        st = gp__primaries_matrix(ctx, path, chroma, &out->convert, out->matrix);
        if (st != GP_OK)
            return st;
    }
    return alloc_window(x);
}

/* ---- entry points ---- */

bool
gp__exr_sniff(const uint8_t *data, size_t size)
{
    return size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01;
}

gp_status
gp__exr_open(gp_ctx *ctx, const char *path, const gp__source *src, gp__decoder *out)
{
    memset(out, 0, sizeof *out);
    exr_reader *x = gp__calloc_array(ctx, 1, sizeof *x);
    if (!x)
        return ctx->last_status;
    x->ctx = ctx;
    x->path = path;
    x->s.src = src;
    x->s.size = src->size;
    exr_context_initializer_t init = gp__exr_read_initializer(ctx, &x->s);
    exr_result_t rv = exr_start_read(&x->e, path, &init);
    gp_status st;
    if (rv != EXR_ERR_SUCCESS)
        st = gp__exr_fail(ctx, path, &x->s, rv, "not a readable OpenEXR file");
    else
        st = setup(x, out);
    return gp__decoder_take(out, st, (int32_t)x->t.width, (int32_t)x->t.height, x, exr_read,
                            exr_close);
}
