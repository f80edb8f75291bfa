/* SPDX-License-Identifier: MIT */
/*
 * glossprint separate end to end, checked by independent Debian tools on a real print of a
 * ../shared/data photograph: qpdf --check, pdfimages -list (poppler-utils), Ghostscript's
 * tiffsep device splitting the PDF into plates, and tificc (liblcms2-utils) converting the same
 * RGB. Each tool missing skips the case (fails under CI=true): scripts/install-deps.sh has them.
 */
#include "septest.h"
#include "internal.h"
#include "formats/fmt_tiff.h"

#include <lcms2.h>

#include <json-c/json.h>
#include <math.h>
#include <png.h>
#include <stdarg.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>

#define PRESS GP_SEPARATE_DEFAULT_PRESS_PROFILE

static char out_text[1 << 16];

/* Runs a shell command (printf-style); its output is kept in out_text. Returns the exit code. */
__attribute__((format(printf, 1, 2))) static int
sh(const char *fmt, ...)
{
    char cmd[8192], path[1200];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    snprintf(path, sizeof path, "%s/sh.out", gpt_tmpdir());
    char full[9600];
    snprintf(full, sizeof full, "(%s) >'%s' 2>&1 </dev/null", cmd, path);
    int rc = system(full);
    size_t n = 0;
    uint8_t *text = sep_slurp(path, &n);
    snprintf(out_text, sizeof out_text, "%s", text ? (const char *)text : "");
    free(text);
    remove(path);
    return rc == -1 || !WIFEXITED(rc) ? -1 : WEXITSTATUS(rc);
}

/* A path in the case's folder that stays valid for the whole case (gpt_tmp's rotate). */
static const char *
tmp_path(const char *name)
{
    static char paths[32][1024];
    static int next;
    char *p = paths[next++ % 32];
    snprintf(p, sizeof paths[0], "%s", gpt_tmp(name));
    return p;
}

static void
need_tool(const char *tool, const char *package)
{
    if (sh("command -v %s", tool) != 0) {
        char why[256];
        snprintf(why, sizeof why, "%s is missing (apt-get install %s; scripts/install-deps.sh)",
                 tool, package);
        gpt_skip(why);
    }
    if (!gpt_file_exists(PRESS))
        gpt_skip(PRESS " is missing (apt-get install libgs-common)");
}

/* Runs glossprint; fails the case unless it succeeds. */
__attribute__((format(printf, 1, 2))) static void
cli_ok(const char *fmt, ...)
{
    char args[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    int rc = gpt_cli(args);
    GPT_CHECK_MSG(rc == 0, "glossprint %s: exit %d: %s", args, rc, gpt_cli_stderr());
    GPT_REQUIRE(rc == 0);
}

/* Splits a PDF into plates with Ghostscript's tiffsep at `dpi`: PREFIX1(NAME).tif. */
static void
tiffsep(const char *pdf, const char *prefix, double dpi)
{
    int rc = sh("gs -q -dNOPAUSE -dBATCH -dSAFER -sDEVICE=tiffsep -r%g -dNOINTERPOLATE "
                "-sOutputFile='%s%%d.tif' '%s'",
                dpi, prefix, pdf);
    GPT_CHECK_MSG(rc == 0, "gs: %s", out_text);
    GPT_REQUIRE(rc == 0);
}

/* The largest difference between plate `name` and sample `k` of `t` (spp 5, 8 bits); -1 if the
 * plate is missing or of another size. tiffsep writes each plate as a grey image whose 255 is
 * no ink, so a sample stored 0 = no ink is compared as 255 - v, and one already stored in that
 * polarity (`stored_inverted`, the Photoshop spot channel) as it is. */
static int
plate_diff(const char *prefix, const char *name, const sep_tiff *t, int k, bool stored_inverted,
           long *differing)
{
    char path[1200];
    snprintf(path, sizeof path, "%s1(%s).tif", prefix, name);
    if (!gpt_file_exists(path)) {
        gpt_fail_at(__FILE__, __LINE__, "no plate %s", path);
        return -1;
    }
    sep_tiff p;
    sep_tiff_read(path, &p);
    int worst = -1;
    *differing = 0;
    if (p.width == t->width && p.height == t->height && p.spp == 1 && p.bits == 8) {
        worst = 0;
        size_t n = (size_t)t->width * t->height;
        for (size_t i = 0; i < n; i++) {
            int ours = t->px[i * 5 + (size_t)k];
            if (!stored_inverted)
                ours = 255 - ours;
            int d = abs((int)p.px[i] - ours);
            worst = d > worst ? d : worst;
            *differing += d > 0;
        }
    } else {
        gpt_fail_at(__FILE__, __LINE__, "plate %s is %ux%u x %u, image %ux%u", path, p.width,
                    p.height, p.spp, t->width, t->height);
    }
    sep_tiff_free(&p);
    return worst;
}

/* A w x h ink map whose samples are i * step (mod 256), written to the case's `name`; the
 * press profile must be there (the cases that use it separate the map). Borrowed path. */
static const char *
pattern_inks(const char *name, int32_t w, int32_t h, unsigned step)
{
    if (!gpt_file_exists(PRESS))
        gpt_skip(PRESS " is missing (apt-get install libgs-common)");
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, w, h, &m));
    for (size_t i = 0; i < (size_t)w * (size_t)h * 4; i++)
        gp_inkmap_data(m)[i] = (uint8_t)(i * step);
    const char *path = tmp_path(name);
    GPT_OK(gp_inkmap_write(ctx, m, path));
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
    return path;
}

GP_TEST(pdf_passes_qpdf_pdfimages_and_tiffsep)
{
    need_tool("qpdf", "qpdf");
    need_tool("pdfimages", "poppler-utils");
    need_tool("gs", "ghostscript");
    /* the PDF from print's own hook, the TIFF from separate on the map it wrote */
    const char *pdf = gpt_tmp("job.pdf");
    char extra[1200];
    snprintf(extra, sizeof extra, "--separate '%s'", pdf);
    const char *inks = sep_real_print(extra);
    GPT_REQUIRE(gpt_file_exists(pdf));
    GPT_CHECK(gpt_file_exists(gpt_tmp("job-pdf.json")));
    const char *tif = gpt_tmp("job.tif");
    cli_ok("separate '%s' -o '%s' --quiet", inks, tif);

    GPT_CHECK_MSG(sh("qpdf --check '%s'", pdf) == 0, "qpdf: %s", out_text);
    GPT_CHECK_MSG(strstr(out_text, "No syntax or stream encoding errors") != NULL, "%s", out_text);
    GPT_CHECK_MSG(strstr(out_text, "PDF Version: 1.6") != NULL, "%s", out_text);

    GPT_CHECK(sh("pdfimages -list '%s'", pdf) == 0);
    /* a header of two lines, then one line per image: page num type width height color comp
     * bpc ... */
    int images = 0, width = 0, height = 0, comp = 0, bpc = 0;
    char color[32] = "";
    for (char *line = strtok(out_text, "\n"); line; line = strtok(NULL, "\n")) {
        int page, num;
        char type[32];
        if (sscanf(line, "%d %d %31s %d %d %31s %d %d", &page, &num, type, &width, &height, color,
                   &comp, &bpc) == 8)
            images++;
    }
    GPT_CHECK(images == 1);
    GPT_CHECK(width == 1024 && height == 512);
    GPT_CHECK(strcmp(color, "devn") == 0);
    GPT_CHECK(comp == 5);
    GPT_CHECK(bpc == 8);

    /* Ghostscript's plates against our TIFF (same transform) and against the ink map itself */
    char prefix[1100];
    snprintf(prefix, sizeof prefix, "%s/sep", gpt_tmpdir());
    tiffsep(pdf, prefix, 700);
    sep_tiff t, inkmap;
    sep_tiff_read(tif, &t);
    sep_tiff_read(inks, &inkmap);
    GPT_REQUIRE(t.spp == 5 && t.width == 1024 && t.height == 512);
    /* the TIFF reads back in libtiff without a warning, its white named as a spot channel */
    GPT_CHECK(t.warnings == 0 && t.errors == 0);
    uint32_t len = 0;
    const uint8_t *name = sep_ps_resource(t.ps, t.ps_size, 1006, &len);
    GPT_CHECK(name && len == 6 && memcmp(name, "\005White", 6) == 0);
    const char *names[4] = {"Cyan", "Magenta", "Yellow", "Black"};
    for (int k = 0; k < 4; k++) {
        long differing;
        int d = plate_diff(prefix, names[k], &t, k, false, &differing);
        fprintf(stderr, "plate %s: max difference %d, %ld pixels differ\n", names[k], d, differing);
        GPT_CHECK_MSG(d >= 0 && d <= 1, "plate %s differs by %d", names[k], d);
    }
    long differing;
    int d = plate_diff(prefix, "White", &t, 4, true, &differing);
    fprintf(stderr, "plate White: max difference %d, %ld pixels differ\n", d, differing);
    GPT_CHECK(d >= 0 && d <= 1);
    /* the white is the ink map's, unchanged: the TIFF stores 255 - w (Photoshop's polarity) */
    size_t n = (size_t)t.width * t.height, same = 0, white_pixels = 0;
    for (size_t i = 0; i < n; i++) {
        same += t.px[i * 5 + 4] == 255 - inkmap.px[i * 4 + 3];
        white_pixels += inkmap.px[i * 4 + 3] > 0;
    }
    GPT_CHECK(same == n);
    /* The optimizer puts white on few pixels of this photograph (74 of 524,288 when this was
     * written, most at 249); the full range of the white is checked on a ramp below. */
    fprintf(stderr, "%zu pixels carry white ink\n", white_pixels);
    GPT_CHECK(white_pixels >= 10);
    sep_tiff_free(&t);
    sep_tiff_free(&inkmap);
}

