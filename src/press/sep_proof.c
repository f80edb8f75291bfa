/* SPDX-License-Identifier: MIT */
/*
 * The separation's proof: an 8-bit sRGB PNG of the job as its press profile predicts it. The
 * CMYK written goes back through the press profile to sRGB with Little CMS, and the white ink is
 * shown as the base the CMYK lies on: the white's colour (the profile's paper) where it has full
 * coverage, a metal grey where it has none, mixed by coverage in linear light (docs/press.md,
 * "The proof"). Written strip by strip through the PNG row writer.
 */
#include "core/row_sink.h"
#include "formats/fmt_png.h"
#include "press/sep_proof.h"

#include <lcms2.h>
#include <math.h>
#include <png.h>
#include <string.h>

/* Where Little CMS's messages for the proof go: its own context, so nothing is global. */
typedef struct proof_lcms_sink {
    char reason[256];
} proof_lcms_sink;

/* What a proof tracks: its output, the transform from the press's CMYK to sRGB, the table
 * that lays the transform's colour over the white or the metal, and one strip of sRGB rows. */
struct gp__sep_proof {
    gp_ctx *ctx;
    gp__row_sink sink;
    gp__png_out *png;
    proof_lcms_sink lsink;
    cmsContext lcms;
    cmsHPROFILE press, srgb;
    cmsHTRANSFORM xf;
    int32_t width;
    uint8_t *rows; /* strip_rows * width * 3 sRGB samples */
    uint8_t *over; /* 256 x 256: [white][sRGB level] -> the level laid over the base */
};

static void
on_proof_lcms_error(cmsContext lcms, cmsUInt32Number code, const char *text)
{
    (void)code;
    proof_lcms_sink *sink = cmsGetContextUserData(lcms);
    if (sink && !sink->reason[0])
        snprintf(sink->reason, sizeof sink->reason, "%s", text);
}

/* The table of the base: the white's coverage w (0..255) gives the base's reflectance
 * b = w + (1 - w) * GP_SEP_PROOF_METAL relative to the white, and a level v of the transform's
 * sRGB (the CMYK over the profile's paper, which is what full white is) becomes
 * encode(decode(v) * b): the transparent process inks filter whatever lies beneath them. */
static void
fill_over(uint8_t *over)
{
    float lin[256];
    for (int v = 0; v < 256; v++)
        lin[v] = gp_srgb_decode((float)v / 255.0f);
    for (int w = 0; w < 256; w++) {
        float cover = (float)w / 255.0f;
        float base = cover + (1.0f - cover) * (float)GP_SEP_PROOF_METAL;
        for (int v = 0; v < 256; v++) {
            float e = gp_srgb_encode(lin[v] * base) * 255.0f + 0.5f;
            over[w * 256 + v] = (uint8_t)(e < 0 ? 0 : (e > 255 ? 255 : e));
        }
    }
}

/* The intent of the proof's transform: the separation's when it is colorimetric, relative
 * colorimetric otherwise (a profile's perceptual and saturation A2B tables are renderings, not
 * predictions of the printed colour). */
int
gp__sep_proof_intent(int intent)
{
    return intent == INTENT_ABSOLUTE_COLORIMETRIC ? INTENT_ABSOLUTE_COLORIMETRIC
                                                  : INTENT_RELATIVE_COLORIMETRIC;
}

void
gp__sep_proof_close(gp__sep_proof *p)
{
    if (!p)
        return;
    gp_ctx *ctx = p->ctx;
    gp__png_out_destroy(p->png);
    gp__row_sink_close(&p->sink, 0, GP_OK);
    if (p->xf)
        cmsDeleteTransform(p->xf);
    if (p->press)
        cmsCloseProfile(p->press);
    if (p->srgb)
        cmsCloseProfile(p->srgb);
    if (p->lcms)
        cmsDeleteContext(p->lcms);
    gp__free(ctx, p->rows);
    gp__free(ctx, p->over);
    gp__free(ctx, p);
}

