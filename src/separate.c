/* SPDX-License-Identifier: MIT */
/*
 * Separation, the driver: checks the configuration, reads the ink map strip by strip (from its
 * TIFF or from memory), converts each strip through the colour transform in parallel and hands
 * it to the PDF or TIFF writer, inside an atomic output (docs/press.md).
 */
#include "separate_internal.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <strings.h>
#include "tiff_open.h"
#include <time.h>
#include <unistd.h>

/* Where the ink map's rows come from: a TIFF read strip by strip, or a map in memory. */
typedef struct sep_source {
    gp_ctx *ctx;
    const char *path; /* NULL for a map in memory */
    const gp_inkmap *inkmap;
    TIFF *tif;
    gp__tiff_messages msg;
    int32_t width, height;
    int bits;
    uint8_t *row; /* one file row */
} sep_source;

/* Opens an ink map TIFF for reading row by row: 8 or 16 bits, four contiguous samples. */
static gp_status
source_open_file(sep_source *s)
{
    gp_ctx *ctx = s->ctx;
    FILE *probe = fopen(s->path, "rb"); /* libtiff reports a missing file as a format error */
    if (!probe)
        return gp__fail(ctx, GP_ERR_IO, s->path, "cannot open: %s", strerror(errno));
    fclose(probe);
    s->tif = gp__tiff_open(&s->msg, s->path, "r");
    if (!s->tif)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, s->path, "cannot open as TIFF: %s",
                        gp__tiff_reason(&s->msg));
    uint32_t w = 0, h = 0;
    uint16_t spp = 0, bits = 0, planar = PLANARCONFIG_CONTIG, format = SAMPLEFORMAT_UINT;
    TIFFGetField(s->tif, TIFFTAG_IMAGEWIDTH, &w);
    TIFFGetField(s->tif, TIFFTAG_IMAGELENGTH, &h);
    TIFFGetFieldDefaulted(s->tif, TIFFTAG_SAMPLESPERPIXEL, &spp);
    TIFFGetFieldDefaulted(s->tif, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(s->tif, TIFFTAG_PLANARCONFIG, &planar);
    TIFFGetFieldDefaulted(s->tif, TIFFTAG_SAMPLEFORMAT, &format);
    if (spp == 3)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, s->path,
                        "an ink map without white: 3 samples per pixel, separation needs 4 "
                        "(r, g, b and the white ink)");
    if (spp != 4 || (bits != 8 && bits != 16) || format != SAMPLEFORMAT_UINT ||
        planar != PLANARCONFIG_CONTIG)
        return gp__fail(ctx, GP_ERR_UNSUPPORTED, s->path,
                        "TIFF with %u samples of %u bits (format %u, planar %u): an ink map has 4 "
                        "contiguous unsigned samples of 8 or 16 bits",
                        spp, bits, format, planar);
    gp_status st = gp__image_check_size(ctx, s->path, w, h);
    size_t row_bytes = 0;
    if (st == GP_OK && !gp__size_mul3(w, 4, (size_t)bits / 8, &row_bytes))
        st = gp__fail(ctx, GP_ERR_LIMIT, s->path, "TIFF: row size overflows");
    if (st == GP_OK && (tmsize_t)row_bytes != TIFFScanlineSize(s->tif))
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, s->path, "TIFF: inconsistent scanline size");
    if (st != GP_OK)
        return st;
    s->width = (int32_t)w;
    s->height = (int32_t)h;
    s->bits = bits;
    s->row = gp__alloc(ctx, row_bytes);
    return s->row ? GP_OK : ctx->last_status;
}