/* The map's RGB alone, as a plain RGB TIFF for tificc; returns its path. */
static const char *
rgb_of_inkmap(const char *inks)
{
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m;
    GPT_OK(gp_inkmap_read(ctx, inks, &m));
    int32_t w = gp_inkmap_width(m), h = gp_inkmap_height(m);
    size_t n = (size_t)w * (size_t)h;
    uint8_t *rgb = malloc(n * 3);
    GPT_REQUIRE(rgb != NULL);
    for (size_t i = 0; i < n; i++)
        memcpy(rgb + i * 3, gp_inkmap_data_const(m) + i * 4, 3);
    const char *rgb_path = tmp_path("rgb.tif");
    gp__tiff_layout layout = {w, h, 3, 8, 0};
    GPT_OK(gp__tiff_write(ctx, rgb_path, rgb_path, &layout, rgb));
    free(rgb);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
    return rgb_path;
}

/* The largest difference between the CMYK of our TIFF and of tificc's. */
static int
cmyk_diff(const char *ours_path, const char *ref_path)
{
    sep_tiff ref, ours;
    sep_tiff_read(ref_path, &ref);
    sep_tiff_read(ours_path, &ours);
    GPT_REQUIRE(ref.spp == 4 && ref.bits == 8 && ref.photometric == PHOTOMETRIC_SEPARATED);
    GPT_REQUIRE(ours.width == ref.width && ours.height == ref.height && ours.spp == 5);
    size_t n = (size_t)ref.width * ref.height;
    int worst = 0;
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 4; k++) {
            int d = abs((int)ours.px[i * 5 + (size_t)k] - (int)ref.px[i * 4 + (size_t)k]);
            worst = d > worst ? d : worst;
        }
    sep_tiff_free(&ref);
    sep_tiff_free(&ours);
    return worst;
}

/* Ghostscript's ps_cmyk.icc has A2B0/B2A0 only, as many shop profiles do: under the default
 * (relative colorimetric) intent Little CMS takes B2A0, and so does tificc -t1; separate does
 * the same and says which table it used, in a note and in the report. */
GP_TEST(profile_with_only_perceptual_tables_is_used_as_lcms_does)
{
    need_tool("tificc", "liblcms2-utils");
    const char *ps = "/usr/share/color/icc/ghostscript/ps_cmyk.icc";
    if (!gpt_file_exists(ps))
        gpt_skip("ps_cmyk.icc is missing (apt-get install libgs-common)");
    const char *inks = sep_real_print(NULL);
    const char *rgb_path = rgb_of_inkmap(inks);
    const char *tif = tmp_path("shop.tif");
    char args[4096];
    snprintf(args, sizeof args, "separate '%s' -o '%s' --press-profile '%s' --tac 400", inks, tif,
             ps);
    int rc = gpt_cli(args);
    GPT_CHECK_MSG(rc == 0, "exit %d: %s", rc, gpt_cli_stderr());
    GPT_REQUIRE(rc == 0);
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "no B2A1 table") != NULL &&
                      strstr(gpt_cli_stderr(), "B2A0") != NULL,
                  "no note on the table: %s", gpt_cli_stderr());
    json_object *r = json_object_from_file(gpt_tmp("shop-tif.json"));
    GPT_REQUIRE(r != NULL);
    json_object *tr, *v;
    GPT_REQUIRE(json_object_object_get_ex(r, "transform", &tr));
    GPT_CHECK(json_object_object_get_ex(tr, "press_table", &v) &&
              strcmp(json_object_get_string(v), "B2A0") == 0);
    json_object_put(r);
    const char *ref = tmp_path("tificc.tif");
    GPT_CHECK_MSG(sh("tificc -t1 -b -i'*sRGB' -o'%s' '%s' '%s'", ps, rgb_path, ref) == 0,
                  "tificc: %s", out_text);
    int worst = cmyk_diff(tif, ref);
    fprintf(stderr, "ps_cmyk.icc, relative: max difference from tificc %d\n", worst);
    GPT_CHECK(worst <= 1);
    /* default_cmyk.icc has the intent's own table: no note */
    snprintf(args, sizeof args, "separate '%s' -o '%s'", inks, tif);
    GPT_CHECK(gpt_cli(args) == 0);
    GPT_CHECK(strstr(gpt_cli_stderr(), "table") == NULL);
}

/* Runs tests/pdf_oracle.py (pikepdf) on `pdf` and returns what it read (json_object_put it);
 * skips when pikepdf is missing. */
static json_object *
pikepdf_facts(const char *pdf)
{
    int rc = sh("/usr/bin/python3 '%s/tests/pdf_oracle.py' facts '%s'", GP_SOURCE_DIR, pdf);
    if (rc == 77)
        gpt_skip("pikepdf is missing (apt-get install python3-pikepdf; scripts/install-deps.sh)");
    GPT_CHECK_MSG(rc == 0, "pdf_oracle.py: %s", out_text);
    json_object *j = json_tokener_parse(out_text);
    GPT_REQUIRE(j != NULL);
    return j;
}

static const char *
jstr(json_object *j, const char *key)
{
    json_object *v;
    return json_object_object_get_ex(j, key, &v) && json_object_is_type(v, json_type_string)
               ? json_object_get_string(v)
               : NULL;
}

/* Whether the JSON array `key` of j holds exactly the names `want` (NULL-terminated). */
static bool
jnames(json_object *j, const char *key, const char *const *want)
{
    json_object *a;
    if (!json_object_object_get_ex(j, key, &a) || !json_object_is_type(a, json_type_array))
        return false;
    size_t n = 0;
    for (; want[n]; n++)
        if (n >= json_object_array_length(a) ||
            strcmp(json_object_get_string(json_object_array_get_idx(a, n)), want[n]) != 0)
            return false;
    return n == json_object_array_length(a);
}

/* The white's place and opacity (NChannel MixingHints), the overprint settings and the output
 * intent's registry, as pikepdf reads them. */
GP_TEST(pdf_states_white_first_overprint_and_registry)
{
    need_tool("qpdf", "qpdf");
    const char *inks = sep_real_print(NULL);
    const char *pdf = tmp_path("job.pdf");
    cli_ok("separate '%s' -o '%s' --quiet", inks, pdf);
    json_object *f = pikepdf_facts(pdf);
    const char *order[] = {"/White", "/Cyan", "/Magenta", "/Yellow", "/Black", NULL};
    GPT_CHECK_MSG(jnames(f, "printing_order", order), "%s", json_object_to_json_string(f));
    GPT_CHECK(jstr(f, "subtype") && strcmp(jstr(f, "subtype"), "/NChannel") == 0);
    json_object *sol, *v, *op;
    GPT_REQUIRE(json_object_object_get_ex(f, "solidities", &sol) &&
                json_object_is_type(sol, json_type_object));
    GPT_CHECK(json_object_object_get_ex(sol, "/White", &v) && json_object_get_double(v) == 1.0);
    const char *process[] = {"/Cyan", "/Magenta", "/Yellow", "/Black"};
    for (int k = 0; k < 4; k++)
        GPT_CHECK(json_object_object_get_ex(sol, process[k], &v) &&
                  json_object_get_double(v) == 0.0);
    GPT_REQUIRE(json_object_object_get_ex(f, "overprint", &op) &&
                json_object_is_type(op, json_type_object));
    GPT_CHECK(json_object_object_get_ex(op, "/OP", &v) && json_object_get_boolean(v));
    GPT_CHECK(json_object_object_get_ex(op, "/op", &v) && json_object_get_boolean(v));
    GPT_CHECK(json_object_object_get_ex(op, "/OPM", &v) && json_object_get_int(v) == 1);
    /* the default condition is the profile's description, in no registry: no RegistryName */
    GPT_CHECK(jstr(f, "condition") &&
              strcmp(jstr(f, "condition"), "Artifex CMYK SWOP Profile") == 0);
    GPT_CHECK(json_object_object_get_ex(f, "registry", &v) && v == NULL);
    GPT_CHECK(jstr(f, "intent_s") && strcmp(jstr(f, "intent_s"), "/GTS_PDFX") == 0);
    json_object_put(f);
    json_object *r = json_object_from_file(gpt_tmp("job-pdf.json"));
    GPT_REQUIRE(r != NULL);
    GPT_CHECK(json_object_object_get_ex(r, "output_condition_registered", &v) &&
              !json_object_get_boolean(v));
    json_object_put(r);

    /* a registered condition, in any case: its registered name and the ICC's registry */
    cli_ok("separate '%s' -o '%s' --quiet --condition gracol2013 --white-name W1", inks, pdf);
    f = pikepdf_facts(pdf);
    GPT_CHECK(jstr(f, "condition") && strcmp(jstr(f, "condition"), "GRACoL2013") == 0);
    GPT_CHECK(jstr(f, "registry") && strcmp(jstr(f, "registry"), "http://www.color.org") == 0);
    const char *order_w1[] = {"/W1", "/Cyan", "/Magenta", "/Yellow", "/Black", NULL};
    GPT_CHECK_MSG(jnames(f, "printing_order", order_w1), "%s", json_object_to_json_string(f));
    json_object_put(f);
    /* a shop's own name is no registered condition */
    cli_ok("separate '%s' -o '%s' --quiet --condition 'Indigo 7K, alu'", inks, pdf);
    f = pikepdf_facts(pdf);
    GPT_CHECK(json_object_object_get_ex(f, "registry", &v) && v == NULL);
    json_object_put(f);
    GPT_CHECK_MSG(sh("qpdf --check '%s'", pdf) == 0, "%s", out_text);
}

