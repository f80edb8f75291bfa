/* SPDX-License-Identifier: MIT */
/*
 * Separation, the driver: the separation writer (gp_separation_writer_*), which checks the
 * configuration, converts the rows it is given through the colour transform in parallel and
 * hands them to the PDF or TIFF writer inside an atomic output, and its two users: an ink map
 * TIFF read strip by strip, and a map in memory (docs/press.md).
 */
#include "core/row_sink.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <strings.h>
#include "formats/tiff_open.h"
#include "checked.h"
#include "press/sep_color.h"
#include "press/sep_pdf.h"
#include "press/sep_proof.h"
#include "press/sep_tiff.h"
#include "press/separate.h"
#include "press/job_id.h"
#include <time.h>
#include <unistd.h>

/* Pixels one thread converts at a time. Rows of a wide map are split and short rows joined, so
 * that a strip of one row keeps the threads as busy as a strip of many. */
#define SEP_PIECE_PIXELS 4096

/* The resolution below which a print's pixels show on a press (a warning says so): the usual
 * floor for photographs in offset and digital print. */
#define SEP_PRESS_DPI 300

/* The largest page side PDF allows, in default user-space units (1/72 inch): ISO 32000-1,
 * Annex C.2, 14,400 units, 200 inches (5080 mm). Larger pages need UserUnit, which PDF/X-4
 * readers need not honour. */
#define SEP_PDF_MAX_UNITS 14400

/* An ink map TIFF read strip by strip. */
typedef struct sep_source {
    gp_ctx *ctx;
    const char *path;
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
    /* "m": read, not mapped. libtiff maps a file opened read-only whole, and the mapping's
     * pages count in the resident size as the strips are read: a 48 MP map of 106 MB peaked
     * at 115 MiB, where the separation itself holds a few MB (bench/RESULTS.md). */
    s->tif = gp__tiff_open(&s->msg, s->path, "rm");
    if (!s->tif)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, s->path, "cannot open as TIFF: %s",
                        gp__tiff_reason(&s->msg));
    gp__tiff_fields f;
    gp__tiff_get_fields(s->tif, &f);
    if (f.samples == 3)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, s->path,
                        "an ink map without white: 3 samples per pixel, separation needs 4 "
                        "(r, g, b and the white ink)");
    if (f.samples != 4 || (f.bits != 8 && f.bits != 16) || f.format != SAMPLEFORMAT_UINT ||
        f.planar != PLANARCONFIG_CONTIG)
        return gp__fail(ctx, GP_ERR_UNSUPPORTED, s->path,
                        "TIFF with %u samples of %u bits (format %u, planar %u): an ink map has 4 "
                        "contiguous unsigned samples of 8 or 16 bits",
                        f.samples, f.bits, f.format, f.planar);
    /* Four samples are also a CMYK image's: the photometric interpretation tells them apart. */
    const char *model = gp__tiff_not_rgb(&f);
    if (model)
        return gp__fail(ctx, GP_ERR_UNSUPPORTED, s->path,
                        "the TIFF is %s: an ink map is RGB with the white as an extra sample",
                        model);
    gp_status st = gp__ctx_check_image(ctx, s->path, f.width, f.height);
    size_t row_bytes = 0;
    if (st == GP_OK && !gp__size_mul3(f.width, 4, (size_t)f.bits / 8, &row_bytes))
        st = gp__fail(ctx, GP_ERR_LIMIT, s->path, "TIFF: row size overflows");
    if (st == GP_OK && (tmsize_t)row_bytes != TIFFScanlineSize(s->tif))
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, s->path, "TIFF: inconsistent scanline size");
    if (st != GP_OK)
        return st;
    s->width = (int32_t)f.width;
    s->height = (int32_t)f.height;
    s->bits = f.bits;
    s->row = gp__alloc(ctx, row_bytes);
    return s->row ? GP_OK : ctx->last_status;
}

