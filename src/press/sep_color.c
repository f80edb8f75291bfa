/* SPDX-License-Identifier: MIT */
/*
 * The separation's colour: the ink map's RGB to the press's CMYK through Little CMS 2, the
 * white ink carried through as lcms2's extra channel (cmsFLAGS_COPY_ALPHA), and the total area
 * coverage limit, detected from the press profile with cmsDetectTAC unless given.
 */
#include "core/input.h"
#include "press/sep_color.h"

#include <lcms2.h>
#include <math.h>
#include <string.h>

/* Where Little CMS's messages for one separation go: a context of its own, so nothing is
 * global and nothing is printed. */
typedef struct lcms_sink {
    char reason[256];
} lcms_sink;

/* What a separation's transform holds. */
struct gp__sep_color {
    gp_ctx *ctx;
    lcms_sink sink;
    cmsContext lcms;
    cmsHPROFILE in, out;
    cmsHTRANSFORM xf;
    uint8_t *press_icc;
    size_t press_icc_size;
    int bits;
    int silver;
    double tac_levels; /* the limit in sample levels, summed over C+M+Y+K */
};

static void
on_lcms_error(cmsContext lcms, cmsUInt32Number code, const char *text)
{
    (void)code;
    lcms_sink *sink = cmsGetContextUserData(lcms);
    if (sink && !sink->reason[0])
        snprintf(sink->reason, sizeof sink->reason, "%s", text);
}

static const char *
lcms_reason(gp__sep_color *c, const char *fallback)
{
    return c->sink.reason[0] ? c->sink.reason : fallback;
}

static void
describe(cmsHPROFILE h, char *out, size_t n)
{
    out[0] = '\0';
    if (cmsGetProfileInfoASCII(h, cmsInfoDescription, "en", "US", out, (cmsUInt32Number)n) == 0)
        out[0] = '\0';
}

/* Reads an ICC profile file and opens it; `kind` names its role in messages. */
static gp_status
open_profile(gp__sep_color *c, const char *path, const char *kind, uint8_t **bytes, size_t *size,
             cmsHPROFILE *out)
{
    gp_status st = gp__file_read_all(c->ctx, path, bytes, size);
    if (st != GP_OK)
        return st;
    if (*size < 132)
        return gp__fail(c->ctx, GP_ERR_BAD_INPUT, path,
                        "not an ICC profile (%zu bytes; a profile has at least 132)", *size);
    /* Little CMS reads tags only when asked, so a cut or foreign file is caught here first:
     * the header's size and its 'acsp' signature (ICC.1:2010, 7.2.2 and 7.2.9). */
    uint32_t declared = (uint32_t)(*bytes)[0] << 24 | (uint32_t)(*bytes)[1] << 16 |
                        (uint32_t)(*bytes)[2] << 8 | (*bytes)[3];
    if (memcmp(*bytes + 36, "acsp", 4) != 0)
        return gp__fail(c->ctx, GP_ERR_BAD_INPUT, path,
                        "not an ICC profile (no 'acsp' signature at byte 36)");
    if (declared > *size || declared < 132)
        return gp__fail(c->ctx, GP_ERR_BAD_INPUT, path,
                        "broken ICC profile: its header says %u bytes, the file has %zu", declared,
                        *size);
    /* The tag table and every tag it lists lie inside the profile (ICC.1:2010, 7.3): Little
     * CMS reads a tag only when asked, and the profile is embedded in the job whole, so one
     * that points past its end would otherwise go to the press. */
    const uint8_t *b = *bytes;
    uint32_t tags =
        (uint32_t)b[128] << 24 | (uint32_t)b[129] << 16 | (uint32_t)b[130] << 8 | b[131];
    if ((uint64_t)tags * 12 + 132 > declared)
        return gp__fail(c->ctx, GP_ERR_BAD_INPUT, path,
                        "broken ICC profile: a table of %u tags does not fit in its %u bytes", tags,
                        declared);
    for (uint32_t t = 0; t < tags; t++) {
        const uint8_t *e = b + 132 + 12 * (size_t)t;
        uint32_t at = (uint32_t)e[4] << 24 | (uint32_t)e[5] << 16 | (uint32_t)e[6] << 8 | e[7];
        uint32_t len = (uint32_t)e[8] << 24 | (uint32_t)e[9] << 16 | (uint32_t)e[10] << 8 | e[11];
        if ((uint64_t)at + len > declared || at < 132) {
            char sig[5];
            for (int i = 0; i < 4; i++)
                sig[i] = e[i] >= 0x20 && e[i] < 0x7f ? (char)e[i] : '?';
            sig[4] = '\0';
            return gp__fail(c->ctx, GP_ERR_BAD_INPUT, path,
                            "broken ICC profile: tag '%s' (%u bytes at byte %u) lies outside its "
                            "%u bytes",
                            sig, len, at, declared);
        }
    }
    c->sink.reason[0] = '\0';
    *out = cmsOpenProfileFromMemTHR(c->lcms, *bytes, (cmsUInt32Number)*size);
    if (!*out)
        return gp__fail(c->ctx, GP_ERR_BAD_INPUT, path, "not a usable ICC profile for the %s: %s",
                        kind, lcms_reason(c, "Little CMS cannot read it"));
    /* The description names the profile in the job and its report: a damaged one is refused
     * rather than left out. */
    if (cmsIsTag(*out, cmsSigProfileDescriptionTag) &&
        !cmsReadTag(*out, cmsSigProfileDescriptionTag)) {
        cmsCloseProfile(*out);
        *out = NULL;
        return gp__fail(c->ctx, GP_ERR_BAD_INPUT, path,
                        "broken ICC profile: its description tag cannot be read (%s)",
                        lcms_reason(c, "Little CMS cannot read it"));
    }
    return GP_OK;
}