GP_TEST(cmyk_equals_tificc)
{
    need_tool("tificc", "liblcms2-utils");
    const char *inks = sep_real_print(NULL);
    /* the map's RGB alone, as a plain RGB TIFF for tificc */
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m;
    GPT_OK(gp_inkmap_read(ctx, inks, &m));
    int32_t w = gp_inkmap_width(m), h = gp_inkmap_height(m);
    size_t n = (size_t)w * (size_t)h;
    uint8_t *rgb = malloc(n * 3);
    GPT_REQUIRE(rgb != NULL);
    for (size_t i = 0; i < n; i++)
        memcpy(rgb + i * 3, gp_inkmap_data_const(m) + i * 4, 3);
    const char *rgb_path = tmp_path("rgb.tif");
    gp__tiff_layout layout = {w, h, 3, 8, 0};
    GPT_OK(gp__tiff_write(ctx, rgb_path, rgb_path, &layout, rgb));
    free(rgb);
    /* an sRGB profile file, for --ink-profile */
    const char *srgb = tmp_path("srgb.icc");
    cmsHPROFILE sp = cmsCreate_sRGBProfile();
    GPT_REQUIRE(sp && cmsSaveProfileToFile(sp, srgb));
    cmsCloseProfile(sp);
    /* the defaults (with the profile's own coverage limit), then other intents, without
     * black-point compensation, and an ink profile from a file, with the limit out of the way
     * so that the transform alone is compared */
    struct {
        const char *ours, *tificc;
    } runs[4] = {
        {"", "-t1 -b -i'*sRGB'"},
        {"--intent perceptual --tac 400", "-t0 -b -i'*sRGB'"},
        {"--intent saturation --no-bpc --tac 400", "-t2 -i'*sRGB'"},
        {"--intent relative --ink-profile SRGB --tac 400", "-t1 -b -iSRGB"},
    };
    for (int r = 0; r < 4; r++) {
        char ours_args[1200], ref_args[1200];
        snprintf(ours_args, sizeof ours_args, "%s", runs[r].ours);
        snprintf(ref_args, sizeof ref_args, "%s", runs[r].tificc);
        char *at;
        if ((at = strstr(ours_args, "SRGB")) != NULL)
            snprintf(at, sizeof ours_args - (size_t)(at - ours_args), "'%s' --tac 400", srgb);
        if ((at = strstr(ref_args, "SRGB")) != NULL)
            snprintf(at, sizeof ref_args - (size_t)(at - ref_args), "'%s'", srgb);
        const char *tif = tmp_path("job.tif");
        cli_ok("separate '%s' -o '%s' --quiet %s", inks, tif, ours_args);
        const char *cmyk_path = tmp_path("tificc.tif");
        GPT_CHECK_MSG(sh("tificc %s -o'%s' '%s' '%s'", ref_args, PRESS, rgb_path, cmyk_path) == 0,
                      "tificc: %s", out_text);
        sep_tiff ref, ours;
        sep_tiff_read(cmyk_path, &ref);
        sep_tiff_read(tif, &ours);
        GPT_REQUIRE(ref.spp == 4 && ref.bits == 8 && ref.photometric == PHOTOMETRIC_SEPARATED);
        GPT_REQUIRE(ours.width == ref.width && ours.height == ref.height);
        int worst = 0;
        long differing = 0;
        for (size_t i = 0; i < n; i++)
            for (int k = 0; k < 4; k++) {
                int d = abs((int)ours.px[i * 5 + (size_t)k] - (int)ref.px[i * 4 + (size_t)k]);
                worst = d > worst ? d : worst;
                differing += d > 0;
            }
        fprintf(stderr, "ours %s / tificc %s: max difference %d, %ld samples of %zu differ\n",
                ours_args, ref_args, worst, differing, n * 4);
        GPT_CHECK(worst <= 1);
        sep_tiff_free(&ref);
        sep_tiff_free(&ours);
    }
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

/* Where `needle` is in the file's bytes (which hold NULs in their compressed streams). */
static const char *pdf_text;
static size_t pdf_size;

static const char *
find(const char *needle)
{
    size_t n = strlen(needle);
    for (size_t i = 0; pdf_text && i + n <= pdf_size; i++)
        if (memcmp(pdf_text + i, needle, n) == 0)
            return pdf_text + i;
    return NULL;
}

/* The box after `key` (dictionaries are written uncompressed). */
static bool
pdf_box(const char *key, double box[4])
{
    const char *p = find(key);
    return p &&
           sscanf(p + strlen(key), " [%lf %lf %lf %lf]", &box[0], &box[1], &box[2], &box[3]) == 4;
}

GP_TEST(pdf_geometry_output_intent_and_metadata)
{
    need_tool("qpdf", "qpdf");
    need_tool("pdfimages", "poppler-utils");
    const char *inks = sep_real_print(NULL);
    const char *pdf = gpt_tmp("job.pdf");
    /* 300 dpi, 3 mm bleed = ceil(35.43) = 36 pixels each side */
    cli_ok("separate '%s' -o '%s' --quiet --dpi 300 --bleed-mm 3 --condition 'Indigo on alu' "
           "--title 'City (test)'",
           inks, pdf);
    uint8_t *text = sep_slurp(pdf, &pdf_size);
    GPT_REQUIRE(text != NULL);
    pdf_text = (const char *)text;
    double media[4], trim[4], bleed[4];
    GPT_REQUIRE(pdf_box("/MediaBox", media));
    GPT_REQUIRE(pdf_box("/TrimBox", trim));
    GPT_REQUIRE(pdf_box("/BleedBox", bleed));
    double bp = 36 / 300.0 * 72;
    GPT_NEAR(trim[2] - trim[0], 1024 / 300.0 * 72, 1e-3);
    GPT_NEAR(trim[3] - trim[1], 512 / 300.0 * 72, 1e-3);
    GPT_NEAR(trim[0], bp, 1e-3);
    GPT_NEAR(trim[1], bp, 1e-3);
    for (int k = 0; k < 4; k++)
        GPT_NEAR(media[k], bleed[k], 1e-9);
    GPT_NEAR(media[2], (1024 + 72) / 300.0 * 72, 1e-3);
    GPT_NEAR(media[3], (512 + 72) / 300.0 * 72, 1e-3);
    GPT_CHECK(find("/GTS_PDFXVersion (PDF/X-4)") != NULL);
    GPT_CHECK(find("/Trapped /False") != NULL);
    GPT_CHECK(find("/S /GTS_PDFX /OutputConditionIdentifier (Indigo on alu)") != NULL);
    GPT_CHECK(find("<pdfxid:GTS_PDFXVersion>PDF/X-4</pdfxid:GTS_PDFXVersion>") != NULL);
    GPT_CHECK(find("<pdf:Trapped>False</pdf:Trapped>") != NULL);
    GPT_CHECK(find("<rdf:li xml:lang=\"x-default\">City (test)</rdf:li>") != NULL);
    GPT_CHECK(find("/Title (City \\(test\\))") != NULL);
    const char *doc = find("<xmpMM:DocumentID>uuid:");
    const char *inst = find("<xmpMM:InstanceID>uuid:");
    GPT_CHECK(doc && inst && strncmp(doc + 23, inst + 23, 36) != 0);
    GPT_CHECK(find("/Subtype /NChannel") != NULL);
    GPT_CHECK(find("[/DeviceN [/Cyan /Magenta /Yellow /Black /White] /DeviceCMYK") != NULL);
    /* the trailer's ID is the document id's bytes */
    if (doc) {
        char hex[33] = "";
        for (int i = 0, j = 0; i < 32; j++)
            if (doc[23 + j] != '-')
                hex[i++] = (char)(doc[23 + j] >= 'a' ? doc[23 + j] - 32 : doc[23 + j]);
        char want[64];
        snprintf(want, sizeof want, "/ID [<%s>", hex);
        GPT_CHECK_MSG(find(want) != NULL, "no %s", want);
    }
    /* the output intent's profile is the press profile byte for byte */
    const char *dest = find("/DestOutputProfile ");
    int obj = 0;
    GPT_REQUIRE(dest && sscanf(dest, "/DestOutputProfile %d 0 R", &obj) == 1);
    const char *icc = gpt_tmp("intent.icc");
    GPT_CHECK(sh("qpdf --show-object=%d --filtered-stream-data '%s' > '%s'", obj, pdf, icc) == 0);
    GPT_CHECK_MSG(sh("cmp '%s' '%s'", icc, PRESS) == 0, "%s", out_text);
    free(text);
    pdf_text = NULL;
    /* the same boxes as pikepdf reads them */
    json_object *f = pikepdf_facts(pdf);
    const char *keys[3] = {"media", "bleed", "trim"};
    double want[3][4] = {{0, 0, media[2], media[3]},
                         {0, 0, media[2], media[3]},
                         {bp, bp, bp + 1024 / 300.0 * 72, bp + 512 / 300.0 * 72}};
    for (int b = 0; b < 3; b++) {
        json_object *a;
        GPT_REQUIRE(json_object_object_get_ex(f, keys[b], &a) && json_object_array_length(a) == 4);
        for (size_t k = 0; k < 4; k++)
            GPT_NEAR(json_object_get_double(json_object_array_get_idx(a, k)), want[b][k], 1e-3);
    }
    json_object_put(f);
    GPT_CHECK(sh("qpdf --check '%s'", pdf) == 0);
    GPT_CHECK(sh("pdfimages -list '%s'", pdf) == 0);
    GPT_CHECK_MSG(strstr(out_text, " 1096   584  devn    5   8") != NULL, "%s", out_text);
    /* the report has the transform's parameters */
    json_object *r = json_object_from_file(gpt_tmp("job-pdf.json"));
    GPT_REQUIRE(r != NULL);
    json_object *tr, *v;
    GPT_REQUIRE(json_object_object_get_ex(r, "transform", &tr));
    GPT_CHECK(json_object_object_get_ex(tr, "intent", &v) && json_object_get_int(v) == 1);
    GPT_CHECK(json_object_object_get_ex(tr, "black_point_compensation", &v) &&
              json_object_get_boolean(v));
    GPT_CHECK(json_object_object_get_ex(tr, "press_profile", &v) &&
              strcmp(json_object_get_string(v), PRESS) == 0);
    GPT_CHECK(json_object_object_get_ex(tr, "press_profile_is_stand_in", &v) &&
              json_object_get_boolean(v));
    json_object_put(r);
}

GP_TEST(spot_names_silver_and_16_bits)
{
    need_tool("gs", "ghostscript");
    need_tool("qpdf", "qpdf");
    need_tool("pdfimages", "poppler-utils");
    /* The real print's inks with every white level 0-255 in it: a ramp along the rows. */
    const char *real = sep_real_print(NULL);
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m;
    GPT_OK(gp_inkmap_read(ctx, real, &m));
    int32_t mw = gp_inkmap_width(m), mh = gp_inkmap_height(m);
    for (int32_t y = 0; y < mh; y++)
        for (int32_t x = 0; x < mw; x++)
            gp_inkmap_data(m)[((size_t)y * (size_t)mw + (size_t)x) * 4 + 3] =
                (uint8_t)((x + y) % 256);
    const char *inks = gpt_tmp("ramp-inks.tif");
    GPT_OK(gp_inkmap_write(ctx, m, inks));
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
    sep_tiff map;
    sep_tiff_read(inks, &map);
    size_t n = (size_t)map.width * map.height;
    char prefix[1100];

    /* a renamed white: its own plate under that name */
    const char *pdf = gpt_tmp("named.pdf");
    cli_ok("separate '%s' -o '%s' --quiet --white-name 'Opaque White' --white-alternate "
           "10,0,0,5",
           inks, pdf);
    snprintf(prefix, sizeof prefix, "%s/named", gpt_tmpdir());
    tiffsep(pdf, prefix, 700);
    char plate[1200];
    snprintf(plate, sizeof plate, "%s1(Opaque White).tif", prefix);
    GPT_REQUIRE(gpt_file_exists(plate));
    sep_tiff p;
    sep_tiff_read(plate, &p);
    int worst = 0;
    for (size_t i = 0; i < n; i++)
        worst = abs((int)p.px[i] - (255 - (int)map.px[i * 4 + 3])) > worst
                    ? abs((int)p.px[i] - (255 - (int)map.px[i * 4 + 3]))
                    : worst;
    GPT_CHECK_MSG(worst <= 1, "renamed white plate differs by %d", worst);
    sep_tiff_free(&p);

    /* the Color-Logic form: a CL 4713 SILVER plate holding 1 - white */
    pdf = gpt_tmp("silver.pdf");
    cli_ok("separate '%s' -o '%s' --quiet --silver", inks, pdf);
    uint8_t *text = sep_slurp(pdf, &pdf_size);
    pdf_text = (const char *)text;
    GPT_CHECK(find("/CL#204713#20SILVER") != NULL);
    free(text);
    pdf_text = NULL;
    snprintf(prefix, sizeof prefix, "%s/silver", gpt_tmpdir());
    tiffsep(pdf, prefix, 700);
    snprintf(plate, sizeof plate, "%s1(CL 4713 SILVER).tif", prefix);
    GPT_REQUIRE(gpt_file_exists(plate));
    sep_tiff_read(plate, &p);
    worst = 0;
    for (size_t i = 0; i < n; i++) {
        int d = abs((int)p.px[i] - (int)map.px[i * 4 + 3]); /* 255 - (255 - w) */
        worst = d > worst ? d : worst;
    }
    GPT_CHECK_MSG(worst <= 1, "silver plate differs from 1 - white by %d", worst);
    sep_tiff_free(&p);

    /* 16 bits: a valid file whose plates match the 16-bit TIFF to one 8-bit level */
    pdf = gpt_tmp("deep.pdf");
    const char *tif = gpt_tmp("deep.tif");
    cli_ok("separate '%s' -o '%s' --quiet --bits 16", inks, pdf);
    cli_ok("separate '%s' -o '%s' --quiet --bits 16", inks, tif);
    GPT_CHECK(sh("qpdf --check '%s'", pdf) == 0);
    GPT_CHECK(sh("pdfimages -list '%s'", pdf) == 0);
    GPT_CHECK_MSG(strstr(out_text, " 1024   512  devn    5  16") != NULL, "%s", out_text);
    snprintf(prefix, sizeof prefix, "%s/deep", gpt_tmpdir());
    tiffsep(pdf, prefix, 700);
    sep_tiff t;
    sep_tiff_read(tif, &t);
    GPT_REQUIRE(t.bits == 16 && t.spp == 5);
    snprintf(plate, sizeof plate, "%s1(Cyan).tif", prefix);
    sep_tiff_read(plate, &p);
    worst = 0;
    for (size_t i = 0; i < n; i++) {
        int d = abs((255 - (int)p.px[i]) * 257 - (int)t.px[i * 5]);
        worst = d > worst ? d : worst;
    }
    GPT_CHECK_MSG(worst <= 257 + 128, "16-bit cyan plate differs by %d / 65535", worst);
    sep_tiff_free(&p);
    sep_tiff_free(&t);
    sep_tiff_free(&map);
}

/* A failing run: exit 2, one line naming `culprit`, no output and no temporary left. */
static void
check_refused(const char *args, const char *culprit, const char *reason)
{
    int before = gpt_dir_count(gpt_tmpdir());
    int rc = gpt_cli(args);
    const char *err = gpt_cli_stderr();
    GPT_CHECK_MSG(rc == 2, "glossprint %s: exit %d (%s)", args, rc, err);
    GPT_CHECK_MSG(strstr(err, culprit) != NULL, "'%s' does not name %s", err, culprit);
    GPT_CHECK_MSG(strstr(err, reason) != NULL, "'%s' does not say '%s'", err, reason);
    size_t len = strlen(err);
    GPT_CHECK_MSG(len > 0 && strchr(err, '\n') == err + len - 1, "not one line: %s", err);
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == before);
}

