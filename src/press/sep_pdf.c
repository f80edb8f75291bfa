/* SPDX-License-Identifier: MIT */
/*
 * The separation as a PDF/X-4 (ISO 15930-7:2010): one page at the print's physical size
 * (MediaBox = BleedBox, TrimBox inside it by the bleed; with a slug, sep_slug.c, the MediaBox
 * also holds a strip below the BleedBox), one image XObject in
 *   [/DeviceN [/Cyan /Magenta /Yellow /Black /White] /DeviceCMYK tint << /Subtype /NChannel >>]
 * (PDF 1.6, sections 4.5.5 and 4.5.5's NChannel attributes), an OutputIntent /GTS_PDFX with the
 * press profile embedded byte for byte, and the Info dictionary and XMP metadata PDF/X-4 asks
 * for (GTS_PDFXVersion, Trapped, document and instance ids).
 */
#include "checked.h"
#include "press/pdf_writer.h"
#include "press/sep_flate.h"
#include "press/sep_pdf.h"
#include "press/sep_slug.h"
#include "press/separate.h"
#include "press/job_id.h"

#include <string.h>
#include <time.h>

/* The objects of the file, in the order they are numbered. */
enum {
    OBJ_CATALOG = 1,
    OBJ_PAGES,
    OBJ_PAGE,
    OBJ_CONTENTS,
    OBJ_IMAGE,
    OBJ_IMAGE_LENGTH,
    OBJ_COLORSPACE,
    OBJ_TINT,
    OBJ_SPOT_SEPARATION,
    OBJ_SPOT_TINT,
    OBJ_OUTPUT_INTENT,
    OBJ_PROFILE,
    OBJ_METADATA,
    OBJ_INFO,
    OBJ_EXTGSTATE,
    OBJ_COUNT = OBJ_EXTGSTATE
};

/* What a PDF job tracks while its image streams out. */
struct gp__sep_pdf {
    const gp__sep_job *job;
    gp__pdf *pdf;
    int bytes;        /* per sample: 1 or 2 */
    int32_t padded_w; /* width + 2 * bleed */
    size_t row_bytes;
    uint8_t *row; /* one padded row, big-endian; after the last row, still that row */
    int32_t rows_done;
    gp__sep_flate *flate; /* the image's stream, compressed on the threads */
};

static double
pt(int32_t px, double dpi)
{
    return (double)px / dpi * 72.0;
}

static void
write_xml_text(gp__pdf *pdf, const char *s)
{
    for (; *s; s++) {
        if (*s == '&')
            gp__pdf_printf(pdf, "&amp;");
        else if (*s == '<')
            gp__pdf_printf(pdf, "&lt;");
        else if (*s == '>')
            gp__pdf_printf(pdf, "&gt;");
        else
            gp__pdf_printf(pdf, "%c", *s);
    }
}

/* Ends the object's stream, whose length is only known now, and writes that length as the
 * indirect object `len_obj` its dictionary refers to. */
static gp_status
end_stream_with_length(gp__pdf *pdf, int len_obj)
{
    uint64_t len = 0;
    gp_status st = gp__pdf_stream_end(pdf, &len);
    if (st != GP_OK)
        return st;
    gp__pdf_obj_end(pdf);
    gp__pdf_obj_begin(pdf, len_obj);
    gp__pdf_printf(pdf, "%llu", (unsigned long long)len);
    gp__pdf_obj_end(pdf);
    return GP_OK;
}

/* The XMP packet PDF/X-4 requires (ISO 15930-7, 6.7.2): kept uncompressed, as the standard
 * asks of a document's metadata stream. Written as one stream of short pieces. */
