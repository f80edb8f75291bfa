/* SPDX-License-Identifier: MIT */
/*
 * DWAA/DWAB parts of OpenEXR files. OpenEXR 3.1's C core has no DWA decoder ("DWA/B
 * decompression not yet implemented in C"), so they go through the C++ library's RGBA
 * interface, asked for row ranges as the reader needs them (it keeps the last chunks it
 * decoded, so rows asked in order decode each chunk once). That interface opens files by name
 * only. It returns half values and converts luminance/chroma and luminance-only pixels to RGB
 * itself (with the file's chromaticities), which is why only unlayered part-0 channels
 * qualify: the core has already checked the header and the chunk table, and chosen the same
 * channels.
 */
#include "formats/exr_source.h"
#include "core/input.h"
#include "formats/exr_dwa.h"

/* OpenEXR's C interface to its C++ RGBA reader: the only decoder of DWAA/DWAB in 3.1. */
#include <ImfCRgbaFile.h>

#include <errno.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Half to float, exactly (every half is a float). */
static float
half_to_float(uint16_t h)
{
    uint32_t sign = (uint32_t)(h >> 15) << 31, exp = (h >> 10) & 0x1f, man = h & 0x3ffu;
    uint32_t bits;
    if (exp == 0x1f) {
        bits = sign | 0x7f800000u | (man << 13);
    } else if (exp != 0) {
        bits = sign | ((exp + 112) << 23) | (man << 13);
    } else if (man == 0) {
        bits = sign;
    } else {
        /* Subnormal: normalize the mantissa. */
        int e = -1;
        do {
            e++;
            man <<= 1;
        } while (!(man & 0x400u));
        bits = sign | ((uint32_t)(112 - e) << 23) | ((man & 0x3ffu) << 13);
    }
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

/* The C++ library's error text as a status: running out of memory is a resource failure (exit
 * 3), anything else a bad file. */
static gp_status
imf_status(const char *message)
{
    return strstr(message, "bad_alloc") || strstr(message, "allocate memory") ? GP_ERR_NOMEM
                                                                              : GP_ERR_BAD_INPUT;
}

/* OpenEXR 3.1.5's DWA decoder crashes (SIGSEGV in ScanLineInputFile::readPixels) instead of
 * throwing when an allocation fails near an address-space limit (measured under ulimit -v
 * 38-41 MB for a 1024x512 image). So room for its buffers is asked for first: if a block of
 * several decoded chunks cannot be had now, it is reported as out of memory instead. */
static bool
dwa_headroom(int64_t width)
{
    size_t chunk = (size_t)(width > 0 ? width : 1) * 256 * 4 * sizeof(float);
    size_t want = 2 * chunk + ((size_t)4 << 20);
    void *probe = malloc(want);
    free(probe);
    return probe != NULL;
}

struct gp__exr_dwa {
    gp_ctx *ctx;
    ImfInputFile *in;
    ImfRgba *px; /* one request's rows, grown as asked */
    size_t px_count;
};

gp_status
gp__exr_dwa_open(gp_ctx *ctx, const char *path, gp__exr_source *s, int64_t width, gp__exr_dwa **out)
{
    *out = NULL;
    /* The C++ reader trusts headers more than the core does: a fuzzed header that the core
     * tolerated made it allocate 1.7 GB for a 600-byte file. Only strictly valid headers go.
     * (Its tile limit is the one the file's first reading passed.) */
    exr_context_initializer_t init = gp__exr_read_initializer(ctx, s);
    init.flags = EXR_CONTEXT_FLAG_STRICT_HEADER;
    exr_context_t strict = NULL;
    s->has_error = 0;
    exr_result_t rv = exr_start_read(&strict, path, &init);
    if (strict)
        exr_finish(&strict);
    if (rv != EXR_ERR_SUCCESS)
        return gp__exr_fail(ctx, path, s, rv, "header not strictly valid, as DWA decoding needs");
    char name[4096];
    bool temp = s->src->fd < 0;
    if (!temp) {
        /* The file itself, through the descriptor already open: the same file even if its
         * name has since been replaced, and standard input too. */
        snprintf(name, sizeof name, "/proc/self/fd/%d", s->src->fd);
    } else {
        /* A stream read into memory: the C++ interface opens files by name only, so the bytes
         * go to a private temporary file, unlinked as soon as it is open. */
        snprintf(name, sizeof name, "%s/glossprint-exr-XXXXXX", gp__temp_dir());
        int fd = gp__temp_create(ctx, name);
        if (fd < 0)
            return gp__fail(ctx, GP_ERR_IO, path,
                            "cannot create a temporary file for DWA decoding: %s", strerror(errno));
        uint64_t done = 0;
        while (done < s->size) {
            ssize_t n = write(fd, s->src->data + done, (size_t)(s->size - done));
            if (n <= 0)
                break;
            done += (uint64_t)n;
        }
        bool written = done == s->size && close(fd) == 0;
        if (done != s->size)
            close(fd);
        if (!written) {
            gp__temp_remove(ctx, name, true);
            return gp__fail(ctx, GP_ERR_IO, path, "cannot write a temporary file for DWA decoding");
        }
    }
    if (!dwa_headroom(width)) {
        if (temp)
            gp__temp_remove(ctx, name, true);
        return gp__fail(ctx, GP_ERR_NOMEM, path,
                        "out of memory: no room for the OpenEXR library's DWA decoder");
    }
    ImfInputFile *in = ImfOpenInputFile(name);
    if (temp)
        gp__temp_remove(ctx, name, true);
    if (!in)
        return gp__fail(ctx, imf_status(ImfErrorMessage()), path, "OpenEXR (DWA): %s",
                        ImfErrorMessage());
    gp__exr_dwa *dwa = gp__alloc(ctx, sizeof *dwa);
    if (!dwa) {
        ImfCloseInputFile(in);
        return ctx->last_status;
    }
    memset(dwa, 0, sizeof *dwa);
    dwa->ctx = ctx;
    dwa->in = in;
    *out = dwa;
    return GP_OK;
}

gp_status
gp__exr_dwa_read(gp__exr_dwa *dwa, const char *path, int32_t min_x, int32_t min_y, int64_t width,
                 int64_t y0, int64_t rows, float *rgb)
{
    gp_ctx *ctx = dwa->ctx;
    size_t n = (size_t)width * (size_t)rows;
    if (n > dwa->px_count) {
        gp__free(ctx, dwa->px);
        dwa->px_count = 0;
        dwa->px = gp__alloc_array(ctx, n, sizeof *dwa->px);
        if (!dwa->px)
            return ctx->last_status;
        dwa->px_count = n;
    }
    /* The frame buffer is addressed in data-window coordinates: row min_y + y0 is its first. */
    ptrdiff_t origin = (ptrdiff_t)min_x + ((ptrdiff_t)min_y + (ptrdiff_t)y0) * (ptrdiff_t)width;
    if (!ImfInputSetFrameBuffer(dwa->in, dwa->px - origin, 1, (size_t)width) ||
        !ImfInputReadPixels(dwa->in, (int)(min_y + y0), (int)(min_y + y0 + rows - 1)))
        return gp__fail(ctx, imf_status(ImfErrorMessage()), path, "OpenEXR (DWA): %s",
                        ImfErrorMessage());
    const ImfRgba *px = dwa->px;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))
    for (size_t i = 0; i < n; i++) {
        uint16_t h[4];
        memcpy(h, &px[i], sizeof h);
        for (int c = 0; c < 3; c++)
            rgb[i * 3 + (size_t)c] = half_to_float(h[c]);
    }
    return GP_OK;
}

void
gp__exr_dwa_close(gp__exr_dwa *dwa)
{
    if (!dwa)
        return;
    ImfCloseInputFile(dwa->in);
    gp__free(dwa->ctx, dwa->px);
    gp__free(dwa->ctx, dwa);
}