GP_TEST(bad_input_is_refused)
{
    if (!gpt_file_exists(PRESS))
        gpt_skip(PRESS " is missing (apt-get install libgs-common)");
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, 16, 8, &m));
    for (size_t i = 0; i < 16 * 8 * 4; i++)
        gp_inkmap_data(m)[i] = (uint8_t)(i * 7);
    const char *inks = tmp_path("inks.tif");
    GPT_OK(gp_inkmap_write(ctx, m, inks));
    size_t inks_size = 0;
    uint8_t *inks_before = sep_slurp(inks, &inks_size);
    /* an RGB profile where the press's CMYK belongs, written by Little CMS */
    const char *srgb = tmp_path("srgb.icc");
    cmsHPROFILE h = cmsCreate_sRGBProfile();
    GPT_REQUIRE(h && cmsSaveProfileToFile(h, srgb));
    cmsCloseProfile(h);
    const char *junk = tmp_path("junk.icc");
    char garbage[600];
    for (size_t i = 0; i < sizeof garbage; i++)
        garbage[i] = (char)(i * 31 + 7);
    gpt_write_file(junk, garbage, sizeof garbage);
    /* a real profile cut short */
    size_t press_size;
    uint8_t *press = sep_slurp(PRESS, &press_size);
    GPT_REQUIRE(press && press_size > 4096);
    const char *cut = tmp_path("cut.icc");
    gpt_write_file(cut, press, 4096);
    free(press);
    /* an ink map without white: three samples */
    const char *rgb = tmp_path("rgb.tif");
    gp__tiff_layout layout = {16, 8, 3, 8, 0};
    uint8_t px[16 * 8 * 3] = {0};
    GPT_OK(gp__tiff_write(ctx, rgb, rgb, &layout, px));
    /* a real ink map cut in half: its strips end early */
    gp_inkmap *big;
    GPT_OK(gp_inkmap_create(ctx, 300, 200, &big));
    for (size_t i = 0; i < 300 * 200 * 4; i++)
        gp_inkmap_data(big)[i] = (uint8_t)((i * 2654435761u) >> 13);
    const char *whole = tmp_path("whole.tif");
    GPT_OK(gp_inkmap_write(ctx, big, whole));
    gp_inkmap_destroy(big);
    size_t whole_size;
    uint8_t *bytes = sep_slurp(whole, &whole_size);
    GPT_REQUIRE(bytes && whole_size > 1000);
    const char *halved = tmp_path("halved.tif");
    gpt_write_file(halved, bytes, whole_size / 2);
    free(bytes);
    remove(whole);
    const char *notiff = tmp_path("not.tif");
    gpt_write_file(notiff, "hello, not a TIFF", 17);

    const char *job = tmp_path("job.pdf");
    char args[4096];
    snprintf(args, sizeof args, "separate '%s' -o '%s' --press-profile '%s'", inks, job, srgb);
    check_refused(args, srgb, "must be CMYK");
    snprintf(args, sizeof args, "separate '%s' -o '%s' --ink-profile '%s'", inks, job, PRESS);
    check_refused(args, PRESS, "must be RGB");
    snprintf(args, sizeof args, "separate '%s' -o '%s' --press-profile '%s'", inks, job, junk);
    check_refused(args, junk, "ICC");
    snprintf(args, sizeof args, "separate '%s' -o '%s' --press-profile '%s'", inks, job, cut);
    check_refused(args, cut, "ICC");
    snprintf(args, sizeof args, "separate '%s' -o '%s'", rgb, job);
    check_refused(args, rgb, "without white");
    snprintf(args, sizeof args, "separate '%s' -o '%s'", halved, job);
    check_refused(args, halved, "TIFF");
    snprintf(args, sizeof args, "separate '%s' -o '%s'", notiff, tmp_path("job.tif"));
    check_refused(args, notiff, "TIFF");
    GPT_CHECK(!gpt_file_exists(job));
    /* the input is untouched */
    size_t after_size;
    uint8_t *inks_after = sep_slurp(inks, &after_size);
    GPT_CHECK(inks_after && after_size == inks_size &&
              memcmp(inks_before, inks_after, inks_size) == 0);
    free(inks_before);
    free(inks_after);
    /* usage errors: exit 1 */
    snprintf(args, sizeof args, "separate '%s' -o '%s'", inks, tmp_path("job.png"));
    GPT_CHECK(gpt_cli(args) == 1);
    snprintf(args, sizeof args, "separate '%s' -o '%s'", inks, inks);
    GPT_CHECK(gpt_cli(args) == 1);
    snprintf(args, sizeof args, "separate '%s' -o '%s' --tac 50", inks, job);
    GPT_CHECK(gpt_cli(args) == 1);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

