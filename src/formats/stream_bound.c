/* SPDX-License-Identifier: MIT */
/*
 * How much of a stream (standard input, a FIFO, a device) an image may take, from its header:
 * a stream has no size of its own, and /dev/zero would otherwise be read up to the input limit.
 * PFM says its size exactly, Radiance its width and height, OpenEXR (parsed by the OpenEXR
 * library itself) its data windows and channels.
 */
#include "internal.h"
#include "core/input.h"
#include "formats/fmt_exr.h"
#include "formats/fmt_pfm.h"
#include "formats/fmt_rgbe.h"
#include "formats/stream_bound.h"

#include <openexr.h>
#include <stdlib.h>
#include <string.h>

/* Room for a stream's slack over what its header describes: the chunk tables and leaders of
 * OpenEXR, a compressor's worst case (zlib grows incompressible data by 0.03%; OpenEXR's RLE by
 * 1/128), a trailer. Generous on purpose: the bound is against endless streams, not a check. */
#define SLACK (UINT64_C(1) << 20)

static bool
mul_u64(uint64_t a, uint64_t b, uint64_t *out)
{
    return !__builtin_mul_overflow(a, b, out);
}

static bool
is_space(uint8_t c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/* The next whitespace-separated token of a PFM header from *pos; false if it runs to the end. */
static bool
token(const uint8_t *data, size_t len, size_t *pos, char *out, size_t out_size)
{
    size_t p = *pos;
    while (p < len && is_space(data[p]))
        p++;
    size_t start = p;
    while (p < len && !is_space(data[p]))
        p++;
    if (p >= len || p - start >= out_size)
        return false;
    memcpy(out, data + start, p - start);
    out[p - start] = '\0';
    *pos = p;
    return true;
}

static gp__bound
pfm_bound(const uint8_t *data, size_t len, bool eof, uint64_t *total, int64_t dims[2])
{
    size_t pos = 2;
    char w[32], h[32], scale[64];
    if (!token(data, len, &pos, w, sizeof w) || !token(data, len, &pos, h, sizeof h) ||
        !token(data, len, &pos, scale, sizeof scale))
        return eof || len > 4096 ? GP__BOUND_NONE : GP__BOUND_MORE;
    char *end;
    unsigned long long width = strtoull(w, &end, 10), height;
    if (*end)
        return GP__BOUND_NONE;
    height = strtoull(h, &end, 10);
    if (*end || width > (1u << 24) || height > (1u << 24))
        return GP__BOUND_NONE;
    /* One whitespace byte ends the header; the samples follow. */
    *total = (uint64_t)pos + 1 + width * height * (data[1] == 'F' ? 3u : 1u) * 4u;
    dims[0] = (int64_t)width;
    dims[1] = (int64_t)height;
    return GP__BOUND_KNOWN;
}

/* Radiance: the header ends at an empty line; the resolution line gives height and width. */
static gp__bound
rgbe_bound(const uint8_t *data, size_t len, bool eof, uint64_t *total, int64_t dims[2])
{
    const uint8_t *blank = NULL;
    for (size_t i = 0; i + 1 < len; i++)
        if (data[i] == '\n' && data[i + 1] == '\n') {
            blank = data + i + 2;
            break;
        }
    const uint8_t *stop = data + len;
    const uint8_t *nl = blank ? memchr(blank, '\n', (size_t)(stop - blank)) : NULL;
    if (!nl)
        return eof ? GP__BOUND_NONE : GP__BOUND_MORE;
    char line[128];
    size_t n = (size_t)(nl - blank);
    if (n >= sizeof line)
        return GP__BOUND_NONE;
    memcpy(line, blank, n);
    line[n] = '\0';
    char s1, a1, s2, a2;
    unsigned long long first, second;
    if (sscanf(line, " %c%c %llu %c%c %llu", &s1, &a1, &first, &s2, &a2, &second) != 6 ||
        first > (1u << 24) || second > (1u << 24))
        return GP__BOUND_NONE;
    /* A scanline at worst: its 4-byte marker, then per channel a count byte per 128 bytes. */
    const uint64_t header = (uint64_t)(nl + 1 - data);
    *total = header + first * (16 + second * 5) + SLACK;
    /* "-Y H +X W" is the usual order; an X first is a transposed image, X still the width */
    const bool y_first = a1 == 'Y' || a1 == 'y';
    dims[0] = (int64_t)(y_first ? second : first);
    dims[1] = (int64_t)(y_first ? first : second);
    return GP__BOUND_KNOWN;
}

/* What the OpenEXR library's read callback serves: the bytes read so far. */
typedef struct partial {
    const uint8_t *data;
    size_t len;
    bool short_read;
} partial;

static int64_t
partial_read(exr_const_context_t e, void *user, void *buffer, uint64_t size, uint64_t offset,
             exr_stream_error_func_ptr_t error_cb)
{
    (void)e;
    (void)error_cb;
    partial *p = user;
    if (offset >= p->len) {
        p->short_read = true;
        return 0;
    }
    uint64_t n = p->len - offset < size ? p->len - offset : size;
    if (n < size)
        p->short_read = true;
    memcpy(buffer, p->data + offset, n);
    return (int64_t)n;
}

static void
quiet(exr_const_context_t e, exr_result_t code, const char *msg)
{
    (void)e;
    (void)code;
    (void)msg;
}

/* The bytes every part's pixels take unpacked, by the header's windows and channels. */
static uint64_t
exr_pixel_bytes(exr_context_t e, int parts, int64_t dims[2])
{
    uint64_t sum = 0;
    for (int part = 0; part < parts; part++) {
        exr_attr_box2i_t dw;
        const exr_attr_chlist_t *ch = NULL;
        exr_storage_t storage;
        if (exr_get_data_window(e, part, &dw) != EXR_ERR_SUCCESS ||
            exr_get_channels(e, part, &ch) != EXR_ERR_SUCCESS || !ch ||
            exr_get_storage(e, part, &storage) != EXR_ERR_SUCCESS)
            return UINT64_MAX;
        uint64_t w = (uint64_t)((int64_t)dw.max.x - dw.min.x + 1);
        uint64_t h = (uint64_t)((int64_t)dw.max.y - dw.min.y + 1);
        /* the widest and the tallest part: any may be the one read */
        dims[0] = (int64_t)w > dims[0] ? (int64_t)w : dims[0];
        dims[1] = (int64_t)h > dims[1] ? (int64_t)h : dims[1];
        uint64_t bytes = 0;
        for (int c = 0; c < ch->num_channels; c++)
            bytes += (ch->entries[c].pixel_type == EXR_PIXEL_HALF ? 2u : 4u);
        uint64_t part_bytes;
        if (!mul_u64(w, h, &part_bytes) || !mul_u64(part_bytes, bytes, &part_bytes))
            return UINT64_MAX;
        /* Tiled parts may hold mip or rip levels: at most 4x the full level. */
        if (storage == EXR_STORAGE_TILED || storage == EXR_STORAGE_DEEP_TILED)
            part_bytes = part_bytes > UINT64_MAX / 4 ? UINT64_MAX : part_bytes * 4;
        sum = UINT64_MAX - sum < part_bytes ? UINT64_MAX : sum + part_bytes;
    }
    return sum;
}

static gp__bound
exr_bound(const uint8_t *data, size_t len, bool eof, uint64_t *total, int64_t dims[2])
{
    partial p = {data, len, false};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.user_data = &p;
    init.read_fn = partial_read;
    init.error_handler_fn = quiet;
    exr_context_t e = NULL;
    exr_result_t rv = exr_start_read(&e, "(stream)", &init);
    gp__bound b = GP__BOUND_NONE;
    if (rv == EXR_ERR_SUCCESS) {
        int parts = 0;
        uint64_t chunks = 0, pixels = UINT64_MAX;
        if (exr_get_count(e, &parts) == EXR_ERR_SUCCESS) {
            for (int part = 0; part < parts; part++) {
                int32_t n = 0;
                if (exr_get_chunk_count(e, part, &n) == EXR_ERR_SUCCESS && n > 0)
                    chunks += (uint64_t)n;
            }
            pixels = exr_pixel_bytes(e, parts, dims);
        }
        /* Each chunk: its offset-table entry and a leader of at most 28 bytes (deep, tiled). */
        uint64_t packed = pixels > UINT64_MAX / 2 ? UINT64_MAX : pixels * 2;
        uint64_t sum = (uint64_t)len + chunks * 36 + SLACK;
        *total = UINT64_MAX - sum < packed ? UINT64_MAX : sum + packed;
        b = GP__BOUND_KNOWN;
    } else if (p.short_read && !eof) {
        b = GP__BOUND_MORE; /* the header goes on past what was read */
    }
    if (e)
        exr_finish(&e);
    return b;
}

gp__bound
gp__image_stream_bound(const uint8_t *data, size_t len, bool eof, uint64_t *total, int64_t dims[2])
{
    dims[0] = dims[1] = 0;
    if (gp__exr_sniff(data, len))
        return exr_bound(data, len, eof, total, dims);
    if (gp__pfm_sniff(data, len))
        return pfm_bound(data, len, eof, total, dims);
    if (gp__rgbe_sniff(data, len))
        return rgbe_bound(data, len, eof, total, dims);
    return len < 16 && !eof ? GP__BOUND_MORE : GP__BOUND_NONE;
}
