/* SPDX-License-Identifier: MIT */
/*
 * The separation through the library: the TIFF forms read back by libtiff (tags, ink names,
 * Photoshop resources, polarity), the coverage limit, bad arguments, and every allocation
 * failing in turn without a leak or a file left behind.
 */
#include "septest.h"
#include "internal.h"
#include "formats/fmt_tiff.h"

#include <isa-l/igzip_lib.h>
#include <lcms2.h>
#include <zlib.h>

#define PRESS GP_SEPARATE_DEFAULT_PRESS_PROFILE

static void
need_press(void)
{
    if (!gpt_file_exists(PRESS))
        gpt_skip(PRESS " is missing (apt-get install libgs-common; scripts/install-deps.sh)");
}

/* A map with every ink level: r, g, b along x, white along y, deep shadows in one corner. */
static gp_inkmap *
test_map(gp_ctx *ctx, int32_t w, int32_t h)
{
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, w, h, &m));
    uint8_t *d = gp_inkmap_data(m);
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++) {
            uint8_t *p = d + ((size_t)y * (size_t)w + (size_t)x) * 4;
            bool dark = x < w / 4 && y < h / 4;
            p[0] = (uint8_t)(dark ? x % 8 : x * 255 / (w - 1));
            p[1] = (uint8_t)(dark ? 0 : (x * 7 + y * 3) % 256);
            p[2] = (uint8_t)(dark ? y % 4 : 255 - x * 255 / (w - 1));
            p[3] = (uint8_t)(y * 255 / (h - 1));
        }
    return m;
}

static bool
has_bytes(const uint8_t *hay, size_t n, const void *needle, size_t m)
{
    for (size_t i = 0; i + m <= n; i++)
        if (memcmp(hay + i, needle, m) == 0)
            return true;
    return false;
}