static gp_status
write_metadata(gp__pdf *pdf, const char *title, const char *date, const char *doc_id,
               const char *instance_id)
{
    /* The stream's length is only known once written: it goes in an indirect object after. */
    int len_obj = gp__pdf_reserve(pdf);
    gp__pdf_obj_begin(pdf, OBJ_METADATA);
    gp__pdf_printf(pdf, "<< /Type /Metadata /Subtype /XML /Length %d 0 R >>", len_obj);
    gp_status st = gp__pdf_stream_begin(pdf, 0);
    if (st != GP_OK)
        return st;
    gp__pdf_printf(pdf, "<?xpacket begin=\"\xef\xbb\xbf\" id=\"W5M0MpCehiHzreSzNTczkc9d\"?>\n"
                        "<x:xmpmeta xmlns:x=\"adobe:ns:meta/\">\n"
                        "<rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\">\n");
    gp__pdf_printf(pdf, "<rdf:Description rdf:about=\"\"\n"
                        " xmlns:dc=\"http://purl.org/dc/elements/1.1/\"\n"
                        " xmlns:xmp=\"http://ns.adobe.com/xap/1.0/\"\n"
                        " xmlns:pdf=\"http://ns.adobe.com/pdf/1.3/\"\n"
                        " xmlns:xmpMM=\"http://ns.adobe.com/xap/1.0/mm/\"\n"
                        " xmlns:pdfxid=\"http://www.npes.org/pdfx/ns/id/\">\n");
    gp__pdf_printf(pdf, "<dc:format>application/pdf</dc:format>\n"
                        "<dc:title><rdf:Alt><rdf:li xml:lang=\"x-default\">");
    write_xml_text(pdf, title);
    gp__pdf_printf(pdf, "</rdf:li></rdf:Alt></dc:title>\n");
    gp__pdf_printf(pdf,
                   "<xmp:CreateDate>%s</xmp:CreateDate>\n<xmp:ModifyDate>%s</xmp:ModifyDate>\n"
                   "<xmp:MetadataDate>%s</xmp:MetadataDate>\n",
                   date, date, date);
    gp__pdf_printf(pdf,
                   "<xmp:CreatorTool>glossprint " GP_VERSION_STRING "</xmp:CreatorTool>\n"
                   "<pdf:Producer>glossprint " GP_VERSION_STRING "</pdf:Producer>\n"
                   "<pdf:Trapped>False</pdf:Trapped>\n"
                   "<xmpMM:DocumentID>%s</xmpMM:DocumentID>\n"
                   "<xmpMM:InstanceID>%s</xmpMM:InstanceID>\n",
                   doc_id, instance_id);
    gp__pdf_printf(pdf, "<xmpMM:VersionID>1</xmpMM:VersionID>\n"
                        "<xmpMM:RenditionClass>default</xmpMM:RenditionClass>\n"
                        "<pdfxid:GTS_PDFXVersion>PDF/X-4</pdfxid:GTS_PDFXVersion>\n"
                        "</rdf:Description>\n</rdf:RDF>\n</x:xmpmeta>\n"
                        "<?xpacket end=\"w\"?>");
    return end_stream_with_length(pdf, len_obj);
}

/* The ICC profile as the output intent's DestOutputProfile, Flate-compressed: decoded, it is
 * the profile file byte for byte. */
static gp_status
write_profile(gp__pdf *pdf, const gp__sep_job *job)
{
    int len_obj = gp__pdf_reserve(pdf);
    gp__pdf_obj_begin(pdf, OBJ_PROFILE);
    gp__pdf_printf(pdf, "<< /N 4 /Alternate /DeviceCMYK /Filter /FlateDecode /Length %d 0 R >>",
                   len_obj);
    gp_status st = gp__pdf_stream_begin(pdf, 1);
    if (st == GP_OK)
        st = gp__pdf_stream_write(pdf, job->icc, job->icc_size);
    return st == GP_OK ? end_stream_with_length(pdf, len_obj) : st;
}

/* The DeviceN space and its functions. A RIP that knows the spot name prints it on its own
 * plate; one that does not prints the tint transform's CMYK: process colorants as they are,
 * plus the spot's alternate times its tint, clipped at 1. */