/* Reads rows y .. y + rows - 1 as 8-bit r, g, b, w. */
static gp_status
source_read(sep_source *s, int32_t y, int32_t rows, uint8_t *rgbw)
{
    size_t n = (size_t)s->width * 4;
    if (s->inkmap) {
        memcpy(rgbw, gp_inkmap_data_const(s->inkmap) + (size_t)y * n, n * (size_t)rows);
        return GP_OK;
    }
    for (int32_t r = 0; r < rows; r++) {
        if (TIFFReadScanline(s->tif, s->row, (uint32_t)(y + r), 0) != 1)
            return gp__fail(s->ctx, GP_ERR_BAD_INPUT, s->path, "TIFF: cannot read row %d: %s",
                            (int)(y + r), gp__tiff_reason(&s->msg));
        uint8_t *dst = rgbw + (size_t)r * n;
        if (s->bits == 8) {
            memcpy(dst, s->row, n);
        } else {
            /* 16-bit maps were scaled by 257 from 8 bits: round back (as gp_inkmap_read) */
            const uint16_t *p = (const uint16_t *)(const void *)s->row;
            for (size_t i = 0; i < n; i++)
                dst[i] = (uint8_t)(((unsigned)p[i] + 128u) / 257u);
        }
    }
    return GP_OK;
}

static void
source_close(sep_source *s)
{
    if (s->tif)
        TIFFClose(s->tif);
    gp__free(s->ctx, s->row);
}

static bool
has_suffix(const char *path, const char *suffix)
{
    size_t n = strlen(path), m = strlen(suffix);
    return n >= m && strcasecmp(path + n - m, suffix) == 0;
}

/* Checks the configuration and fills in its defaults and the job's geometry in `info`. */
static gp_status
resolve_config(gp_ctx *ctx, const char *out_path, const gp_separate_config *in,
               gp_separate_config *c, gp_separation_info *info)
{
    gp_separate_config defaults = GP_SEPARATE_INIT;
    if (in && !gp__options_prefix(&defaults, in, sizeof defaults))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                        "gp_separate_config of %zu bytes: initialize it with GP_SEPARATE_INIT",
                        in->size);
    *c = defaults;
    if (c->format == GP_SEPARATE_AUTO) {
        if (has_suffix(out_path, ".pdf"))
            c->format = GP_SEPARATE_PDF;
        else if (has_suffix(out_path, ".tif") || has_suffix(out_path, ".tiff"))
            c->format = GP_SEPARATE_TIFF;
        else
            return gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                            "cannot tell the format from the name: use .pdf, .tif or .tiff");
    }
    const char *name = c->silver ? "CL 4713 SILVER" : (c->white_name ? c->white_name : "White");
    bool name_ok = *name && strlen(name) < sizeof info->white_name;
    for (const char *p = name; *p; p++)
        name_ok = name_ok && *p >= 0x20 && *p < 0x7f;
    bool alt_ok = true;
    for (int k = 0; k < 4; k++)
        alt_ok = alt_ok && c->white_alternate[k] >= 0 && c->white_alternate[k] <= 1;
    if (c->format != GP_SEPARATE_PDF && c->format != GP_SEPARATE_TIFF)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, out_path, "unknown separation format %d",
                        (int)c->format);
    if (c->intent < 0 || c->intent > 3 || (c->bits != 8 && c->bits != 16) || c->tac_percent < 0 ||
        c->tac_percent > 400 || c->dpi < 0 || c->dpi > 1e5 || c->width_mm < 0 || c->bleed_mm < 0 ||
        c->bleed_mm > 100 || !alt_ok)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                        "separation settings out of range (intent 0-3, bits 8 or 16, TAC 0-400, "
                        "bleed 0-100 mm, alternate 0-1)");
    if (!name_ok)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                        "the white's name must be 1 to %zu printable ASCII characters",
                        sizeof info->white_name - 1);
    memset(info, 0, sizeof *info);
    info->format = c->format;
    info->bits = c->bits;
    info->silver = c->silver != 0;
    info->tiff_form = c->tiff_form;
    snprintf(info->white_name, sizeof info->white_name, "%s", name);
    memcpy(info->white_alternate, c->white_alternate, sizeof info->white_alternate);
    return GP_OK;
}