/* Reads rows y .. y + rows - 1 as 8-bit r, g, b, w. */
static gp_status
source_read(sep_source *s, int32_t y, int32_t rows, uint8_t *rgbw)
{
    size_t n = (size_t)s->width * 4;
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
    if (c->proof && !has_suffix(c->proof, ".png"))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, c->proof, "the proof is a PNG: name it with .png");
    /* The DeviceN array and the TIFF's InkNames hold the white beside the four process
     * colorants: a second Cyan is ambiguous, and PDF reserves All (every plate) and None (no
     * plate: the white would never print) (ISO 32000-1, 8.6.6.4 and 8.6.6.5). Refused without
     * regard to case, as a RIP may match names so. */
    static const char *const reserved[] = {"All", "None", "Cyan", "Magenta", "Yellow", "Black"};
    for (size_t i = 0; i < sizeof reserved / sizeof reserved[0]; i++)
        if (strcasecmp(name, reserved[i]) == 0)
            return gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                            i < 2 ? "the white's name '%s' is reserved by PDF (All, None): "
                                    "choose another"
                                  : "the white's name '%s' repeats a process colorant (Cyan, "
                                    "Magenta, Yellow, Black): choose another",
                            name);
    memset(info, 0, sizeof *info);
    info->size = sizeof *info;
    info->format = c->format;
    info->bits = c->bits;
    info->silver = c->silver != 0;
    info->tiff_form = c->tiff_form;
    snprintf(info->white_name, sizeof info->white_name, "%s", name);
    memcpy(info->white_alternate, c->white_alternate, sizeof info->white_alternate);
    if (c->proof) {
        snprintf(info->proof, sizeof info->proof, "%s", c->proof);
        info->proof_intent = gp__sep_proof_intent(c->intent);
        info->proof_metal = GP_SEP_PROOF_METAL;
    }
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
    if (dpi < SEP_PRESS_DPI)
        gp__warn(ctx, out_path,
                 "%d pixels over %.1f mm is %.0f dpi, below the %d dpi a press prints at: the "
                 "pixels will show (at most %.1f mm wide for %d dpi)",
                 (int)w, (double)w / dpi * 25.4, dpi, SEP_PRESS_DPI,
                 (double)w * 25.4 / SEP_PRESS_DPI, SEP_PRESS_DPI);
    double b = c->bleed_mm > 0 ? ceil(c->bleed_mm / 25.4 * dpi - 1e-9) : 0;
    if (c->format != GP_SEPARATE_PDF && b > 0) {
        /* a TIFF has no page: the shop sets its bleed on the press */
        gp__warn(ctx, out_path,
                 "a bleed of %.2f mm is for a PDF: a TIFF has no page, so none is added (ask "
                 "the shop to set it, or write a PDF)",
                 c->bleed_mm);
        b = 0;
    }
    const bool slug = c->slug && c->format == GP_SEPARATE_PDF;
    if (c->slug && !slug)
        gp__warn(ctx, out_path,
                 "a slug is for a PDF: a TIFF has no page outside the trim, so none is added");
    if (b > 1e6 || (double)w + 2 * b > 2e9 || (double)h + 2 * b > 2e9)
        return gp__fail(ctx, GP_ERR_LIMIT, out_path, "bleed of %.0f pixels is too large", b);
    /* The page, bleed included, is checked before anything is written. */
    double page_w = ((double)w + 2 * b) / dpi * 72,
           page_h = ((double)h + 2 * b) / dpi * 72 + (slug ? GP_SEPARATE_SLUG_MM / 25.4 * 72 : 0);
    /* a page of 14,400 units, the limit itself, is allowed (a dpi such as 1.28 is not exact) */
    const double most = SEP_PDF_MAX_UNITS * (1 + 1e-9);
    if (c->format == GP_SEPARATE_PDF && (page_w > most || page_h > most))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                        "a page of %.0f x %.0f units (%.1f x %.1f mm at %g dpi, bleed and slug "
                        "included) "
                        "is past PDF's limit of %d units a side (%.0f mm): raise the dpi, or lower "
                        "the width or the bleed",
                        page_w, page_h, page_w / 72 * 25.4, page_h / 72 * 25.4, dpi,
                        SEP_PDF_MAX_UNITS, SEP_PDF_MAX_UNITS / 72.0 * 25.4);
    /* The plates, bleed included, are an image of the job's size: the context's limits hold
     * for it as for any image it reads. */
    const gp_ctx_config *lim = &ctx->config;
    int64_t pw = (int64_t)w + 2 * (int64_t)b, ph = (int64_t)h + 2 * (int64_t)b;
    if (pw > lim->max_width || ph > lim->max_height ||
        (uint64_t)pw * (uint64_t)ph > lim->max_pixels)
        return gp__fail(ctx, GP_ERR_LIMIT, out_path,
                        "the plates are %lldx%lld pixels with a bleed of %lld, past the limits "
                        "of %d wide, %d high, %llu pixels",
                        (long long)pw, (long long)ph, (long long)b, (int)lim->max_width,
                        (int)lim->max_height, (unsigned long long)lim->max_pixels);
    *bleed_px = (int32_t)b;
    info->width = w;
    info->height = h;
    info->dpi = dpi;
    info->width_mm = (double)w / dpi * 25.4;
    info->height_mm = (double)h / dpi * 25.4;
    info->bleed_mm = b / dpi * 25.4;
    info->slug_mm = slug ? GP_SEPARATE_SLUG_MM : 0;
    return GP_OK;
}