/* A white named All or None (reserved by PDF: every plate, no plate) or after
 * a process colorant (a second Cyan in the DeviceN array) is a usage error, exit 1, one line
 * naming the name, and nothing is written, for the PDF and the TIFF alike. */
GP_TEST(white_name_reserved_or_process_is_refused)
{
    const char *inks = pattern_inks("inks.tif", 8, 4, 11u);
    const char *names[] = {"All", "None", "Cyan", "Magenta", "Yellow", "Black", "black", "NONE"};
    const char *jobs[] = {"job.pdf", "job.tif"};
    char args[4096];
    for (size_t j = 0; j < 2; j++)
        for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
            const char *job = tmp_path(jobs[j]);
            snprintf(args, sizeof args, "separate '%s' -o '%s' --quiet --white-name '%s'", inks,
                     job, names[i]);
            int before = gpt_dir_count(gpt_tmpdir());
            int rc = gpt_cli(args);
            const char *err = gpt_cli_stderr();
            char quoted[64];
            snprintf(quoted, sizeof quoted, "'%s'", names[i]);
            GPT_CHECK_MSG(rc == 1, "glossprint %s: exit %d (%s)", args, rc, err);
            GPT_CHECK_MSG(strstr(err, quoted) && strstr(err, job), "'%s' does not name %s", err,
                          quoted);
            size_t len = strlen(err);
            GPT_CHECK_MSG(len > 0 && strchr(err, '\n') == err + len - 1, "not one line: %s", err);
            GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == before);
            GPT_CHECK(!gpt_file_exists(job));
        }
    /* a name that only contains one of them is a name of its own */
    cli_ok("separate '%s' -o '%s' --quiet --white-name 'Cyan White'", inks, tmp_path("ok.pdf"));
}

/* A 788,000-pixel-square page (--bleed-mm 100 at
 * --dpi 100000) is past the context's pixel limit, exit 2, and a 256-pixel map at --dpi 1
 * (18,432 units) is past PDF's 14,400, exit 1; both at once, with one line and no file. */
GP_TEST(page_past_the_pdf_or_pixel_limits_is_refused_at_once)
{
    const char *inks = pattern_inks("inks.tif", 256, 8, 13u);
    const char *job = tmp_path("job.pdf");
    const char *opts[2] = {"--bleed-mm 100 --dpi 100000", "--dpi 1"};
    const int want[2] = {2, 1};
    const char *says[2] = {"pixels", "14400 units"};
    char args[4096];
    for (int k = 0; k < 2; k++) {
        snprintf(args, sizeof args, "separate '%s' -o '%s' --quiet %s", inks, job, opts[k]);
        int before = gpt_dir_count(gpt_tmpdir());
        int rc = gpt_cli_timed(60, args);
        const char *err = gpt_cli_stderr();
        GPT_CHECK_MSG(rc == want[k], "glossprint %s: exit %d (%s)", args, rc, err);
        GPT_CHECK_MSG(strstr(err, job) && strstr(err, says[k]), "'%s' does not say %s", err,
                      says[k]);
        GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == before);
        GPT_CHECK(!gpt_file_exists(job));
    }
}

/* An RGB ink profile with a damaged tone curve opens, but Little CMS cannot
 * link it: the message names the ink profile, not the press profile. */
GP_TEST(damaged_ink_profile_is_blamed)
{
    const char *inks = pattern_inks("inks.tif", 8, 4, 0u);
    /* sRGB from Little CMS, the type of its rTRC tag overwritten */
    cmsHPROFILE h = cmsCreate_sRGBProfile();
    cmsUInt32Number size = 0;
    GPT_REQUIRE(h && cmsSaveProfileToMem(h, NULL, &size) && size > 200);
    uint8_t *icc = malloc(size);
    GPT_REQUIRE(icc && cmsSaveProfileToMem(h, icc, &size));
    cmsCloseProfile(h);
    uint32_t tags =
        (uint32_t)icc[128] << 24 | (uint32_t)icc[129] << 16 | (uint32_t)icc[130] << 8 | icc[131];
    bool hit = false;
    for (uint32_t t = 0; t < tags && 132 + 12 * (t + 1) <= size; t++) {
        const uint8_t *e = icc + 132 + 12 * t;
        if (memcmp(e, "rTRC", 4) != 0)
            continue;
        uint32_t at = (uint32_t)e[4] << 24 | (uint32_t)e[5] << 16 | (uint32_t)e[6] << 8 | e[7];
        GPT_REQUIRE(at + 4 <= size);
        memset(icc + at, 0xff, 4);
        hit = true;
    }
    GPT_REQUIRE(hit);
    const char *bad = tmp_path("bad-rgb.icc");
    gpt_write_file(bad, icc, size);
    free(icc);
    char args[4096];
    snprintf(args, sizeof args, "separate '%s' -o '%s' --ink-profile '%s'", inks,
             tmp_path("job.pdf"), bad);
    int rc = gpt_cli(args);
    const char *err = gpt_cli_stderr();
    GPT_CHECK_MSG(rc == 2, "exit %d: %s", rc, err);
    GPT_CHECK_MSG(strstr(err, "bad-rgb.icc: the ink profile") != NULL && !strstr(err, PRESS), "%s",
                  err);
}

/* A press profile is embedded in the job whole, so one whose tag table points
 * past its end, or whose description cannot be read, is refused (exit 2, naming it), where it
 * was embedded silently. */
GP_TEST(press_profile_with_broken_tags_is_refused)
{
    const char *inks = pattern_inks("inks.tif", 8, 4, 0u);
    size_t size = 0;
    uint8_t *icc = sep_slurp(PRESS, &size);
    GPT_REQUIRE(icc && size > 200);
    uint32_t tags =
        (uint32_t)icc[128] << 24 | (uint32_t)icc[129] << 16 | (uint32_t)icc[130] << 8 | icc[131];
    GPT_REQUIRE(tags > 1 && 132 + 12 * (size_t)tags <= size);
    char args[4096];
    for (int k = 0; k < 2; k++) {
        uint8_t *copy = malloc(size);
        GPT_REQUIRE(copy);
        memcpy(copy, icc, size);
        bool hit = false;
        for (uint32_t t = 0; t < tags; t++) {
            uint8_t *e = copy + 132 + 12 * (size_t)t;
            uint32_t at = (uint32_t)e[4] << 24 | (uint32_t)e[5] << 16 | (uint32_t)e[6] << 8 | e[7];
            if (k == 0 && t == tags - 1) {
                /* the last tag's data moved past the end */
                uint32_t past = (uint32_t)size + 100;
                for (int i = 0; i < 4; i++)
                    e[4 + i] = (uint8_t)(past >> (24 - 8 * i));
                hit = true;
            } else if (k == 1 && memcmp(e, "desc", 4) == 0 && at + 4 <= size) {
                memset(copy + at, 0xff, 4); /* the description's type: no type at all */
                hit = true;
            }
        }
        GPT_REQUIRE(hit);
        const char *bad = tmp_path(k == 0 ? "past-end.icc" : "bad-desc.icc");
        gpt_write_file(bad, copy, size);
        free(copy);
        snprintf(args, sizeof args, "separate '%s' -o '%s' --press-profile '%s'", inks,
                 tmp_path("job.pdf"), bad);
        check_refused(args, bad, k == 0 ? "lies outside" : "description");
    }
    free(icc);
}

/* A CMYK TIFF has four samples too, but it is no ink map: separate and render
 * refuse it by its photometric interpretation. */
GP_TEST(cmyk_tiff_is_not_an_ink_map)
{
    if (!gpt_file_exists(PRESS))
        gpt_skip(PRESS " is missing (apt-get install libgs-common)");
    const char *cmyk = tmp_path("cmyk.tif");
    TIFF *tif = TIFFOpen(cmyk, "w");
    GPT_REQUIRE(tif);
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, 8u);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, 4u);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 4);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_SEPARATED);
    TIFFSetField(tif, TIFFTAG_INKSET, INKSET_CMYK);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 4u);
    uint8_t row[8 * 4];
    for (size_t i = 0; i < sizeof row; i++)
        row[i] = (uint8_t)(i * 9);
    for (uint32_t y = 0; y < 4; y++)
        GPT_REQUIRE(TIFFWriteScanline(tif, row, y, 0) == 1);
    TIFFClose(tif);
    char args[4096];
    snprintf(args, sizeof args, "separate '%s' -o '%s'", cmyk, tmp_path("job.pdf"));
    check_refused(args, cmyk, "CMYK");
    snprintf(args, sizeof args, "render '%s' -o '%s' --frame 0", cmyk, tmp_path("f.png"));
    check_refused(args, cmyk, "CMYK");
}