/* Fills the geometry once the image's size is known. */
static gp_status
set_geometry(gp_ctx *ctx, const char *out_path, const gp_separate_config *c, int32_t w, int32_t h,
             gp_separation_info *info, int32_t *bleed_px)
{
    double dpi = c->dpi > 0 ? c->dpi : 700.0;
    if (c->width_mm > 0)
        dpi = (double)w * 25.4 / c->width_mm;
    if (!(dpi >= 1 && dpi <= 1e5))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                        "a print %.3f mm wide makes %.3f pixels per inch (1 to 100000)",
                        c->width_mm, dpi);
    double b = c->bleed_mm > 0 ? ceil(c->bleed_mm / 25.4 * dpi - 1e-9) : 0;
    if (c->format != GP_SEPARATE_PDF)
        b = 0; /* a TIFF has no page: the shop sets its bleed on the press */
    if (b > 1e6 || (double)w + 2 * b > 2e9 || (double)h + 2 * b > 2e9)
        return gp__fail(ctx, GP_ERR_LIMIT, out_path, "bleed of %.0f pixels is too large", b);
    *bleed_px = (int32_t)b;
    info->width = w;
    info->height = h;
    info->dpi = dpi;
    info->width_mm = (double)w / dpi * 25.4;
    info->height_mm = (double)h / dpi * 25.4;
    info->bleed_mm = b / dpi * 25.4;
    return GP_OK;
}

/* Converts and writes every strip. */
static gp_status
run_strips(gp__sep_job *job, gp__sep_color *color, sep_source *src)
{
    gp_ctx *ctx = job->ctx;
    const int32_t w = job->width, h = job->height;
    const size_t bytes = (size_t)job->info->bits / 8;
    uint8_t *rgbw = gp__alloc_array(ctx, (size_t)w * GP_SEP_STRIP_ROWS, 4);
    uint8_t *out = rgbw ? gp__alloc_array(ctx, (size_t)w * GP_SEP_STRIP_ROWS, 5 * bytes) : NULL;
    gp__sep_pdf *pdf = NULL;
    gp__sep_tiff *tif = NULL;
    gp_status st = out ? GP_OK : ctx->last_status;
    if (st == GP_OK)
        st = job->info->format == GP_SEPARATE_PDF ? gp__sep_pdf_begin(job, &pdf)
                                                  : gp__sep_tiff_begin(job, &tif);
    uint64_t limited = 0;
    double most = 0;
    for (int32_t y = 0; st == GP_OK && y < h; y += GP_SEP_STRIP_ROWS) {
        int32_t rows = h - y < GP_SEP_STRIP_ROWS ? h - y : GP_SEP_STRIP_ROWS;
        st = source_read(src, y, rows, rgbw);
        if (st != GP_OK)
            break;
#pragma omp parallel for schedule(static) num_threads(gp__threads(ctx))                           \
    reduction(+ : limited) reduction(max : most)
        for (int32_t r = 0; r < rows; r++)
            gp__sep_color_convert(color, rgbw + (size_t)r * (size_t)w * 4, (size_t)w,
                                  out + (size_t)r * (size_t)w * 5 * bytes, &limited, &most);
        st = pdf ? gp__sep_pdf_rows(pdf, out, rows) : gp__sep_tiff_rows(tif, out, rows);
        if (st == GP_OK)
            st = gp__progress(ctx, "separate", (uint64_t)(y + rows), (uint64_t)h);
    }
    if (st == GP_OK)
        st = pdf ? gp__sep_pdf_finish(pdf) : gp__sep_tiff_finish(tif);
    gp__sep_pdf_destroy(pdf);
    gp__sep_tiff_destroy(tif);
    gp__free(ctx, out);
    gp__free(ctx, rgbw);
    job->info->pixels = (uint64_t)w * (uint64_t)h;
    job->info->pixels_limited = limited;
    job->info->max_coverage_percent = most;
    return st;
}