/* The registered name of `name` if it is a characterization in the ICC's registry of printing
 * conditions (color.org, "Characterization data": the reference names an output intent's
 * OutputConditionIdentifier takes with RegistryName http://www.color.org), matched without
 * regard to case; NULL otherwise. The list holds the common offset, newsprint and gravure
 * conditions; a name missing from it is written without RegistryName, the safe side. */
static const char *
registered_condition(const char *name)
{
    static const char *const names[] = {
        "FOGRA27",       "FOGRA28",       "FOGRA29",          "FOGRA30",
        "FOGRA39",       "FOGRA40",       "FOGRA45",          "FOGRA47",
        "FOGRA51",       "FOGRA52",       "FOGRA53",          "GRACoL2006_Coated1",
        "GRACoL2013",    "GRACoL2013UNC", "SWOP2006_Coated3", "SWOP2006_Coated5",
        "SWOP2013C3",    "SWOP2013C5",    "CGATS TR 001",     "CGATS TR 003",
        "CGATS TR 005",  "CGATS TR 006",  "CGATS21_CRPC1",    "CGATS21_CRPC2",
        "CGATS21_CRPC3", "CGATS21_CRPC4", "CGATS21_CRPC5",    "CGATS21_CRPC6",
        "CGATS21_CRPC7", "JC200103",      "JCN2002",          "JCW2003",
        "IFRA26",        "IFRA30",        "SNAP2007"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcasecmp(name, names[i]) == 0)
            return names[i];
    return NULL;
}

/* What a separation tracks between its rows: the resolved configuration and the info it fills,
 * the transform, the output (its path, which the job and the messages name, the rows given so
 * far and the first failure of a write, kept), the format's writer and the counts of the
 * coverage limit. */
struct gp_separation_writer {
    gp_ctx *ctx;
    gp__row_sink sink;
    gp_separate_config cfg;
    gp_separation_info info;
    gp__sep_job job;
    gp__sep_color *color;
    gp__sep_pdf *pdf;
    gp__sep_tiff *tif;
    gp__sep_proof *proof; /* NULL without one */
    uint8_t *out;         /* converted samples of up to strip_rows rows */
    int32_t strip_rows;   /* rows converted at once */
    int32_t rows_done;    /* rows converted and written so far */
    uint8_t *pending;     /* rows given in short strips, kept until strip_rows are there */
    int32_t pending_rows;
    uint64_t limited;     /* pixels the coverage limit changed */
    double most_coverage; /* percent */
};

/* Frees the writer; an output not yet committed is removed. Safe on a writer in any state. */
static void
writer_free(gp_separation_writer *w)
{
    gp_ctx *ctx = w->ctx;
    /* The format's writer closes its handles on the temporary file before it is removed. */
    gp__sep_pdf_destroy(w->pdf);
    gp__sep_tiff_destroy(w->tif);
    gp__row_sink_close(&w->sink, 0, GP_OK);
    gp__sep_proof_close(w->proof);
    gp__sep_color_close(w->color);
    gp__free(ctx, w->out);
    gp__free(ctx, w->pending);
    gp__free(ctx, w);
}

/* Checks the configuration and makes the writer; nothing is opened yet, so that
 * gp_separate_file reports a bad configuration before a bad input, as it always has. */
static gp_status
writer_create(gp_ctx *ctx, const char *out_path, const gp_separate_config *config,
              gp_separation_writer **out)
{
    *out = NULL;
    gp_separate_config c;
    gp_separation_info info;
    gp_status st = resolve_config(ctx, out_path, config, &c, &info);
    if (st != GP_OK)
        return st;
    gp_separation_writer *w = gp__calloc_array(ctx, 1, sizeof *w);
    if (!w)
        return ctx->last_status;
    w->ctx = ctx;
    w->cfg = c;
    w->info = info;
    st = gp__row_sink_init(ctx, out_path, &w->sink);
    if (st != GP_OK) {
        writer_free(w);
        return st;
    }
    *out = w;
    return GP_OK;
}