static gp_status
check_space(gp__sep_color *c, cmsHPROFILE h, const char *path, cmsColorSpaceSignature want,
            const char *kind)
{
    cmsColorSpaceSignature got = cmsGetColorSpace(h);
    if (got == want)
        return GP_OK;
    char sig[5];
    for (int i = 0; i < 4; i++) {
        unsigned ch = ((unsigned)got >> (24 - 8 * i)) & 0xffu;
        sig[i] = ch >= 0x20 && ch < 0x7f ? (char)ch : '?';
    }
    sig[4] = '\0';
    return gp__fail(c->ctx, GP_ERR_UNSUPPORTED, path,
                    "the %s profile's colour space is '%s': it must be %s", kind, sig,
                    want == cmsSigCmykData ? "CMYK" : "RGB");
}

static void
profile_id(cmsHPROFILE h, char out[33])
{
    cmsUInt8Number id[16];
    cmsGetHeaderProfileID(h, id);
    bool zero = true;
    for (int i = 0; i < 16; i++)
        zero = zero && id[i] == 0;
    /* Many profiles leave the ID empty; compute it as ICC.1 section 7.2.18 defines it. */
    if (zero && cmsMD5computeID(h))
        cmsGetHeaderProfileID(h, id);
    for (int i = 0; i < 16; i++)
        snprintf(out + 2 * i, 3, "%02x", id[i]);
}

static const char *const intent_names[4] = {"perceptual", "relative colorimetric", "saturation",
                                            "absolute colorimetric"};

/* Names the table Little CMS takes from `h` for `intent` (cmsio1.c, _cmsReadInputLUT and
 * _cmsReadOutputLUT): the floating-point D2Bx/B2Dx tag first, then the intent's A2Bx/B2Ax
 * (absolute colorimetric reads the colorimetric table, x = 1), and where the profile has
 * neither, the perceptual table A2B0/B2A0, which is what tificc -t1 uses for a profile with
 * A2B0/B2A0 only (Ghostscript's ps_cmyk.icc). A matrix/TRC profile has no table. A fallback
 * is said in a note, since the colours then come from another intent's table than the one
 * asked for; a profile with no usable table at all is refused. */