GP_TEST(tiff_forms_read_back)
{
    need_press();
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = test_map(ctx, 64, 32);
    size_t icc_size;
    uint8_t *icc = sep_slurp(PRESS, &icc_size);
    GPT_REQUIRE(icc != NULL);
    const uint8_t *inks = gp_inkmap_data_const(m);
    for (int form = 0; form < 2; form++)
        for (int bits = 8; bits <= 16; bits += 8) {
            gp_separate_config cfg = GP_SEPARATE_INIT;
            cfg.tiff_form = form ? GP_SEPARATE_TIFF_MULTIINK : GP_SEPARATE_TIFF_PHOTOSHOP;
            cfg.bits = bits;
            cfg.tiff_lzw = form; /* both compressions */
            cfg.dpi = 360;
            cfg.white_alternate[0] = 0.25;
            gp_separation_info info = GP_SEPARATION_INFO_INIT;
            const char *path = gpt_tmp("job.tif");
            GPT_OK(gp_separate_inkmap(ctx, m, path, &cfg, &info));
            sep_tiff t;
            sep_tiff_read(path, &t);
            fprintf(stderr, "form %d, %d bits: %d warnings\n", form, bits, t.warnings);
            GPT_CHECK(t.errors == 0);
            /* libtiff 4.5 counts at most four colour channels for Separated and warns about a
             * fifth ink that is not an extra sample: the TIFF 6 multi-ink form draws exactly
             * that warning, the Photoshop form none (docs/press.md). */
            if (form)
                GPT_CHECK(t.warnings == 0 ||
                          (t.warnings == 1 && strstr(t.last_warning, "Sum of Photometric")));
            else
                GPT_CHECK(t.warnings == 0);
            GPT_CHECK(t.width == 64 && t.height == 32 && t.spp == 5 && t.bits == bits);
            GPT_CHECK(t.photometric == PHOTOMETRIC_SEPARATED);
            GPT_NEAR(t.xres, 360, 1e-3);
            GPT_CHECK(t.icc_size == icc_size && t.icc && memcmp(t.icc, icc, icc_size) == 0);
            unsigned full = bits == 16 ? 65535u : 255u, scale = bits == 16 ? 257u : 1u;
            size_t n = 64 * 32, right = 0;
            for (size_t i = 0; i < n; i++) {
                unsigned w = inks[i * 4 + 3] * scale, s = t.px[i * 5 + 4];
                right += form ? s == w : s == full - w;
            }
            GPT_CHECK_MSG(right == n, "%zu of %zu white samples right", right, n);
            if (form) {
                GPT_CHECK(t.inkset == INKSET_MULTIINK && t.numberofinks == 5);
                GPT_CHECK(t.extra_count == 0);
                const char want[] = "Cyan\0Magenta\0Yellow\0Black\0White";
                GPT_CHECK(t.inknames_len == (int)sizeof want &&
                          memcmp(t.inknames, want, sizeof want) == 0);
            } else {
                GPT_CHECK(t.inkset == INKSET_CMYK);
                GPT_CHECK(t.extra_count == 1 && t.extra0 == EXTRASAMPLE_UNSPECIFIED);
                uint32_t len = 0;
                const uint8_t *names = sep_ps_resource(t.ps, t.ps_size, 1006, &len);
                GPT_CHECK(names && len == 6 && names[0] == 5 && memcmp(names + 1, "White", 5) == 0);
                const uint8_t *uni = sep_ps_resource(t.ps, t.ps_size, 1045, &len);
                GPT_CHECK(uni && len == 4 + 12 && uni[3] == 6 && uni[5] == 'W');
                const uint8_t *di = sep_ps_resource(t.ps, t.ps_size, 1077, &len);
                /* version 1, CMYK, colour (25% cyan: 65535 - 16384 = 49151), solidity 100,
                 * kind 2 (spot) */
                GPT_REQUIRE(di && len == 4 + 13);
                GPT_CHECK(di[3] == 1 && di[5] == 2);
                GPT_CHECK(((unsigned)di[6] << 8 | di[7]) == 49151);
                GPT_CHECK(((unsigned)di[8] << 8 | di[9]) == 65535);
                GPT_CHECK(di[15] == 100 && di[16] == 2);
            }
            GPT_CHECK(info.pixels == n && info.width == 64 && info.height == 32);
            GPT_NEAR(info.width_mm, 64 / 360.0 * 25.4, 1e-9);
            sep_tiff_free(&t);
        }
    free(icc);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST(coverage_limit)
{
    need_press();
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = test_map(ctx, 64, 32);
    cmsHPROFILE h = cmsOpenProfileFromFile(PRESS, "r");
    GPT_REQUIRE(h != NULL);
    double detected = cmsDetectTAC(h);
    cmsCloseProfile(h);
    const char *path = gpt_tmp("job.tif");
    gp_separate_config cfg = GP_SEPARATE_INIT;
    gp_separation_info info = GP_SEPARATION_INFO_INIT;
    GPT_OK(gp_separate_inkmap(ctx, m, path, &cfg, &info));
    GPT_NEAR(info.tac_detected_percent, detected, 1e-9);
    GPT_NEAR(info.tac_percent, detected, 1e-9);
    GPT_CHECK(detected > 200); /* so that the limit below bites on the shadows */
    GPT_CHECK(info.max_coverage_percent > 200);
    uint64_t unlimited = info.pixels_limited;
    cfg.tac_percent = 200;
    GPT_OK(gp_separate_inkmap(ctx, m, path, &cfg, &info));
    GPT_NEAR(info.tac_percent, 200, 1e-12);
    GPT_CHECK(info.pixels_limited > unlimited);
    GPT_CHECK(info.max_coverage_percent <= 200);
    sep_tiff t;
    sep_tiff_read(path, &t);
    int most = 0;
    for (size_t i = 0; i < 64 * 32; i++) {
        int sum = t.px[i * 5] + t.px[i * 5 + 1] + t.px[i * 5 + 2] + t.px[i * 5 + 3];
        most = sum > most ? sum : most;
    }
    GPT_CHECK_MSG(most <= 510, "coverage %d levels > 200%%", most);
    GPT_CHECK(most >= 505); /* the limit, not something far below it */
    sep_tiff_free(&t);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST(bad_arguments)
{
    need_press();
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = test_map(ctx, 8, 8);
    GPT_CHECK(gp_separate_inkmap(NULL, m, "x.pdf", NULL, NULL) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_separate_inkmap(ctx, NULL, "x.pdf", NULL, NULL) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_separate_file(ctx, NULL, "x.pdf", NULL, NULL) == GP_ERR_INVALID_ARG);
    const char *job = gpt_tmp("job.pdf");
    gp_separate_config cfg = GP_SEPARATE_INIT;
    cfg.size = 8;
    GPT_CHECK(gp_separate_inkmap(ctx, m, job, &cfg, NULL) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gpt_last_message(), "GP_SEPARATE_INIT") != NULL);
    GPT_CHECK(gp_separate_inkmap(ctx, m, gpt_tmp("job.png"), NULL, NULL) == GP_ERR_INVALID_ARG);
    cfg = (gp_separate_config)GP_SEPARATE_INIT;
    cfg.white_name = "a name far too long to fit in the sixty-three bytes a spot name may have";
    GPT_CHECK(gp_separate_inkmap(ctx, m, job, &cfg, NULL) == GP_ERR_INVALID_ARG);
    cfg = (gp_separate_config)GP_SEPARATE_INIT;
    cfg.bits = 12;
    GPT_CHECK(gp_separate_inkmap(ctx, m, job, &cfg, NULL) == GP_ERR_INVALID_ARG);
    cfg = (gp_separate_config)GP_SEPARATE_INIT;
    cfg.press_profile = gpt_tmp("missing.icc");
    GPT_CHECK(gp_separate_inkmap(ctx, m, job, &cfg, NULL) == GP_ERR_IO);
    GPT_CHECK(strstr(gpt_last_message(), "missing.icc: cannot open") != NULL);
    GPT_CHECK(gp_separate_file(ctx, gpt_tmp("missing.tif"), job, NULL, NULL) == GP_ERR_IO);
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 0);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

/* Every allocation of a separation fails in turn: each run reports NOMEM, leaks nothing and
 * leaves no file, until one succeeds. */
static void
fail_each_allocation(bool pdf, bool from_file)
{
    need_press();
    const char *inks = gpt_tmp("inks.tif");
    const char *job = gpt_tmp(pdf ? "job.pdf" : "job.tif");
    gp_separate_config cfg = GP_SEPARATE_INIT;
    cfg.bleed_mm = 1;
    bool done = false;
    for (long n = 1; n < 200 && !done; n++) {
        /* the map is made before failures start, in the context that is checked for leaks */
        gp_ctx *ctx = gpt_ctx();
        gp_inkmap *m = test_map(ctx, 24, 130); /* more than two strips */
        GPT_OK(gp_inkmap_write(ctx, m, inks));
        gpt_fail_allocation(n);
        gp_status st = from_file ? gp_separate_file(ctx, inks, job, &cfg, NULL)
                                 : gp_separate_inkmap(ctx, m, job, &cfg, NULL);
        gpt_fail_allocation(0);
        if (st == GP_OK) {
            done = true;
            GPT_CHECK(gpt_file_exists(job));
        } else {
            GPT_CHECK_MSG(st == GP_ERR_NOMEM, "allocation %ld: %s: %s", n, gp_status_name(st),
                          gpt_last_message());
            GPT_CHECK(!gpt_file_exists(job));
            GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 1); /* the ink map alone */
        }
        gp_inkmap_destroy(m);
        gpt_ctx_destroy(ctx);
    }
    GPT_CHECK(done);
}