/* Opens the transform and the output for a map of width x height and writes the file's head
 * (the PDF's objects before the image, the TIFF's tags). */
static gp_status
writer_start(gp_separation_writer *w, int32_t width, int32_t height)
{
    gp_ctx *ctx = w->ctx;
    gp_separation_info *info = &w->info;
    gp__sep_job *job = &w->job;
    const char *path = w->sink.path;
    gp_status st = set_geometry(ctx, path, &w->cfg, width, height, info, &job->bleed_px);
    if (st == GP_OK)
        st = gp__sep_color_open(ctx, &w->cfg, info, &w->color);
    if (st != GP_OK)
        return st;
    const gp_separate_config *c = &w->cfg;
    const char *cond = c->condition
                           ? c->condition
                           : (info->press_description[0] ? info->press_description : "Custom");
    const char *registered = registered_condition(cond);
    snprintf(info->condition, sizeof info->condition, "%s", registered ? registered : cond);
    info->condition_registered = registered != NULL;
    gp__sep_unique_id(path, job->doc_id);
    gp__sep_uuid(job->doc_id, info->document_id);
    if (info->format != GP_SEPARATE_PDF)
        info->document_id[0] = '\0';
    if (info->press_is_default)
        gp__note(ctx, info->press_profile,
                 "press profile: Ghostscript's default CMYK, a stand-in; ask the shop for "
                 "its press's profile (--press-profile)");
    /* libtiff writes by path */
    st = gp__row_sink_begin(&w->sink, height, info->format == GP_SEPARATE_TIFF);
    if (st != GP_OK)
        return st;
    job->ctx = ctx;
    job->path = path;
    job->tmp_path = w->sink.atomic.tmp_path;
    job->fp = w->sink.atomic.fp;
    job->cfg = &w->cfg;
    job->info = info;
    job->icc = gp__sep_color_press_icc(w->color, &job->icc_size);
    job->width = width;
    job->height = height;
    w->strip_rows = height < GP_SEP_STRIP_ROWS ? height : GP_SEP_STRIP_ROWS;
    w->out =
        gp__alloc_array(ctx, (size_t)width * (size_t)w->strip_rows, 5 * (size_t)info->bits / 8);
    if (!w->out)
        return ctx->last_status;
    st = info->format == GP_SEPARATE_PDF ? gp__sep_pdf_begin(job, &w->pdf)
                                         : gp__sep_tiff_begin(job, &w->tif);
    if (st == GP_OK && c->proof)
        st = gp__sep_proof_begin(ctx, c->proof, job->icc, job->icc_size, c->intent, info->bits,
                                 width, height, w->strip_rows, &w->proof);
    /* The configuration's strings were the caller's for the call that opened the writer: the
     * head is written, and what the rest needs of them is copied into `info`. */
    w->cfg.ink_profile = w->cfg.press_profile = w->cfg.condition = NULL;
    w->cfg.white_name = w->cfg.title = w->cfg.proof = NULL;
    return st;
}

/* Converts `rows` rows (at most strip_rows), hands them to the format's writer and reports
 * progress. */
static gp_status
write_strip(gp_separation_writer *w, int32_t rows, const uint8_t *rgbw)
{
    const size_t n = (size_t)rows * (size_t)w->job.width;
    const size_t pieces = (n + SEP_PIECE_PIXELS - 1) / SEP_PIECE_PIXELS;
    const size_t px_bytes = 5 * (size_t)w->info.bits / 8;
    const gp__sep_color *color = w->color;
    const gp__sep_proof *proof = w->proof;
    uint8_t *out = w->out;
    uint64_t limited = 0;
    double most = 0;
    /* Each pixel is converted and limited on its own, so any split gives the same samples. */
#pragma omp parallel for schedule(static) num_threads(gp__threads(w->ctx))                        \
    reduction(+ : limited) reduction(max : most)
    for (size_t p = 0; p < pieces; p++) {
        size_t first = p * SEP_PIECE_PIXELS;
        size_t count = n - first < SEP_PIECE_PIXELS ? n - first : SEP_PIECE_PIXELS;
        gp__sep_color_convert(color, rgbw + first * 4, count, out + first * px_bytes, &limited,
                              &most);
        if (proof)
            gp__sep_proof_convert(proof, out + first * px_bytes, rgbw + first * 4, count, first);
    }
    w->limited += limited;
    w->most_coverage = most > w->most_coverage ? most : w->most_coverage;
    gp_status st =
        w->pdf ? gp__sep_pdf_rows(w->pdf, out, rows) : gp__sep_tiff_rows(w->tif, out, rows);
    if (st == GP_OK && w->proof)
        st = gp__sep_proof_rows(w->proof, rows);
    w->rows_done += rows;
    if (st == GP_OK)
        st = gp__progress(w->ctx, "separate", (uint64_t)w->rows_done, (uint64_t)w->job.height);
    return st;
}