static gp_status
pick_table(gp__sep_color *c, cmsHPROFILE h, const char *path, int intent, bool input, char out[8])
{
    static const char *const fl[2][4] = {{"B2D0", "B2D1", "B2D2", "B2D3"},
                                         {"D2B0", "D2B1", "D2B2", "D2B3"}};
    static const char *const lut[2][4] = {{"B2A0", "B2A1", "B2A2", "B2A1"},
                                          {"A2B0", "A2B1", "A2B2", "A2B1"}};
    const int d = input ? 1 : 0;
    const char *want = NULL;
    for (int pass = 0; pass < 2 && !want; pass++) {
        const char *cand = pass == 0 ? fl[d][intent] : lut[d][intent];
        if (cmsIsTag(h, (cmsTagSignature)((uint32_t)cand[0] << 24 | (uint32_t)cand[1] << 16 |
                                          (uint32_t)cand[2] << 8 | (uint32_t)cand[3])))
            want = cand;
    }
    if (want) {
        snprintf(out, 8, "%s", want);
        return GP_OK;
    }
    const char *base = lut[d][0];
    if (cmsIsTag(h, input ? cmsSigAToB0Tag : cmsSigBToA0Tag)) {
        snprintf(out, 8, "%s", base);
        gp__note(c->ctx, path,
                 "the profile has no %s table for %s: Little CMS uses its perceptual table %s, "
                 "as tificc does",
                 lut[d][intent], intent_names[intent], base);
        return GP_OK;
    }
    if (cmsIsMatrixShaper(h)) {
        snprintf(out, 8, "matrix");
        return GP_OK;
    }
    return gp__fail(c->ctx, GP_ERR_UNSUPPORTED, path,
                    "the %s profile has no table Little CMS can use for %s (no %s, no %s)",
                    input ? "ink" : "press", intent_names[intent], lut[d][intent], base);
}

static gp_status
open_all(gp__sep_color *c, const gp_separate_config *cfg, gp_separation_info *info)
{
    gp_ctx *ctx = c->ctx;
    const char *press = cfg->press_profile ? cfg->press_profile : GP_SEPARATE_DEFAULT_PRESS_PROFILE;
    uint8_t *ink_bytes = NULL;
    size_t ink_size = 0;
    gp_status st = GP_OK;
    if (cfg->ink_profile) {
        st = open_profile(c, cfg->ink_profile, "ink map's RGB", &ink_bytes, &ink_size, &c->in);
        gp__free(ctx, ink_bytes); /* lcms keeps its own copy of a profile opened from memory */
        if (st == GP_OK)
            st = check_space(c, c->in, cfg->ink_profile, cmsSigRgbData, "ink");
        snprintf(info->ink_profile, sizeof info->ink_profile, "%s", cfg->ink_profile);
    } else {
        c->in = cmsCreate_sRGBProfileTHR(c->lcms);
        if (!c->in)
            st = gp__fail(ctx, GP_ERR_NOMEM, NULL, "Little CMS cannot make its sRGB profile");
        snprintf(info->ink_profile, sizeof info->ink_profile, "*sRGB");
    }
    if (st != GP_OK)
        return st;
    describe(c->in, info->ink_description, sizeof info->ink_description);
    st = open_profile(c, press, "press's CMYK", &c->press_icc, &c->press_icc_size, &c->out);
    if (st == GP_OK)
        st = check_space(c, c->out, press, cmsSigCmykData, "press");
    if (st == GP_OK)
        st = pick_table(c, c->out, press, cfg->intent, false, info->press_table);
    if (st == GP_OK && c->in && cfg->ink_profile)
        st = pick_table(c, c->in, cfg->ink_profile, cfg->intent, true, info->ink_table);
    else if (st == GP_OK)
        snprintf(info->ink_table, sizeof info->ink_table, "matrix");
    if (st != GP_OK)
        return st;
    snprintf(info->press_profile, sizeof info->press_profile, "%s", press);
    info->press_is_default = cfg->press_profile == NULL;
    describe(c->out, info->press_description, sizeof info->press_description);
    info->tac_detected_percent = cmsDetectTAC(c->out);
    profile_id(c->out, info->press_profile_id);
    return GP_OK;
}