static void
write_colorspace(gp__pdf *pdf, const gp_separation_info *info)
{
    const double *a = info->white_alternate;
    gp__pdf_obj_begin(pdf, OBJ_COLORSPACE);
    gp__pdf_printf(pdf, "[/DeviceN [/Cyan /Magenta /Yellow /Black ");
    gp__pdf_name(pdf, info->white_name);
    gp__pdf_printf(pdf,
                   "] /DeviceCMYK %d 0 R\n<< /Subtype /NChannel /Process << /ColorSpace "
                   "/DeviceCMYK /Components [/Cyan /Magenta /Yellow /Black] >>\n"
                   "/Colorants << ",
                   OBJ_TINT);
    gp__pdf_name(pdf, info->white_name);
    gp__pdf_printf(pdf, " %d 0 R >>\n", OBJ_SPOT_SEPARATION);
    /* MixingHints (PDF 1.6, 4.5.5, "DeviceN Mixing Hints"): the spot is laid down first, under
     * the process inks (PrintingOrder lists every colorant, in press order), and it is opaque
     * (solidity 1: it hides what is under it) where the process inks are transparent (0), so
     * a viewer that blends by the hints instead of the tint transform shows the CMYK over an
     * opaque base. */
    gp__pdf_printf(pdf, "/MixingHints << /PrintingOrder [");
    gp__pdf_name(pdf, info->white_name);
    gp__pdf_printf(pdf, " /Cyan /Magenta /Yellow /Black]\n/Solidities << ");
    gp__pdf_name(pdf, info->white_name);
    gp__pdf_printf(pdf, " 1 /Cyan 0 /Magenta 0 /Yellow 0 /Black 0 /Default 0 >> >> >>]");
    gp__pdf_obj_end(pdf);

    /* Type 4 (PostScript calculator, section 3.9.4; it has no min): in c m y k s, out
     * c + a0 s, ..., k + a3 s, each clipped at 1. */
    char code[512];
    snprintf(code, sizeof code,
             "{ 4 index 1 index %.4f mul add dup 1 gt { pop 1 } if "
             "4 index 2 index %.4f mul add dup 1 gt { pop 1 } if "
             "4 index 3 index %.4f mul add dup 1 gt { pop 1 } if "
             "4 index 4 index %.4f mul add dup 1 gt { pop 1 } if "
             "9 4 roll pop pop pop pop pop }",
             a[0], a[1], a[2], a[3]);
    char dict[128];
    snprintf(dict, sizeof dict,
             "/FunctionType 4 /Domain [0 1 0 1 0 1 0 1 0 1] /Range [0 1 0 1 0 1 0 1]");
    (void)gp__pdf_small_stream(pdf, OBJ_TINT, dict, code, strlen(code));

    gp__pdf_obj_begin(pdf, OBJ_SPOT_SEPARATION);
    gp__pdf_printf(pdf, "[/Separation ");
    gp__pdf_name(pdf, info->white_name);
    gp__pdf_printf(pdf, " /DeviceCMYK %d 0 R]", OBJ_SPOT_TINT);
    gp__pdf_obj_end(pdf);
    gp__pdf_obj_begin(pdf, OBJ_SPOT_TINT);
    gp__pdf_printf(pdf,
                   "<< /FunctionType 2 /Domain [0 1] /C0 [0 0 0 0] /C1 [%.4f %.4f %.4f %.4f] "
                   "/N 1 >>",
                   a[0], a[1], a[2], a[3]);
    gp__pdf_obj_end(pdf);
}

/* The page: with a slug (`font` its font's object, else 0) the MediaBox has the slug's strip
 * below the BleedBox, and the image and boxes stand on it. */
static gp_status
write_page(gp__pdf *pdf, const gp__sep_job *job, const gp_separation_info *info, int font,
           const char *title, const char *date)
{
    double dpi = info->dpi;
    int32_t b = job->bleed_px;
    double mw = pt(job->width + 2 * b, dpi), mh = pt(job->height + 2 * b, dpi), bp = pt(b, dpi);
    double tw = pt(job->width, dpi), th = pt(job->height, dpi);
    double sl = font ? info->slug_mm / 25.4 * 72 : 0;
    gp__pdf_obj_begin(pdf, OBJ_CATALOG);
    gp__pdf_printf(pdf,
                   "<< /Type /Catalog /Pages %d 0 R /Metadata %d 0 R /OutputIntents [%d 0 R] >>",
                   OBJ_PAGES, OBJ_METADATA, OBJ_OUTPUT_INTENT);
    gp__pdf_obj_end(pdf);
    gp__pdf_obj_begin(pdf, OBJ_PAGES);
    gp__pdf_printf(pdf, "<< /Type /Pages /Kids [%d 0 R] /Count 1 >>", OBJ_PAGE);
    gp__pdf_obj_end(pdf);
    gp__pdf_obj_begin(pdf, OBJ_PAGE);
    gp__pdf_printf(pdf,
                   "<< /Type /Page /Parent %d 0 R\n/MediaBox [0 0 %.4f %.4f] /BleedBox [0 %.4f "
                   "%.4f %.4f]\n/TrimBox [%.4f %.4f %.4f %.4f]\n",
                   OBJ_PAGES, mw, mh + sl, sl, mw, mh + sl, bp, bp + sl, bp + tw, bp + th + sl);
    gp__pdf_printf(pdf, "/Resources << /XObject << /Im0 %d 0 R >> /ExtGState << /GS0 %d 0 R >> ",
                   OBJ_IMAGE, OBJ_EXTGSTATE);
    if (font)
        gp__pdf_printf(pdf, "/Font << /F0 %d 0 R >> ", font);
    gp__pdf_printf(pdf, ">> /Contents %d 0 R >>", OBJ_CONTENTS);
    gp__pdf_obj_end(pdf);
    /* Overprint on, for stroking and filling, in the nonzero mode (PDF 1.6, 4.5.6
     * "Overprint Control"): the image paints its five colorants and leaves any other plate
     * alone, and where the job is placed on a sheet over other work a zero CMYK does not knock
     * out what is beneath. The white and the CMYK of one pixel are one object's components, so
     * nothing of the job knocks out its own white. */
    gp__pdf_obj_begin(pdf, OBJ_EXTGSTATE);
    gp__pdf_printf(pdf, "<< /Type /ExtGState /OP true /op true /OPM 1 >>");
    gp__pdf_obj_end(pdf);
    char content[4096];
    size_t n = (size_t)snprintf(content, sizeof content,
                                "q /GS0 gs %.4f 0 0 %.4f 0 %.4f cm /Im0 Do Q\n", mw, mh, sl);
    if (font) {
        size_t more = gp__sep_slug_text(info, title, date, mw, content + n, sizeof content - n);
        if (!more)
            return gp__fail(job->ctx, GP_ERR_LIMIT, job->path, "PDF: the slug's text is too long");
        n += more;
    }
    gp_status st = gp__pdf_small_stream(pdf, OBJ_CONTENTS, "", content, n);
    return st == GP_OK && font ? gp__sep_slug_font(pdf, font) : st;
}