/* Takes the next rows: whole strips (and the map's last rows) are converted straight from the
 * caller's buffer; shorter strips are gathered first, so that one row at a time keeps the
 * threads as busy as 64 (one parallel region a row costs more than it converts). */
static gp_status
take_rows(gp_separation_writer *w, int32_t rows, const uint8_t *inks)
{
    const size_t row_bytes = (size_t)w->job.width * 4;
    int32_t taken = w->sink.rows_done; /* the caller counts them once all are taken */
    gp_status st = GP_OK;
    while (st == GP_OK && rows > 0) {
        int32_t n;
        if (w->pending_rows == 0 && (rows >= w->strip_rows || taken + rows == w->job.height)) {
            n = rows < w->strip_rows ? rows : w->strip_rows;
            taken += n;
            st = write_strip(w, n, inks);
        } else {
            if (!w->pending) {
                w->pending = gp__alloc_array(w->ctx, row_bytes, (size_t)w->strip_rows);
                if (!w->pending)
                    return w->ctx->last_status;
            }
            n = w->strip_rows - w->pending_rows;
            n = rows < n ? rows : n;
            memcpy(w->pending + (size_t)w->pending_rows * row_bytes, inks, (size_t)n * row_bytes);
            w->pending_rows += n;
            taken += n;
            if (w->pending_rows == w->strip_rows || taken == w->job.height) {
                st = write_strip(w, w->pending_rows, w->pending);
                w->pending_rows = 0;
            }
        }
        inks += (size_t)n * row_bytes;
        rows -= n;
    }
    return st;
}

/* A separation info whose size is not one of a gp_separation_info. */
static gp_status
bad_info(gp_ctx *ctx, const char *path, const char *call)
{
    return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                    "%s: bad arguments (initialize the info with GP_SEPARATION_INFO_INIT)", call);
}

gp_status
gp_separate_file(gp_ctx *ctx, const char *inks_path, const char *out_path,
                 const gp_separate_config *config, gp_separation_info *info)
{
    if (!ctx || !inks_path || !out_path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, out_path, "gp_separate_file: bad arguments")
                   : GP_ERR_INVALID_ARG;
    if (info && !gp__output_size_ok(info->size, sizeof *info))
        return bad_info(ctx, out_path, "gp_separate_file");
    gp_separation_writer *w = NULL;
    sep_source src;
    memset(&src, 0, sizeof src);
    src.ctx = ctx;
    src.path = inks_path;
    uint8_t *rgbw = NULL;
    gp_status st = writer_create(ctx, out_path, config, &w);
    if (st == GP_OK)
        st = source_open_file(&src);
    if (st == GP_OK)
        st = writer_start(w, src.width, src.height);
    if (st == GP_OK) {
        rgbw = gp__alloc_array(ctx, (size_t)src.width * (size_t)w->strip_rows, 4);
        st = rgbw ? GP_OK : ctx->last_status;
    }
    for (int32_t y = 0; st == GP_OK && y < src.height; y += w->strip_rows) {
        int32_t rows = src.height - y < w->strip_rows ? src.height - y : w->strip_rows;
        st = source_read(&src, y, rows, rgbw);
        if (st == GP_OK)
            st = gp_separation_writer_write(w, rows, rgbw);
    }
    gp__free(ctx, rgbw);
    source_close(&src);
    gp_status closed = gp_separation_writer_close(w, st == GP_OK, info);
    return st != GP_OK ? st : closed;
}