/* print -o X.tif --separate X.pdf puts the print's report in X.json and the job's in
 * X-pdf.json; a --report that names the job's report is refused before anything is written. */
GP_TEST(print_and_job_reports_must_differ)
{
    const char *in = gpt_data("radiance/night.hdr");
    char args[4096];
    snprintf(args, sizeof args, "print '%s' -o '%s' --report '%s' --separate '%s' --quiet", in,
             gpt_tmp("x.tif"), gpt_tmp("x-pdf.json"), gpt_tmp("x.pdf"));
    GPT_CHECK(gpt_cli(args) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "both be") != NULL);
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 0);
    snprintf(args, sizeof args, "print '%s' -o '%s' --separate '%s' --quiet", in, gpt_tmp("x.tif"),
             gpt_tmp("x.pdf"));
    GPT_CHECK_MSG(gpt_cli(args) == 0, "%s", gpt_cli_stderr());
    GPT_CHECK(gpt_file_exists(gpt_tmp("x.pdf")) && gpt_file_exists(gpt_tmp("x-pdf.json")) &&
              gpt_file_exists(gpt_tmp("x.json")));
}

/* The report's "format", or "" */
static const char *
report_format(const char *path, char *buf, size_t n)
{
    buf[0] = '\0';
    json_object *r = json_object_from_file(path), *v;
    if (r && json_object_object_get_ex(r, "format", &v))
        snprintf(buf, n, "%s", json_object_get_string(v));
    json_object_put(r);
    return buf;
}

/* The docs' own example, a PDF and a TIFF of one stem, keeps both reports; a bleed on a TIFF
 * and a print too wide for its pixels are said, with the figures. */
GP_TEST(same_stem_jobs_keep_their_reports_and_traps_are_said)
{
    if (!gpt_file_exists(PRESS))
        gpt_skip(PRESS " is missing (apt-get install libgs-common)");
    const char *inks = sep_real_print(NULL);
    cli_ok("separate '%s' -o '%s' --quiet", inks, gpt_tmp("photo.pdf"));
    cli_ok("separate '%s' -o '%s' --quiet", inks, gpt_tmp("photo.tif"));
    char buf[64];
    GPT_CHECK(strcmp(report_format(gpt_tmp("photo-pdf.json"), buf, sizeof buf), "pdf/x-4") == 0);
    GPT_CHECK(strcmp(report_format(gpt_tmp("photo-tif.json"), buf, sizeof buf), "tiff") == 0);
    GPT_CHECK(!gpt_file_exists(gpt_tmp("photo.json")));
    /* the default 700 dpi: nothing to say */
    GPT_CHECK(strstr(gpt_cli_stderr(), "warning") == NULL);
    /* a bleed on a TIFF: said, and none added */
    cli_ok("separate '%s' -o '%s' --bleed-mm 3", inks, gpt_tmp("photo.tif"));
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "warning") &&
                      strstr(gpt_cli_stderr(), "bleed of 3.00 mm is for a PDF"),
                  "%s", gpt_cli_stderr());
    json_object *r = json_object_from_file(gpt_tmp("photo-tif.json")), *g, *v;
    GPT_REQUIRE(r && json_object_object_get_ex(r, "geometry", &g));
    GPT_CHECK(json_object_object_get_ex(g, "bleed_mm", &v) && json_object_get_double(v) == 0);
    json_object_put(r);
    sep_tiff t;
    sep_tiff_read(gpt_tmp("photo.tif"), &t);
    GPT_CHECK(t.width == 1024 && t.height == 512);
    sep_tiff_free(&t);
    /* 1024 pixels over 200 mm: 130 dpi, under the press's 300 */
    cli_ok("separate '%s' -o '%s' --width-mm 200", inks, gpt_tmp("photo.pdf"));
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "is 130 dpi, below the 300 dpi") &&
                      strstr(gpt_cli_stderr(), "86.7 mm"),
                  "%s", gpt_cli_stderr());
    cli_ok("separate '%s' -o '%s' --dpi 300", inks, gpt_tmp("photo.pdf"));
    GPT_CHECK(strstr(gpt_cli_stderr(), "dpi, below") == NULL);
}

/* What docs/press.md says of ImageMagick: both TIFF forms open as CMYK plus an alpha channel,
 * the white taken for opacity. */
GP_TEST(imagemagick_takes_the_white_for_alpha)
{
    need_tool("identify", "imagemagick");
    const char *inks = sep_real_print(NULL);
    const char *forms[2] = {"photoshop", "multiink"};
    for (int f = 0; f < 2; f++) {
        const char *tif = tmp_path("form.tif");
        cli_ok("separate '%s' -o '%s' --quiet --tiff %s", inks, tif, forms[f]);
        GPT_CHECK(sh("identify -format '%%[channels] %%A\\n' '%s' 2>/dev/null", tif) == 0);
        GPT_CHECK_MSG(strncmp(out_text, "cmyka True", 10) == 0, "%s: %s", forms[f], out_text);
    }
}

/* Separate X.tif -o X.pdf would replace the print's X.json with its own:
 * refused as print --separate refuses it, the print's report untouched. */
GP_TEST(separate_keeps_the_print_report)
{
    const char *in = gpt_data("radiance/night.hdr");
    char args[4096];
    snprintf(args, sizeof args, "print '%s' -o '%s' --frames 4 --iterations 1 --quiet", in,
             gpt_tmp("x.tif"));
    GPT_REQUIRE(gpt_cli(args) == 0);
    struct stat before, after;
    GPT_REQUIRE(stat(gpt_tmp("x.json"), &before) == 0);
    /* the job's report named as the print's: refused, nothing written */
    snprintf(args, sizeof args, "separate '%s' -o '%s' --report '%s' --quiet", gpt_tmp("x.tif"),
             gpt_tmp("x.pdf"), gpt_tmp("x.json"));
    GPT_CHECK(gpt_cli(args) == 1);
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "ink map's report") != NULL, "%s", gpt_cli_stderr());
    GPT_CHECK(!gpt_file_exists(gpt_tmp("x.pdf")));
    GPT_CHECK(stat(gpt_tmp("x.json"), &after) == 0 && after.st_ino == before.st_ino &&
              after.st_mtim.tv_nsec == before.st_mtim.tv_nsec);
    /* by default the job's report is x-pdf.json: the print's stays */
    snprintf(args, sizeof args, "separate '%s' -o '%s' --quiet", gpt_tmp("x.tif"),
             gpt_tmp("x.pdf"));
    GPT_CHECK_MSG(gpt_cli(args) == 0, "%s", gpt_cli_stderr());
    GPT_CHECK(gpt_file_exists(gpt_tmp("x.pdf")) && gpt_file_exists(gpt_tmp("x-pdf.json")));
    GPT_CHECK(stat(gpt_tmp("x.json"), &after) == 0 && after.st_ino == before.st_ino &&
              after.st_mtim.tv_nsec == before.st_mtim.tv_nsec);
    /* render still reads the pair */
    snprintf(args, sizeof args, "render '%s' -o '%s' --quiet", gpt_tmp("x.tif"),
             gpt_tmp("f%d.png"));
    GPT_CHECK_MSG(gpt_cli(args) == 0, "%s", gpt_cli_stderr());
}

/* Reads an 8-bit RGB PNG with libpng's simplified reader; free() the pixels. */
static uint8_t *
read_png_rgb(const char *path, uint32_t *w, uint32_t *h)
{
    png_image image;
    memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    GPT_REQUIRE(png_image_begin_read_from_file(&image, path));
    GPT_CHECK(!(image.format & PNG_FORMAT_FLAG_LINEAR) && !(image.format & PNG_FORMAT_FLAG_ALPHA));
    *w = image.width;
    *h = image.height;
    image.format = PNG_FORMAT_RGB;
    uint8_t *px = malloc(PNG_IMAGE_SIZE(image));
    GPT_REQUIRE(px != NULL);
    GPT_REQUIRE(png_image_finish_read(&image, NULL, px, 0, NULL));
    return px;
}