/* Whether `h` links to Lab for `intent`, in the direction given (Little CMS reads a profile's
 * tags only when a transform needs them, so this is where a damaged table shows). */
static bool
links_to_lab(gp__sep_color *c, cmsHPROFILE h, bool from_h, cmsUInt32Number fmt, int intent)
{
    cmsHPROFILE lab = cmsCreateLab4ProfileTHR(c->lcms, NULL);
    if (!lab)
        return true; /* no answer: blame no one for it */
    cmsHTRANSFORM xf = from_h ? cmsCreateTransformTHR(c->lcms, h, fmt, lab, TYPE_Lab_DBL,
                                                      (cmsUInt32Number)intent, cmsFLAGS_NOCACHE)
                              : cmsCreateTransformTHR(c->lcms, lab, TYPE_Lab_DBL, h, fmt,
                                                      (cmsUInt32Number)intent, cmsFLAGS_NOCACHE);
    cmsCloseProfile(lab);
    if (xf)
        cmsDeleteTransform(xf);
    return xf != NULL;
}

/* The transform could not be made: blames the profile that does not link on its own (a damaged
 * ink profile used to be reported as the press profile's fault), or both when each does. */
static gp_status
transform_failed(gp__sep_color *c, const gp_separate_config *cfg)
{
    char reason[sizeof c->sink.reason];
    snprintf(reason, sizeof reason, "%s", lcms_reason(c, "unknown reason"));
    const char *press = cfg->press_profile ? cfg->press_profile : GP_SEPARATE_DEFAULT_PRESS_PROFILE;
    if (cfg->ink_profile && !links_to_lab(c, c->in, true, TYPE_RGB_8, cfg->intent))
        return gp__fail(c->ctx, GP_ERR_UNSUPPORTED, cfg->ink_profile,
                        "the ink profile cannot be used (Little CMS: %s)", reason);
    if (!links_to_lab(c, c->out, false, TYPE_CMYK_8, cfg->intent) || !cfg->ink_profile)
        return gp__fail(c->ctx, GP_ERR_UNSUPPORTED, press,
                        "the press profile cannot be used (Little CMS: %s)", reason);
    return gp__fail(c->ctx, GP_ERR_UNSUPPORTED, cfg->ink_profile,
                    "Little CMS cannot link the ink profile to the press profile %s: %s", press,
                    reason);
}

gp_status
gp__sep_color_open(gp_ctx *ctx, const gp_separate_config *cfg, gp_separation_info *info,
                   gp__sep_color **out)
{
    *out = NULL;
    gp__sep_color *c = gp__calloc_array(ctx, 1, sizeof *c);
    if (!c)
        return ctx->last_status;
    c->ctx = ctx;
    c->bits = cfg->bits;
    c->silver = cfg->silver;
    c->lcms = cmsCreateContext(NULL, &c->sink);
    if (!c->lcms) {
        gp__free(ctx, c);
        return gp__fail(ctx, GP_ERR_NOMEM, NULL, "cannot create a Little CMS context");
    }
    cmsSetLogErrorHandlerTHR(c->lcms, on_lcms_error);
    gp_status st = open_all(c, cfg, info);
    if (st == GP_OK) {
        info->intent = cfg->intent;
        info->black_point_compensation = cfg->black_point_compensation;
        info->tac_percent = cfg->tac_percent > 0 ? cfg->tac_percent : info->tac_detected_percent;
        if (!(info->tac_percent > 0) || info->tac_percent > 400)
            info->tac_percent = 400;
        double full = cfg->bits == 16 ? 65535.0 : 255.0;
        c->tac_levels = info->tac_percent / 100.0 * full;
        /* The white rides along as the extra channel of both formats, copied (and scaled from
         * 8 to 16 bits) by lcms2. NOCACHE: the transform is shared by the threads. */
        cmsUInt32Number in_fmt = TYPE_RGBA_8;
        cmsUInt32Number out_fmt =
            cfg->bits == 16 ? (COLORSPACE_SH(PT_CMYK) | EXTRA_SH(1) | CHANNELS_SH(4) | BYTES_SH(2))
                            : (COLORSPACE_SH(PT_CMYK) | EXTRA_SH(1) | CHANNELS_SH(4) | BYTES_SH(1));
        cmsUInt32Number flags = cmsFLAGS_COPY_ALPHA | cmsFLAGS_NOCACHE;
        if (cfg->black_point_compensation)
            flags |= cmsFLAGS_BLACKPOINTCOMPENSATION;
        c->sink.reason[0] = '\0';
        c->xf = cmsCreateTransformTHR(c->lcms, c->in, in_fmt, c->out, out_fmt,
                                      (cmsUInt32Number)cfg->intent, flags);
        if (!c->xf)
            st = transform_failed(c, cfg);
    }
    if (st != GP_OK) {
        gp__sep_color_close(c);
        return st;
    }
    *out = c;
    return GP_OK;
}