gp_status
gp_separate_inkmap(gp_ctx *ctx, const gp_inkmap *inkmap, const char *out_path,
                   const gp_separate_config *config, gp_separation_info *info)
{
    if (!ctx || !inkmap || !out_path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                              "gp_separate_inkmap: bad arguments")
                   : GP_ERR_INVALID_ARG;
    if (info && !gp__output_size_ok(info->size, sizeof *info))
        return bad_info(ctx, out_path, "gp_separate_inkmap");
    gp_separation_writer *w = NULL;
    int32_t height = gp_inkmap_height(inkmap);
    gp_status st = writer_create(ctx, out_path, config, &w);
    if (st == GP_OK)
        st = writer_start(w, gp_inkmap_width(inkmap), height);
    if (st == GP_OK)
        st = gp_separation_writer_write(w, height, gp_inkmap_data_const(inkmap));
    gp_status closed = gp_separation_writer_close(w, st == GP_OK, info);
    return st != GP_OK ? st : closed;
}

gp_status
gp_separation_writer_open(gp_ctx *ctx, const char *out_path, int32_t width, int32_t height,
                          const gp_separate_config *config, gp_separation_writer **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !out_path || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                              "gp_separation_writer_open: bad arguments")
                   : GP_ERR_INVALID_ARG;
    if (width <= 0 || height <= 0)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, out_path,
                        "an ink map of %dx%d pixels: both sides must be at least 1", (int)width,
                        (int)height);
    gp_status st = gp__ctx_check_image(ctx, out_path, width, height);
    gp_separation_writer *w = NULL;
    if (st == GP_OK)
        st = writer_create(ctx, out_path, config, &w);
    if (st == GP_OK)
        st = writer_start(w, width, height);
    if (st != GP_OK) {
        if (w)
            writer_free(w);
        return st;
    }
    *out = w;
    return GP_OK;
}

gp_status
gp_separation_writer_write(gp_separation_writer *w, int32_t rows, const uint8_t *inks)
{
    if (!w)
        return GP_ERR_INVALID_ARG;
    /* Unlike the image writer's, a bad call ends the writing too, and nothing more is said. */
    gp__row_sink *s = &w->sink;
    if (s->failed != GP_OK)
        return s->failed;
    const int32_t h = s->height;
    if (rows < 0 || (rows > 0 && !inks) || rows > h - s->rows_done)
        return s->failed = gp__fail(w->ctx, GP_ERR_INVALID_ARG, s->path,
                                    "%d rows of ink map given after %d of %d: %s", (int)rows,
                                    (int)s->rows_done, (int)h,
                                    rows < 0 || !inks ? "bad arguments" : "more rows than it has");
    return gp__row_sink_count(s, rows, take_rows(w, rows, inks));
}

gp_status
gp_separation_writer_close(gp_separation_writer *w, int commit, gp_separation_info *info)
{
    if (!w)
        return GP_OK;
    gp_ctx *ctx = w->ctx;
    gp_status st = GP_OK;
    if (commit && info && !gp__output_size_ok(info->size, sizeof *info)) {
        st = bad_info(ctx, w->sink.path, "gp_separation_writer_close");
        commit = 0;
    }
    if (commit) {
        st = w->sink.failed;
        if (st == GP_OK && w->sink.rows_done != w->job.height)
            st = gp__fail(ctx, GP_ERR_INVALID_ARG, w->sink.path,
                          "finished after %d of the ink map's %d rows", (int)w->sink.rows_done,
                          (int)w->job.height);
        if (st == GP_OK)
            st = w->pdf ? gp__sep_pdf_finish(w->pdf) : gp__sep_tiff_finish(w->tif);
        gp__sep_pdf_destroy(w->pdf);
        gp__sep_tiff_destroy(w->tif);
        w->pdf = NULL;
        w->tif = NULL;
        /* The proof is finished before the job is committed and committed after it, so a
         * proof is never left without its job; a context that holds outputs (the command
         * does) commits both together. */
        if (st == GP_OK && w->proof)
            st = gp__sep_proof_finish(w->proof);
        st = gp__row_sink_close(&w->sink, commit, st);
        if (st == GP_OK && w->proof)
            st = gp__sep_proof_commit(w->proof);
    }
    if (st == GP_OK && commit && info) {
        gp_separation_info full = w->info;
        full.size = sizeof full;
        full.pixels = (uint64_t)w->job.width * (uint64_t)w->job.height;
        full.pixels_limited = w->limited;
        full.max_coverage_percent = w->most_coverage;
        gp__output_copy(info, &full);
    }
    writer_free(w);
    return st;
}