GP_TEST(allocation_failures_pdf)
{
    fail_each_allocation(true, false);
    remove(gpt_tmp("job.pdf"));
    fail_each_allocation(true, true);
}

GP_TEST(allocation_failures_tiff)
{
    fail_each_allocation(false, false);
    remove(gpt_tmp("job.tif"));
    fail_each_allocation(false, true);
}

GP_TEST(pdf_is_streamed_with_bleed)
{
    need_press();
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = test_map(ctx, 40, 150);
    const char *job = gpt_tmp("job.pdf");
    gp_separate_config cfg = GP_SEPARATE_INIT;
    cfg.width_mm = 40 * 25.4 / 100;                /* 100 dpi */
    cfg.bleed_mm = 0.5;                            /* ceil(1.97) = 2 pixels */
    cfg.title = "M\xc3\xbcnchen \xf0\x9f\x8c\x87"; /* a text string beyond ASCII */
    gp_separation_info info = GP_SEPARATION_INFO_INIT;
    GPT_OK(gp_separate_inkmap(ctx, m, job, &cfg, &info));
    GPT_NEAR(info.dpi, 100, 1e-9);
    GPT_NEAR(info.bleed_mm, 2 * 25.4 / 100, 1e-9);
    size_t size;
    uint8_t *pdf = sep_slurp(job, &size);
    GPT_REQUIRE(pdf != NULL);
    GPT_CHECK(size > 1000 && memcmp(pdf, "%PDF-1.6", 8) == 0);
    const char *w = "/Width 44 /Height 154";
    GPT_CHECK(has_bytes(pdf, size, w, strlen(w)));
    GPT_CHECK(has_bytes(pdf, size, "%%EOF\n", 6));
    /* UTF-16BE with a BOM, U+1F307 as a surrogate pair; the XMP keeps the UTF-8 */
    const char *title = "/Title <FEFF004D00FC006E006300680065006E0020D83CDF07>";
    GPT_CHECK(has_bytes(pdf, size, title, strlen(title)));
    GPT_CHECK(has_bytes(pdf, size, cfg.title, strlen(cfg.title)));
    free(pdf);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST(sixteen_bit_ink_map_reads_as_eight)
{
    need_press();
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = test_map(ctx, 70, 90);
    const char *eight = gpt_tmp("eight.tif");
    GPT_OK(gp_inkmap_write(ctx, m, eight));
    /* the same map as 16-bit samples (v * 257), as other tools write ink maps */
    size_t n = 70 * 90 * 4;
    uint16_t *deep = malloc(n * sizeof *deep);
    GPT_REQUIRE(deep != NULL);
    for (size_t i = 0; i < n; i++)
        deep[i] = (uint16_t)(gp_inkmap_data_const(m)[i] * 257u);
    char sixteen[1024];
    snprintf(sixteen, sizeof sixteen, "%s", gpt_tmp("sixteen.tif"));
    gp__tiff_layout layout = {70, 90, 4, 16, 0};
    GPT_OK(gp__tiff_write(ctx, sixteen, sixteen, &layout, deep));
    free(deep);
    char a[1024], b[1024];
    snprintf(a, sizeof a, "%s", gpt_tmp("a.tif"));
    snprintf(b, sizeof b, "%s", gpt_tmp("b.tif"));
    GPT_OK(gp_separate_file(ctx, eight, a, NULL, NULL));
    GPT_OK(gp_separate_file(ctx, sixteen, b, NULL, NULL));
    sep_tiff ta, tb;
    sep_tiff_read(a, &ta);
    sep_tiff_read(b, &tb);
    GPT_CHECK(ta.width == tb.width && ta.height == tb.height && ta.spp == tb.spp);
    GPT_CHECK(memcmp(ta.px, tb.px, (size_t)ta.width * ta.height * ta.spp * sizeof *ta.px) == 0);
    sep_tiff_free(&ta);
    sep_tiff_free(&tb);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

/* What the progress callback saw: how often it ran, and whether the input was mapped. */
typedef struct map_watch {
    const char *name;
    int calls, mapped;
} map_watch;

static int
watch_maps(void *user, const char *stage, uint64_t done, uint64_t total)
{
    (void)stage;
    (void)done;
    (void)total;
    map_watch *w = user;
    w->calls++;
    FILE *fp = fopen("/proc/self/maps", "r");
    char line[4096];
    while (fp && fgets(line, sizeof line, fp))
        w->mapped += strstr(line, w->name) != NULL;
    if (fp)
        fclose(fp);
    return 0;
}

/* The ink map TIFF is read strip by strip, never mapped whole: libtiff maps a file opened "r"
 * into memory, which made a 48 MP job's resident size the input's size. */
GP_TEST(input_tiff_is_read_not_mapped)
{
    need_press();
    if (!gpt_file_exists("/proc/self/maps"))
        gpt_skip("no /proc/self/maps");
    map_watch watch = {"unmapped-inks.tif", 0, 0};
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.progress = watch_maps;
    config.progress_user = &watch;
    gp_ctx *ctx = gpt_ctx_from(&config);
    gp_inkmap *m = test_map(ctx, 256, 640);
    const char *inks = gpt_tmp("unmapped-inks.tif");
    GPT_OK(gp_inkmap_write(ctx, m, inks));
    gp_inkmap_destroy(m);
    const char *formats[2] = {"job.tif", "job.pdf"};
    for (int f = 0; f < 2; f++) {
        watch.calls = watch.mapped = 0;
        GPT_OK(gp_separate_file(ctx, inks, gpt_tmp(formats[f]), NULL, NULL));
        GPT_CHECK(watch.calls >= 1);
        GPT_CHECK_MSG(watch.mapped == 0, "%s: the input was mapped at %d of %d progress calls",
                      formats[f], watch.mapped, watch.calls);
    }
    gpt_ctx_destroy(ctx);
}

/* The PDF's image stream, and its size (the file's bytes in `file`, malloc'd). */
static const uint8_t *
image_stream(const char *path, uint8_t **file, size_t *len)
{
    size_t n = 0;
    *file = sep_slurp(path, &n);
    GPT_REQUIRE(*file != NULL);
    const char *text = (const char *)*file;
    const char *dict = NULL;
    for (size_t i = 0; i + 16 < n && !dict; i++)
        if (memcmp(text + i, "/Subtype /Image", 15) == 0)
            dict = text + i;
    GPT_REQUIRE(dict != NULL);
    const char *start = strstr(dict, "stream\n");
    GPT_REQUIRE(start != NULL);
    start += 7;
    const char *end = NULL;
    for (const char *p = start; p + 10 <= text + n && !end; p++)
        if (memcmp(p, "\nendstream", 10) == 0)
            end = p;
    GPT_REQUIRE(end != NULL);
    *len = (size_t)(end - start);
    return (const uint8_t *)start;
}

/* The image's Flate stream is made of pieces deflated on their own (each ends with a sync
 * flush, the empty stored block 00 00 ff ff) and joined into one zlib stream that inflates to
 * the samples; the same bytes on 1 and on 2 threads. */
GP_TEST(pdf_image_is_deflated_in_pieces_by_igzip)
{
    need_press();
    const int32_t w = 1000, h = 1000; /* rows of 5000 bytes: about 105 rows a piece */
    uint8_t *streams[2] = {NULL, NULL};
    size_t lens[2] = {0, 0};
    uint8_t *files[2] = {NULL, NULL};
    for (int t = 0; t < 2; t++) {
        gp_ctx_config config = GP_CTX_CONFIG_INIT;
        config.threads = t + 1;
        gp_ctx *ctx = gpt_ctx_from(&config);
        gp_inkmap *m = test_map(ctx, w, h);
        const char *pdf = gpt_tmp(t ? "two.pdf" : "one.pdf");
        GPT_OK(gp_separate_inkmap(ctx, m, pdf, NULL, NULL));
        if (t == 0) {
            /* the samples, from a TIFF of the same job whose every sample is 0 = no ink */
            gp_separate_config c = GP_SEPARATE_INIT;
            c.tiff_form = GP_SEPARATE_TIFF_MULTIINK;
            GPT_OK(gp_separate_inkmap(ctx, m, gpt_tmp("ref.tif"), &c, NULL));
        }
        streams[t] = (uint8_t *)(uintptr_t)image_stream(pdf, &files[t], &lens[t]);
        gp_inkmap_destroy(m);
        gpt_ctx_destroy(ctx);
    }
    GPT_CHECK(lens[0] == lens[1] && memcmp(streams[0], streams[1], lens[0]) == 0);
    size_t flushes = 0;
    for (size_t i = 0; i + 4 <= lens[0]; i++)
        flushes += memcmp(streams[0] + i, "\0\0\xff\xff", 4) == 0;
    fprintf(stderr, "%zu bytes, %zu sync flushes\n", lens[0], flushes);
    GPT_CHECK(flushes >= 9);
    uLongf out_len = (uLongf)w * (uLongf)h * 5;
    uint8_t *samples = malloc(out_len);
    GPT_REQUIRE(samples != NULL);
    GPT_CHECK(uncompress(samples, &out_len, streams[0], (uLong)lens[0]) == Z_OK);
    GPT_CHECK(out_len == (uLongf)w * (uLongf)h * 5);
    sep_tiff ref;
    sep_tiff_read(gpt_tmp("ref.tif"), &ref);
    size_t differ = 0;
    for (size_t i = 0; i < out_len && ref.px; i++)
        differ += samples[i] != ref.px[i];
    GPT_CHECK_MSG(differ == 0, "%zu samples differ from the TIFF's", differ);
    /* The pieces are igzip's level 1 (ISA-L, src/press/sep_flate.c), not zlib's, which took
     * the PDF job more CPU than the TIFF's libdeflate: the header says FLEVEL 0 and every
     * piece of 105 rows (512 KiB) is what igzip level 1 makes of it, started afresh and ended
     * by a sync flush. */
    GPT_CHECK(lens[0] > 8 && streams[0][0] == 0x78 && streams[0][1] == 0x01);
    size_t at = 2, piece = (size_t)w * 5 * 105;
    size_t room = piece + piece / 8 + 1024;
    uint8_t *mine = malloc(room);
    uint8_t *level_buf = malloc(ISAL_DEF_LVL1_DEFAULT);
    GPT_REQUIRE(mine != NULL && level_buf != NULL);
    size_t pieces = 0, pieces_equal = 0;
    for (size_t first = 0; first < out_len && at <= lens[0]; first += piece) {
        size_t n = out_len - first < piece ? out_len - first : piece;
        struct isal_zstream z;
        memset(&z, 0, sizeof z);
        memset(level_buf, 0, ISAL_DEF_LVL1_DEFAULT);
        isal_deflate_init(&z);
        z.level = 1;
        z.level_buf = level_buf;
        z.level_buf_size = ISAL_DEF_LVL1_DEFAULT;
        z.gzip_flag = IGZIP_DEFLATE;
        z.flush = SYNC_FLUSH;
        z.next_in = samples + first;
        z.avail_in = (uint32_t)n;
        z.next_out = mine;
        z.avail_out = (uint32_t)room;
        GPT_CHECK(isal_deflate(&z) == COMP_OK && z.avail_in == 0);
        size_t made = room - z.avail_out;
        pieces++;
        bool equal = at + made <= lens[0] && memcmp(streams[0] + at, mine, made) == 0;
        pieces_equal += equal;
        GPT_CHECK_MSG(equal, "the piece at row %zu is not igzip level 1's",
                      first / ((size_t)w * 5));
        at += made;
        if (!equal)
            break;
    }
    GPT_CHECK_MSG(pieces == 10 && pieces_equal == pieces, "%zu of %zu pieces are igzip's",
                  pieces_equal, pieces);
    free(level_buf);
    GPT_CHECK(at + 6 == lens[0]); /* the empty final block and the Adler-32 */
    free(mine);
    sep_tiff_free(&ref);
    free(samples);
    free(files[0]);
    free(files[1]);
}

/* A page past PDF's 14,400 units a side (ISO 32000-1, Annex C) and plates,
 * bleed included, past the context's limits are refused before anything is written, from a
 * file and from memory alike; a page just inside the limit is written. */
GP_TEST(page_and_plates_past_the_limits_are_refused)
{
    need_press();
    gp_ctx_config base = GP_CTX_CONFIG_INIT;
    base.max_pixels = 100000;
    gp_ctx *ctx = gpt_ctx_from(&base);
    gp_inkmap *m = test_map(ctx, 256, 8);
    const char *inks = gpt_tmp("inks.tif");
    GPT_OK(gp_inkmap_write(ctx, m, inks));
    const char *job = gpt_tmp("job.pdf");
    for (int from_file = 0; from_file < 2; from_file++) {
        /* 256 pixels at 1 dpi: 18,432 units */
        gp_separate_config cfg = GP_SEPARATE_INIT;
        cfg.dpi = 1;
        gp_status st = from_file ? gp_separate_file(ctx, inks, job, &cfg, NULL)
                                 : gp_separate_inkmap(ctx, m, job, &cfg, NULL);
        GPT_CHECK_MSG(st == GP_ERR_INVALID_ARG, "%s: %s", gp_status_name(st), gpt_last_message());
        GPT_CHECK_MSG(strstr(gpt_last_message(), "job.pdf: ") &&
                          strstr(gpt_last_message(), "14400 units"),
                      "%s", gpt_last_message());
        GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 1);
        /* a bleed of 100 mm at 700 dpi: 2757 pixels each side, 8026 x 5522 plates */
        cfg = (gp_separate_config)GP_SEPARATE_INIT;
        cfg.bleed_mm = 100;
        st = from_file ? gp_separate_file(ctx, inks, job, &cfg, NULL)
                       : gp_separate_inkmap(ctx, m, job, &cfg, NULL);
        GPT_CHECK_MSG(st == GP_ERR_LIMIT, "%s: %s", gp_status_name(st), gpt_last_message());
        GPT_CHECK_MSG(strstr(gpt_last_message(), "100000 pixels"), "%s", gpt_last_message());
        GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 1);
        /* 256 pixels at 1.28 dpi: 14,400 units, the limit itself */
        cfg = (gp_separate_config)GP_SEPARATE_INIT;
        cfg.dpi = 1.28;
        st = from_file ? gp_separate_file(ctx, inks, job, &cfg, NULL)
                       : gp_separate_inkmap(ctx, m, job, &cfg, NULL);
        GPT_CHECK_MSG(st == GP_OK, "%s: %s", gp_status_name(st), gpt_last_message());
        GPT_CHECK(remove(job) == 0);
    }
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(pdf_image_is_deflated_in_pieces_by_igzip),
             GPT_CASE(input_tiff_is_read_not_mapped), GPT_CASE(tiff_forms_read_back),
             GPT_CASE(coverage_limit), GPT_CASE(bad_arguments), GPT_CASE(allocation_failures_pdf),
             GPT_CASE(allocation_failures_tiff), GPT_CASE(pdf_is_streamed_with_bleed),
             GPT_CASE(sixteen_bit_ink_map_reads_as_eight),
             GPT_CASE(page_and_plates_past_the_limits_are_refused))