/* IEC 61966-2-1, in double precision (the proof's own table is made in float). */
static double
srgb_to_linear(double v)
{
    return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

static double
linear_to_srgb(double l)
{
    return l <= 0.0031308 ? l * 12.92 : 1.055 * pow(l, 1 / 2.4) - 0.055;
}

/* The proof of `inks` made with `args`, against the proof as docs/press.md states it, computed
 * here: the CMYK of the job's TIFF taken to sRGB by tificc with `tificc_intent` (no black-point
 * compensation), each colour level v then laid over the base b = w + (1 - w) * 0.2 (w the
 * white's coverage): encode(decode(v) * b). The PDF job's proof must be the same. Returns the
 * largest difference; *bare and *covered get the mean green level where the white is none and
 * full (-1 where no pixel is). */
static int
proof_against_tificc(const char *inks, const char *args, int tificc_intent, double *bare,
                     double *covered)
{
    const char *tif = tmp_path("job.tif"), *pdf = tmp_path("job.pdf");
    const char *proof_tif = tmp_path("proof-tif.png"), *proof_pdf = tmp_path("proof-pdf.png");
    cli_ok("separate '%s' -o '%s' --quiet --proof '%s' %s", inks, tif, proof_tif, args);
    cli_ok("separate '%s' -o '%s' --quiet --proof '%s' %s", inks, pdf, proof_pdf, args);
    /* the report says how the proof was made */
    json_object *r = json_object_from_file(gpt_tmp("job-tif.json")), *pr, *jv;
    GPT_REQUIRE(r != NULL);
    GPT_REQUIRE(json_object_object_get_ex(r, "proof", &pr));
    GPT_CHECK(jstr(pr, "path") && strcmp(jstr(pr, "path"), proof_tif) == 0);
    GPT_CHECK(json_object_object_get_ex(pr, "intent", &jv) &&
              json_object_get_int(jv) == tificc_intent);
    GPT_CHECK(json_object_object_get_ex(pr, "metal", &jv) && json_object_get_double(jv) == 0.2);
    json_object_put(r);
    const char *ref_path = tmp_path("tificc-srgb.tif");
    GPT_CHECK_MSG(
        sh("tificc -t%d -i'%s' -o'*sRGB' '%s' '%s'", tificc_intent, PRESS, tif, ref_path) == 0,
        "tificc: %s", out_text);
    sep_tiff ref, map;
    sep_tiff_read(ref_path, &ref);
    sep_tiff_read(inks, &map);
    GPT_REQUIRE(ref.bits == 8 && ref.spp >= 3 && ref.photometric == PHOTOMETRIC_RGB);
    GPT_REQUIRE(ref.width == map.width && ref.height == map.height);
    uint32_t w, h, w2, h2;
    uint8_t *ours = read_png_rgb(proof_tif, &w, &h);
    uint8_t *ours_pdf = read_png_rgb(proof_pdf, &w2, &h2);
    GPT_REQUIRE(w == ref.width && h == ref.height && w2 == w && h2 == h);
    size_t n = (size_t)w * h;
    GPT_CHECK(memcmp(ours, ours_pdf, n * 3) == 0); /* the same proof for either job */
    int worst = 0;
    long differing = 0, n_bare = 0, n_covered = 0;
    double sum_bare = 0, sum_covered = 0;
    for (size_t i = 0; i < n; i++) {
        double cover = map.px[i * 4 + 3] / 255.0, base = cover + (1 - cover) * 0.2;
        for (int k = 0; k < 3; k++) {
            double v = ref.px[i * ref.spp + (size_t)k] / 255.0;
            int want = (int)lround(linear_to_srgb(srgb_to_linear(v) * base) * 255);
            int d = abs((int)ours[i * 3 + (size_t)k] - want);
            worst = d > worst ? d : worst;
            differing += d > 0;
        }
        if (map.px[i * 4 + 3] == 0) {
            sum_bare += ours[i * 3 + 1];
            n_bare++;
        } else if (map.px[i * 4 + 3] == 255) {
            sum_covered += ours[i * 3 + 1];
            n_covered++;
        }
    }
    *bare = n_bare ? sum_bare / (double)n_bare : -1;
    *covered = n_covered ? sum_covered / (double)n_covered : -1;
    fprintf(stderr,
            "proof %s against tificc -t%d: max difference %d, %ld samples of %zu differ; mean "
            "green %.1f over bare metal (%ld pixels), %.1f over full white (%ld)\n",
            args, tificc_intent, worst, differing, n * 3, *bare, n_bare, *covered, n_covered);
    free(ours);
    free(ours_pdf);
    sep_tiff_free(&ref);
    sep_tiff_free(&map);
    return worst;
}

/* The proof of a real print, equal within one level to tificc and the formula: the print as it
 * is, then with its white replaced by a ramp along the rows so that every coverage is tried,
 * under the default intent, absolute colorimetric (its own intent) and perceptual (relative
 * colorimetric, docs/press.md). */
GP_TEST(proof_equals_tificc_over_white_and_metal)
{
    need_tool("tificc", "liblcms2-utils");
    const char *real = sep_real_print(NULL);
    double bare, covered;
    GPT_CHECK(proof_against_tificc(real, "", 1, &bare, &covered) <= 1);
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m;
    GPT_OK(gp_inkmap_read(ctx, real, &m));
    int32_t mw = gp_inkmap_width(m), mh = gp_inkmap_height(m);
    for (int32_t y = 0; y < mh; y++)
        for (int32_t x = 0; x < mw; x++)
            gp_inkmap_data(m)[((size_t)y * (size_t)mw + (size_t)x) * 4 + 3] =
                (uint8_t)((x + 3 * y) % 256);
    const char *inks = tmp_path("ramp-inks.tif");
    GPT_OK(gp_inkmap_write(ctx, m, inks));
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
    GPT_CHECK(proof_against_tificc(inks, "", 1, &bare, &covered) <= 1);
    /* the white shows: the same photograph is far lighter where the white is full */
    GPT_CHECK(bare >= 0 && covered > bare + 40);
    GPT_CHECK(proof_against_tificc(inks, "--intent absolute", 3, &bare, &covered) <= 1);
    GPT_CHECK(proof_against_tificc(inks, "--intent perceptual", 1, &bare, &covered) <= 1);
}

/* The white shows: the same colour over full white and over bare metal, side by side. */
GP_TEST(proof_shows_the_white_over_the_metal)
{
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, 64, 16, &m));
    for (size_t i = 0; i < 64 * 16; i++) {
        uint8_t *px = gp_inkmap_data(m) + i * 4;
        px[0] = px[1] = px[2] = 255; /* no CMYK at all: the base alone */
        px[3] = i % 64 < 32 ? 0 : 255;
    }
    const char *inks = gpt_tmp("half-inks.tif");
    GPT_OK(gp_inkmap_write(ctx, m, inks));
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
    const char *proof = tmp_path("half.png");
    cli_ok("separate '%s' -o '%s' --quiet --dpi 300 --proof '%s'", inks, tmp_path("half.pdf"),
           proof);
    uint32_t w, h;
    uint8_t *px = read_png_rgb(proof, &w, &h);
    GPT_REQUIRE(w == 64 && h == 16);
    for (uint32_t y = 0; y < h; y++)
        for (int k = 0; k < 3; k++) {
            int metal = px[((size_t)y * w + 0) * 3 + (size_t)k];
            int white = px[((size_t)y * w + 63) * 3 + (size_t)k];
            /* relative colorimetric: the paper (full white) is sRGB white, the metal 0.2 of it */
            GPT_CHECK_MSG(white == 255 && metal == 124, "row %u: white %d, metal %d", y, white,
                          metal);
        }
    free(px);
}

/* A proof that cannot be written leaves neither it nor the job; a bad name is refused first. */
GP_TEST(proof_failures_leave_nothing)
{
    const char *inks = sep_real_print(NULL);
    char args[4096];
    const char *pdf = tmp_path("nojob.pdf");
    snprintf(args, sizeof args, "separate '%s' -o '%s' --proof '%s'", inks, pdf,
             tmp_path("proof.jpg"));
    GPT_CHECK(gpt_cli(args) == 1);
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "proof.jpg") && strstr(gpt_cli_stderr(), ".png"), "%s",
                  gpt_cli_stderr());
    snprintf(args, sizeof args, "separate '%s' -o '%s' --proof '%s/no/such/dir/p.png'", inks, pdf,
             gpt_tmpdir());
    int rc = gpt_cli(args);
    GPT_CHECK_MSG(rc == 3 && strstr(gpt_cli_stderr(), "p.png"), "exit %d: %s", rc,
                  gpt_cli_stderr());
    GPT_CHECK(!gpt_file_exists(pdf) && !gpt_file_exists(tmp_path("nojob-pdf.json")));
    snprintf(args, sizeof args, "separate '%s' -o '%s' --proof '%s'", inks, pdf, pdf);
    GPT_CHECK(gpt_cli(args) == 1);
    GPT_CHECK(!gpt_file_exists(pdf));
    snprintf(args, sizeof args, "separate '%s' -o '%s' --proof '%s'", inks, pdf, inks);
    GPT_CHECK(gpt_cli(args) == 1);
    GPT_CHECK(!gpt_file_exists(pdf));
}

/* print --separate JOB --proof PROOF.png writes the proof separate writes from the same map; the
 * option needs --separate. */
GP_TEST(print_separate_writes_the_same_proof)
{
    char extra[2400];
    const char *pdf = tmp_path("job.pdf"), *from_print = tmp_path("print-proof.png");
    snprintf(extra, sizeof extra, "--separate '%s' --proof '%s'", pdf, from_print);
    const char *inks = sep_real_print(extra);
    GPT_REQUIRE(gpt_file_exists(pdf) && gpt_file_exists(from_print));
    const char *from_separate = tmp_path("separate-proof.png");
    cli_ok("separate '%s' -o '%s' --quiet --proof '%s'", inks, tmp_path("again.tif"),
           from_separate);
    size_t na = 0, nb = 0;
    uint8_t *a = sep_slurp(from_print, &na), *b = sep_slurp(from_separate, &nb);
    GPT_CHECK(a && b && na == nb && na > 1000 && memcmp(a, b, na) == 0);
    free(a);
    free(b);
    char args[4096];
    snprintf(args, sizeof args, "print '%s' -o '%s' --quiet --proof '%s'",
             gpt_data("hdri/city.exr"), tmp_path("alone.tif"), tmp_path("alone.png"));
    GPT_CHECK(gpt_cli(args) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "--separate") != NULL);
    GPT_CHECK(!gpt_file_exists(tmp_path("alone.tif")) && !gpt_file_exists(tmp_path("alone.png")));
}

/* A string member of the report (`section` NULL: at the top), or "" */
static const char *
report_text(const char *path, const char *section, const char *key, char *buf, size_t n)
{
    buf[0] = '\0';
    json_object *r = json_object_from_file(path), *o = r, *v;
    if (r && section && !json_object_object_get_ex(r, section, &o))
        o = NULL;
    if (o && json_object_object_get_ex(o, key, &v))
        snprintf(buf, n, "%s", json_object_get_string(v));
    json_object_put(r);
    return buf;
}