static gp_status
write_header_objects(gp__sep_pdf *w)
{
    const gp__sep_job *job = w->job;
    gp__pdf *pdf = w->pdf;
    gp_separation_info *info = job->info;
    const char *slash = strrchr(job->path, '/');
    const char *title = job->cfg->title ? job->cfg->title : (slash ? slash + 1 : job->path);
    for (int i = 1; i <= OBJ_COUNT; i++)
        (void)gp__pdf_reserve(pdf);
    /* Dates in UTC, as XMP (ISO 8601), as PDF dates (section 3.8.3) and in the slug. */
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    char xmp_date[32], pdf_date[32], slug_date[32];
    strftime(xmp_date, sizeof xmp_date, "%Y-%m-%dT%H:%M:%SZ", &tm);
    strftime(pdf_date, sizeof pdf_date, "D:%Y%m%d%H%M%SZ", &tm);
    strftime(slug_date, sizeof slug_date, "%Y-%m-%d %H:%M:%S UTC", &tm);
    int font = info->slug_mm > 0 ? gp__pdf_reserve(pdf) : 0;
    gp_status st = write_page(pdf, job, info, font, title, slug_date);
    write_colorspace(pdf, info);
    gp__pdf_obj_begin(pdf, OBJ_OUTPUT_INTENT);
    gp__pdf_printf(pdf, "<< /Type /OutputIntent /S /GTS_PDFX /OutputConditionIdentifier ");
    gp__pdf_string(pdf, info->condition);
    gp__pdf_printf(pdf, " /OutputCondition ");
    gp__pdf_text(pdf, info->condition);
    gp__pdf_printf(pdf, " /Info ");
    gp__pdf_text(pdf, info->press_description[0] ? info->press_description : info->condition);
    /* RegistryName only for a characterization the ICC's registry lists: a name such as the
     * profile's description is not in it, and a preflight would look it up there. */
    if (info->condition_registered)
        gp__pdf_printf(pdf, " /RegistryName (http://www.color.org)");
    gp__pdf_printf(pdf, " /DestOutputProfile %d 0 R >>", OBJ_PROFILE);
    gp__pdf_obj_end(pdf);
    if (st == GP_OK)
        st = write_profile(pdf, job);
    uint8_t instance[16];
    char instance_id[46];
    gp__sep_unique_id(info->document_id, instance);
    gp__sep_uuid(instance, instance_id);
    if (st == GP_OK)
        st = write_metadata(pdf, title, xmp_date, info->document_id, instance_id);
    gp__pdf_obj_begin(pdf, OBJ_INFO);
    gp__pdf_printf(pdf, "<< /Title ");
    gp__pdf_text(pdf, title);
    gp__pdf_printf(pdf,
                   " /Creator (glossprint " GP_VERSION_STRING
                   ") /Producer (glossprint " GP_VERSION_STRING
                   ")\n/CreationDate (%s) /ModDate (%s) /Trapped /False "
                   "/GTS_PDFXVersion (PDF/X-4) >>",
                   pdf_date, pdf_date);
    gp__pdf_obj_end(pdf);
    return st;
}