static gp_status
separate(gp_ctx *ctx, sep_source *src, const char *out_path, const gp_separate_config *config,
         gp_separation_info *info)
{
    gp_separate_config c;
    gp_status st = resolve_config(ctx, out_path, config, &c, info);
    if (st == GP_OK)
        st = src->path ? source_open_file(src) : GP_OK;
    gp__sep_job job;
    memset(&job, 0, sizeof job);
    if (st == GP_OK)
        st = set_geometry(ctx, out_path, &c, src->width, src->height, info, &job.bleed_px);
    gp__sep_color *color = NULL;
    if (st == GP_OK)
        st = gp__sep_color_open(ctx, &c, info, &color);
    if (st != GP_OK)
        return st;
    const char *cond = c.condition
                           ? c.condition
                           : (info->press_description[0] ? info->press_description : "Custom");
    snprintf(info->condition, sizeof info->condition, "%s", cond);
    gp__sep_unique_id(out_path, job.doc_id);
    gp__sep_uuid(job.doc_id, info->document_id);
    if (info->format != GP_SEPARATE_PDF)
        info->document_id[0] = '\0';
    if (info->press_is_default)
        gp__note(ctx, info->press_profile,
                 "press profile: Ghostscript's default CMYK, a stand-in; ask the shop for "
                 "its press's profile (--press-profile)");
    gp__atomic a;
    st = gp__atomic_begin(ctx, out_path, &a);
    if (st == GP_OK) {
        job.ctx = ctx;
        job.path = out_path;
        job.tmp_path = a.tmp_path;
        job.cfg = &c;
        job.info = info;
        job.icc = gp__sep_color_press_icc(color, &job.icc_size);
        job.width = src->width;
        job.height = src->height;
        if (info->format == GP_SEPARATE_TIFF) {
            /* libtiff writes by path, so the stream is closed first (as gp_inkmap_write) */
            fclose(a.fp);
            a.fp = NULL;
        }
        job.fp = a.fp;
        st = run_strips(&job, color, src);
        if (st == GP_OK)
            st = gp__atomic_commit(ctx, &a);
        else
            gp__atomic_abort(ctx, &a);
    }
    gp__sep_color_close(color);
    return st;
}

void
gp__sep_unique_id(const char *seed, uint8_t id[16])
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    uint64_t parts[4] = {(uint64_t)ts.tv_sec, (uint64_t)ts.tv_nsec, (uint64_t)getpid(),
                         (uint64_t)(uintptr_t)&ts};
    /* Two FNV-1a 64 hashes with different bases over the seed and the parts. */
    uint64_t hash[2] = {0xcbf29ce484222325ull, 0x84222325cbf29ce4ull};
    for (int k = 0; k < 2; k++) {
        for (const unsigned char *p = (const unsigned char *)seed; p && *p; p++)
            hash[k] = (hash[k] ^ *p) * 0x100000001b3ull;
        for (size_t i = 0; i < sizeof parts; i++)
            hash[k] = (hash[k] ^ ((const uint8_t *)parts)[i]) * 0x100000001b3ull;
    }
    for (int i = 0; i < 16; i++)
        id[i] = (uint8_t)(hash[i / 8] >> (8 * (i % 8)));
    id[6] = (uint8_t)((id[6] & 0x0f) | 0x40); /* an RFC 4122 version 4 (random) UUID */
    id[8] = (uint8_t)((id[8] & 0x3f) | 0x80);
}

void
gp__sep_uuid(const uint8_t id[16], char out[46])
{
    char *p = out + snprintf(out, 46, "uuid:");
    for (int i = 0; i < 16; i++) {
        p += snprintf(p, 3, "%02x", id[i]);
        if (i == 3 || i == 5 || i == 7 || i == 9)
            *p++ = '-';
    }
    *p = '\0';
}

gp_status
gp_separate_file(gp_ctx *ctx, const char *inks_path, const char *out_path,
                 const gp_separate_config *config, gp_separation_info *info)
{
    if (!ctx || !inks_path || !out_path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, out_path, "gp_separate_file: bad arguments")
                   : GP_ERR_INVALID_ARG;
    gp_separation_info local;
    sep_source src;
    memset(&src, 0, sizeof src);
    src.ctx = ctx;
    src.path = inks_path;
    gp_status st = separate(ctx, &src, out_path, config, info ? info : &local);
    source_close(&src);
    return st;
}

gp_status
gp_separate_inkmap(gp_ctx *ctx, const gp_inkmap *inkmap, const char *out_path,
                   const gp_separate_config *config, gp_separation_info *info)
{
    if (!ctx || !inkmap || !out_path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                              "gp_separate_inkmap: bad arguments")
                   : GP_ERR_INVALID_ARG;
    gp_separation_info local;
    sep_source src;
    memset(&src, 0, sizeof src);
    src.ctx = ctx;
    src.inkmap = inkmap;
    src.width = gp_inkmap_width(inkmap);
    src.height = gp_inkmap_height(inkmap);
    return separate(ctx, &src, out_path, config, info ? info : &local);
}