gp_status
gp__sep_proof_begin(gp_ctx *ctx, const char *path, const uint8_t *icc, size_t icc_size, int intent,
                    int bits, int32_t width, int32_t height, int32_t strip_rows,
                    gp__sep_proof **out)
{
    *out = NULL;
    gp__sep_proof *p = gp__calloc_array(ctx, 1, sizeof *p);
    if (!p)
        return ctx->last_status;
    p->ctx = ctx;
    p->width = width;
    gp_status st = gp__row_sink_init(ctx, path, &p->sink);
    if (st == GP_OK) {
        p->rows = gp__alloc_array(ctx, (size_t)width * (size_t)strip_rows, 3);
        p->over = gp__alloc(ctx, 256 * 256);
        st = p->rows && p->over ? GP_OK : ctx->last_status;
    }
    if (st == GP_OK) {
        p->lcms = cmsCreateContext(NULL, &p->lsink);
        if (!p->lcms)
            st = gp__fail(ctx, GP_ERR_NOMEM, path, "cannot create a Little CMS context");
    }
    if (st == GP_OK) {
        cmsSetLogErrorHandlerTHR(p->lcms, on_proof_lcms_error);
        p->press = cmsOpenProfileFromMemTHR(p->lcms, icc, (cmsUInt32Number)icc_size);
        p->srgb = cmsCreate_sRGBProfileTHR(p->lcms);
        /* the CMYK and the spot as the separation writes them (0 = no ink); the spot is
         * skipped, the white's coverage comes from the ink map. NOCACHE: shared by threads. */
        cmsUInt32Number in_fmt =
            COLORSPACE_SH(PT_CMYK) | EXTRA_SH(1) | CHANNELS_SH(4) | BYTES_SH(bits == 16 ? 2u : 1u);
        if (p->press && p->srgb)
            p->xf = cmsCreateTransformTHR(p->lcms, p->press, in_fmt, p->srgb, TYPE_RGB_8,
                                          (cmsUInt32Number)gp__sep_proof_intent(intent),
                                          cmsFLAGS_NOCACHE);
        if (!p->xf)
            st = gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                          "Little CMS cannot make the proof's transform from the press profile "
                          "to sRGB: %s",
                          p->lsink.reason[0] ? p->lsink.reason : "unknown reason");
    }
    if (st == GP_OK) {
        fill_over(p->over);
        st = gp__row_sink_begin(&p->sink, height, false);
    }
    if (st == GP_OK)
        st = gp__png_out_begin(ctx, p->sink.path, p->sink.atomic.fp, width, height, 3, 8, &p->png);
    /* The Sub filter alone, not libpng's five tried on every row: on a 48 MP proof of tiled
     * prints 1 s less CPU (5.3-5.7 s against 6.3-6.9 s for the whole job) and 3.5% smaller;
     * on city's print 7% smaller. zlib's level 1, the job's own: on the realistic 48 MP map
     * (bench/RESULTS.md) the proof took about 1.4 s less CPU than at level 6 for a PNG 10.6%
     * larger (56.6 MB against 51.1 MB); a proof is looked at, not archived. */
    if (st == GP_OK)
        gp__png_out_set_filter(p->png, PNG_FILTER_SUB, 1);
    if (st != GP_OK) {
        gp__sep_proof_close(p);
        return st;
    }
    *out = p;
    return GP_OK;
}

void
gp__sep_proof_convert(const gp__sep_proof *p, const void *samples, const uint8_t *rgbw, size_t n,
                      size_t first)
{
    uint8_t *rgb = p->rows + first * 3;
    cmsDoTransform(p->xf, samples, rgb, (cmsUInt32Number)n);
    for (size_t i = 0; i < n; i++) {
        const uint8_t *over = p->over + (size_t)rgbw[i * 4 + 3] * 256;
        for (int k = 0; k < 3; k++)
            rgb[i * 3 + (size_t)k] = over[rgb[i * 3 + (size_t)k]];
    }
}

gp_status
gp__sep_proof_rows(gp__sep_proof *p, int32_t rows)
{
    gp_status st = gp__row_sink_check(&p->sink, "proof", rows, p->rows);
    if (st == GP_OK)
        st = gp__png_out_rows(p->png, rows, p->rows);
    return gp__row_sink_count(&p->sink, rows, st);
}

gp_status
gp__sep_proof_finish(gp__sep_proof *p)
{
    gp_status st = gp__row_sink_complete(&p->sink);
    if (st == GP_OK)
        st = gp__png_out_finish(p->png);
    else
        gp__png_out_destroy(p->png);
    p->png = NULL;
    return st;
}

gp_status
gp__sep_proof_commit(gp__sep_proof *p)
{
    return gp__row_sink_close(&p->sink, 1, GP_OK);
}