gp_status
gp__sep_pdf_begin(const gp__sep_job *job, gp__sep_pdf **out)
{
    gp_ctx *ctx = job->ctx;
    *out = NULL;
    gp__sep_pdf *w = gp__calloc_array(ctx, 1, sizeof *w);
    if (!w)
        return ctx->last_status;
    w->job = job;
    w->bytes = job->info->bits / 8;
    w->padded_w = job->width + 2 * job->bleed_px;
    gp_status st = gp__size_mul3((size_t)w->padded_w, 5, (size_t)w->bytes, &w->row_bytes)
                       ? GP_OK
                       : gp__fail(ctx, GP_ERR_LIMIT, job->path, "PDF: row size overflows");
    if (st == GP_OK) {
        w->row = gp__alloc(ctx, w->row_bytes);
        st = w->row ? GP_OK : ctx->last_status;
    }
    if (st == GP_OK)
        st = gp__sep_flate_create(ctx, w->row_bytes, &w->flate);
    if (st == GP_OK)
        st = gp__pdf_create(ctx, job->path, job->fp, &w->pdf);
    if (st == GP_OK)
        st = write_header_objects(w);
    if (st == GP_OK) {
        gp__pdf_obj_begin(w->pdf, OBJ_IMAGE);
        gp__pdf_printf(w->pdf,
                       "<< /Type /XObject /Subtype /Image /Width %d /Height %d /ColorSpace %d 0 "
                       "R\n/BitsPerComponent %d /Interpolate false /Filter /FlateDecode /Length "
                       "%d 0 R >>",
                       (int)w->padded_w, (int)(job->height + 2 * job->bleed_px), OBJ_COLORSPACE,
                       job->info->bits, OBJ_IMAGE_LENGTH);
        /* the stream's bytes are the Flate encoder's own (sep_flate.c) */
        st = gp__pdf_stream_begin(w->pdf, 0);
    }
    if (st == GP_OK)
        st = gp__sep_flate_begin(w->flate, w->pdf);
    if (st != GP_OK) {
        gp__sep_pdf_destroy(w);
        return st;
    }
    *out = w;
    return GP_OK;
}

/* Fills the padded row from one image row: the edge pixels repeated into the bleed, 16-bit
 * samples big-endian (section 4.8.2). */
static void
pad_row(gp__sep_pdf *w, const uint8_t *src)
{
    int32_t b = w->job->bleed_px, width = w->job->width;
    size_t px = 5 * (size_t)w->bytes;
    for (int32_t x = 0; x < w->padded_w; x++) {
        int32_t sx = x < b ? 0 : (x - b >= width ? width - 1 : x - b);
        const uint8_t *s = src + (size_t)sx * px;
        uint8_t *d = w->row + (size_t)x * px;
        if (w->bytes == 1) {
            memcpy(d, s, 5);
        } else {
            const uint16_t *s16 = (const uint16_t *)(const void *)s;
            for (int k = 0; k < 5; k++) {
                d[2 * k] = (uint8_t)(s16[k] >> 8);
                d[2 * k + 1] = (uint8_t)(s16[k] & 0xff);
            }
        }
    }
}

gp_status
gp__sep_pdf_rows(gp__sep_pdf *w, const void *samples, int32_t rows)
{
    const uint8_t *src = samples;
    size_t in_row = (size_t)w->job->width * 5 * (size_t)w->bytes;
    for (int32_t r = 0; r < rows; r++, w->rows_done++) {
        pad_row(w, src + (size_t)r * in_row);
        int copies = w->rows_done == 0 ? 1 + (int)w->job->bleed_px : 1;
        for (int c = 0; c < copies; c++) {
            gp_status st = gp__sep_flate_row(w->flate, w->pdf, w->row);
            if (st != GP_OK)
                return st;
        }
    }
    return GP_OK;
}

gp_status
gp__sep_pdf_finish(gp__sep_pdf *w)
{
    gp_status st = GP_OK;
    for (int32_t c = 0; st == GP_OK && c < w->job->bleed_px; c++)
        st = gp__sep_flate_row(w->flate, w->pdf, w->row);
    if (st == GP_OK)
        st = gp__sep_flate_finish(w->flate, w->pdf);
    if (st == GP_OK)
        st = end_stream_with_length(w->pdf, OBJ_IMAGE_LENGTH);
    if (st != GP_OK)
        return st;
    /* The trailer's first ID is the document's: the bytes of xmpMM:DocumentID. */
    return gp__pdf_finish(w->pdf, OBJ_CATALOG, OBJ_INFO, w->job->doc_id);
}

void
gp__sep_pdf_destroy(gp__sep_pdf *w)
{
    if (!w)
        return;
    gp__pdf_destroy(w->pdf);
    gp__sep_flate_destroy(w->flate);
    gp__free(w->job->ctx, w->row);
    gp__free(w->job->ctx, w);
}