void
gp__sep_color_close(gp__sep_color *c)
{
    if (!c)
        return;
    if (c->xf)
        cmsDeleteTransform(c->xf);
    if (c->in)
        cmsCloseProfile(c->in);
    if (c->out)
        cmsCloseProfile(c->out);
    if (c->lcms)
        cmsDeleteContext(c->lcms);
    gp__free(c->ctx, c->press_icc);
    gp__free(c->ctx, c);
}

const uint8_t *
gp__sep_color_press_icc(const gp__sep_color *c, size_t *size)
{
    *size = c->press_icc_size;
    return c->press_icc;
}

/* Keeps C+M+Y+K within `limit` levels: black is kept (it carries the detail on a press) and
 * cyan, magenta and yellow are scaled down together; returns whether the pixel changed. */
static bool
limit_coverage(double px[4], double limit)
{
    double cmy = px[0] + px[1] + px[2], sum = cmy + px[3];
    if (sum <= limit)
        return false;
    if (px[3] >= limit) {
        px[0] = px[1] = px[2] = 0;
        px[3] = floor(limit);
        return true;
    }
    double f = (limit - px[3]) / cmy;
    for (int k = 0; k < 3; k++)
        px[k] = floor(px[k] * f);
    return true;
}

void
gp__sep_color_convert(const gp__sep_color *c, const uint8_t *rgbw, size_t n, void *out,
                      uint64_t *limited, double *max_coverage)
{
    cmsDoTransform(c->xf, rgbw, out, (cmsUInt32Number)n);
    double full = c->bits == 16 ? 65535.0 : 255.0, most = 0;
    uint64_t count = 0;
    uint8_t *o8 = out;
    uint16_t *o16 = out;
    for (size_t i = 0; i < n; i++) {
        double px[4];
        for (int k = 0; k < 4; k++)
            px[k] = c->bits == 16 ? o16[i * 5 + (size_t)k] : o8[i * 5 + (size_t)k];
        if (limit_coverage(px, c->tac_levels)) {
            count++;
            for (int k = 0; k < 4; k++) {
                if (c->bits == 16)
                    o16[i * 5 + (size_t)k] = (uint16_t)px[k];
                else
                    o8[i * 5 + (size_t)k] = (uint8_t)px[k];
            }
        }
        double sum = px[0] + px[1] + px[2] + px[3];
        most = sum > most ? sum : most;
        if (c->silver) {
            if (c->bits == 16)
                o16[i * 5 + 4] = (uint16_t)(65535u - o16[i * 5 + 4]);
            else
                o8[i * 5 + 4] = (uint8_t)(255u - o8[i * 5 + 4]);
        }
    }
    *limited += count;
    double pct = most / full * 100.0;
    *max_coverage = pct > *max_coverage ? pct : *max_coverage;
}