/* Whether `json`'s digests name the job and the proof beside it. */
static bool
job_pair_matches(const char *json, const char *job, const char *proof)
{
    gp_ctx *ctx = gpt_ctx();
    char want[GP_SHA256_HEX_SIZE], got[GP_SHA256_HEX_SIZE], buf[128];
    bool ok = gp_file_sha256(ctx, job, got) == GP_OK &&
              strcmp(report_text(json, NULL, "job_sha256", buf, sizeof buf), got) == 0;
    if (ok && proof)
        ok = gp_file_sha256(ctx, proof, want) == GP_OK &&
             strcmp(report_text(json, "proof", "sha256", buf, sizeof buf), want) == 0;
    gpt_ctx_destroy(ctx);
    return ok;
}

/* Separate's report records the SHA-256 of the job and of its proof (sha256sum's), so
 * that a SIGKILL between the commit's renames, which no handler can hold, is seen: at each rename
 * but the last it leaves a job, proof and report that do not all match. A FIFO job has none. */
GP_TEST(job_report_records_the_digests)
{
    need_tool("sha256sum", "coreutils");
    need_tool("strace", "strace");
    const char *a = sep_real_print(NULL), *b = pattern_inks("b.tif", 96, 48, 7);
    const char *job = tmp_path("job.pdf"), *proof = tmp_path("job.png"),
               *json = tmp_path("job-pdf.json");
    cli_ok("separate '%s' -o '%s' --proof '%s' --quiet", a, job, proof);
    char buf[128];
    GPT_CHECK(sh("sha256sum '%s'", job) == 0);
    GPT_CHECK_MSG(strncmp(out_text, report_text(json, NULL, "job_sha256", buf, sizeof buf), 64) ==
                          0 &&
                      strlen(buf) == 64,
                  "sha256sum %.64s, report %s", out_text, buf);
    GPT_CHECK(job_pair_matches(json, job, proof));
    /* ptrace and LeakSanitizer do not mix: the traced runs go without the leak check */
    setenv("ASAN_OPTIONS", "detect_leaks=0", 1);
    /* a signal injected at a syscall comes as it is entered: SIGKILL at rename k leaves the
     * renames before it done (job, proof, report: at 2 and 3 a mixed set) */
    for (int k = 2; k <= 3; k++) {
        cli_ok("separate '%s' -o '%s' --proof '%s' --quiet", a, job, proof);
        int rc = sh("strace -f -qq -o /dev/null -e trace=rename -e "
                    "inject=rename:signal=SIGKILL:when=%d '%s' separate '%s' -o '%s' --proof '%s' "
                    "--quiet",
                    k, GP_CLI_PATH, b, job, proof);
        GPT_CHECK_MSG(rc == 128 + 9, "rename %d: exit %d", k, rc);
        GPT_CHECK_MSG(!job_pair_matches(json, job, proof), "rename %d: a mixed set looks whole", k);
        sh("rm -f '%s'/*.tmp-*", gpt_tmpdir());
    }
    cli_ok("separate '%s' -o '%s' --proof '%s' --quiet", b, job, proof);
    GPT_CHECK(job_pair_matches(json, job, proof));
    /* a job written into a FIFO: the digest of the bytes its reader got */
    const char *fifo = tmp_path("fifo-job.pdf"), *got = tmp_path("got.pdf");
    GPT_REQUIRE(mkfifo(fifo, 0644) == 0);
    GPT_CHECK(sh("'%s' separate '%s' -o '%s' --report '%s' --quiet & timeout 60 cat '%s' >'%s'; "
                 "wait $!",
                 GP_CLI_PATH, a, fifo, tmp_path("fifo.json"), fifo, got) == 0);
    GPT_CHECK(job_pair_matches(tmp_path("fifo.json"), got, NULL));
}

/* --slug puts the job's title, press profile, ink limit, white name and date
 * in a strip below the bleed. qpdf finds the file sound, Ghostscript renders it, pdftotext reads
 * the five lines back (the font is the file's own, Type 3) and places every word in the strip:
 * outside the BleedBox and the TrimBox, which stand on it. A TIFF has no slug and says so. */
GP_TEST(slug_says_the_job_outside_the_trim)
{
    need_tool("qpdf", "qpdf");
    need_tool("pdftotext", "poppler-utils");
    need_tool("gs", "ghostscript");
    const char *inks = sep_real_print(NULL), *pdf = tmp_path("slug.pdf");
    cli_ok("separate '%s' -o '%s' --quiet --dpi 100 --bleed-mm 2 --slug", inks, pdf);
    GPT_CHECK_MSG(sh("qpdf --check '%s'", pdf) == 0, "%s", out_text);
    GPT_CHECK_MSG(sh("gs -q -dNOPAUSE -dBATCH -dSAFER -sDEVICE=nullpage '%s'", pdf) == 0 &&
                      out_text[0] == 0,
                  "%s", out_text);
    char tac[64], want[256], buf[256];
    json_object *r = json_object_from_file(tmp_path("slug-pdf.json")), *o, *v;
    GPT_REQUIRE(r && json_object_object_get_ex(r, "tac", &o) &&
                json_object_object_get_ex(o, "limit_percent", &v));
    snprintf(tac, sizeof tac, "Ink limit: %.0f%% total area coverage", json_object_get_double(v));
    GPT_CHECK(json_object_object_get_ex(r, "geometry", &o) &&
              json_object_object_get_ex(o, "slug_mm", &v) &&
              fabs(json_object_get_double(v) - GP_SEPARATE_SLUG_MM) < 1e-9);
    json_object_put(r);
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    char today[32];
    strftime(today, sizeof today, "Date: %Y-%m-%d ", &tm);
    GPT_CHECK(sh("pdftotext -layout '%s' -", pdf) == 0);
    snprintf(want, sizeof want, "Press profile: %s",
             report_text(tmp_path("slug-pdf.json"), "transform", "press_profile_description", buf,
                         sizeof buf));
    const char *lines[5] = {"Job: slug.pdf", want, tac, "White: White (spot colour", today};
    for (int i = 0; i < 5; i++)
        GPT_CHECK_MSG(strstr(out_text, lines[i]), "no '%s' in: %s", lines[i], out_text);
    /* the boxes: the slug's 36 points below the BleedBox, the TrimBox inside that */
    char *text = (char *)sep_slurp(pdf, &pdf_size);
    pdf_text = text;
    GPT_REQUIRE(text);
    double media[4], bleed[4], trim[4], slug = GP_SEPARATE_SLUG_MM / 25.4 * 72;
    GPT_REQUIRE(pdf_box("/MediaBox", media) && pdf_box("/BleedBox", bleed) &&
                pdf_box("/TrimBox", trim));
    pdf_text = NULL;
    free(text);
    GPT_CHECK(media[1] == 0 && fabs(bleed[1] - slug) < 1e-3 && bleed[3] == media[3] &&
              bleed[2] == media[2] && trim[1] > bleed[1] && trim[3] < bleed[3]);
    /* every word in the strip: pdftotext -bbox measures y down from the top of the MediaBox */
    GPT_CHECK(sh("pdftotext -bbox '%s' -", pdf) == 0);
    int words = 0, inside = 0;
    for (const char *w = strstr(out_text, "<word "); w; w = strstr(w + 1, "<word ")) {
        double x0, y0, x1, y1;
        if (sscanf(w, "<word xMin=\"%lf\" yMin=\"%lf\" xMax=\"%lf\" yMax=\"%lf\"", &x0, &y0, &x1,
                   &y1) != 4)
            continue;
        words++;
        inside += y0 >= media[3] - slug - 1e-3 && y1 <= media[3] && x1 <= media[2];
    }
    GPT_CHECK_MSG(words >= 20 && inside == words, "%d words, %d in the slug", words, inside);
    /* without --slug: no text at all; a TIFF: said, and nothing added */
    cli_ok("separate '%s' -o '%s' --quiet --dpi 100", inks, pdf);
    GPT_CHECK(sh("pdftotext '%s' -", pdf) == 0);
    GPT_CHECK_MSG(strspn(out_text, " \n\f") == strlen(out_text), "%s", out_text);
    cli_ok("separate '%s' -o '%s' --slug", inks, tmp_path("slug.tif"));
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "warning") &&
                      strstr(gpt_cli_stderr(), "a slug is for a PDF"),
                  "%s", gpt_cli_stderr());
}

GP_TEST_MAIN(GPT_CASE(pdf_passes_qpdf_pdfimages_and_tiffsep), GPT_CASE(cmyk_equals_tificc),
             GPT_CASE(profile_with_only_perceptual_tables_is_used_as_lcms_does),
             GPT_CASE(pdf_states_white_first_overprint_and_registry),
             GPT_CASE(print_and_job_reports_must_differ),
             GPT_CASE(same_stem_jobs_keep_their_reports_and_traps_are_said),
             GPT_CASE(imagemagick_takes_the_white_for_alpha),
             GPT_CASE(separate_keeps_the_print_report),
             GPT_CASE(pdf_geometry_output_intent_and_metadata),
             GPT_CASE(spot_names_silver_and_16_bits), GPT_CASE(bad_input_is_refused),
             GPT_CASE(proof_equals_tificc_over_white_and_metal),
             GPT_CASE(proof_shows_the_white_over_the_metal), GPT_CASE(proof_failures_leave_nothing),
             GPT_CASE(print_separate_writes_the_same_proof),
             GPT_CASE(white_name_reserved_or_process_is_refused),
             GPT_CASE(page_past_the_pdf_or_pixel_limits_is_refused_at_once),
             GPT_CASE(damaged_ink_profile_is_blamed), GPT_CASE(cmyk_tiff_is_not_an_ink_map),
             GPT_CASE(press_profile_with_broken_tags_is_refused),
             GPT_CASE(job_report_records_the_digests), GPT_CASE(slug_says_the_job_outside_the_trim))
