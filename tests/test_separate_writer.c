/* SPDX-License-Identifier: MIT */
/*
 * The separation writer (gp_separation_writer_*): an ink map pushed in strips of odd heights
 * gives the file gp_separate_inkmap and gp_separate_file give, byte for byte (the PDF's dates
 * and ids aside); an aborted or unfinished writer leaves no file; a held context keeps the file
 * until it commits; bad arguments, cancellation and every allocation failing in turn.
 */
#include "septest.h"

#include <zlib.h>

#define PRESS GP_SEPARATE_DEFAULT_PRESS_PROFILE

/* Strip heights the writer is fed, in turn: one row, odd heights, and heights on both sides of
 * the 64 rows the separation converts at once. */
static const int32_t strip_heights[] = {1, 2, 63, 64, 65, 129, 7};

static void
need_press(void)
{
    if (!gpt_file_exists(PRESS))
        gpt_skip(PRESS " is missing (apt-get install libgs-common; scripts/install-deps.sh)");
}

/* A map with ramps of every ink and a corner of deep shadows, so that a coverage limit bites. */
static gp_inkmap *
ramp_map(gp_ctx *ctx, int32_t w, int32_t h)
{
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, w, h, &m));
    uint8_t *d = gp_inkmap_data(m);
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++) {
            uint8_t *p = d + ((size_t)y * (size_t)w + (size_t)x) * 4;
            bool dark = x > w * 2 / 3 && y > h / 2;
            p[0] = (uint8_t)(dark ? (x + y) % 6 : x * 255 / (w - 1));
            p[1] = (uint8_t)(dark ? y % 3 : (x * 5 + y * 11) % 256);
            p[2] = (uint8_t)(dark ? 0 : 255 - y * 255 / (h - 1));
            p[3] = (uint8_t)((x * 3 + y) % 256);
        }
    return m;
}

/* Separates `m` through the writer, fed in the strips above. */
static gp_status
write_in_strips(gp_ctx *ctx, const gp_inkmap *m, const char *path, const gp_separate_config *cfg,
                gp_separation_info *info)
{
    int32_t w = gp_inkmap_width(m), h = gp_inkmap_height(m);
    gp_separation_writer *sw = NULL;
    gp_status st = gp_separation_writer_open(ctx, path, w, h, cfg, &sw);
    if (st != GP_OK) {
        GPT_CHECK(sw == NULL);
        return st;
    }
    const uint8_t *inks = gp_inkmap_data_const(m);
    size_t k = 0;
    for (int32_t y = 0; st == GP_OK && y < h; k++) {
        int32_t rows = strip_heights[k % (sizeof strip_heights / sizeof *strip_heights)];
        rows = rows < h - y ? rows : h - y;
        st = gp_separation_writer_write(sw, rows, inks + (size_t)y * (size_t)w * 4);
        y += rows;
    }
    gp_status closed = gp_separation_writer_close(sw, st == GP_OK, info);
    return st != GP_OK ? st : closed;
}

/* Zeroes the `n` bytes after each `marker` in a file; returns how many it found. */
static int
mask_after(uint8_t *buf, size_t size, const char *marker, size_t n)
{
    size_t m = strlen(marker);
    int found = 0;
    for (size_t i = 0; i + m + n <= size; i++)
        if (memcmp(buf + i, marker, m) == 0) {
            memset(buf + i + m, '0', n);
            found++;
        }
    return found;
}

/* Masks what differs between two runs of one PDF job: the document and instance ids (XMP and
 * trailer) and the dates (XMP and Info); returns how many fields it masked. They keep their
 * lengths, so every other byte, the offsets and the image stream must still be equal. */
static int
mask_pdf_run(uint8_t *buf, size_t size)
{
    return mask_after(buf, size, "uuid:", 36) + mask_after(buf, size, "/ID [<", 67) +
           mask_after(buf, size, "<xmp:CreateDate>", 20) +
           mask_after(buf, size, "<xmp:ModifyDate>", 20) +
           mask_after(buf, size, "<xmp:MetadataDate>", 20) +
           mask_after(buf, size, "/CreationDate (", 17) + mask_after(buf, size, "/ModDate (", 17);
}

/* Compares two jobs' files byte for byte (a PDF after masking its ids and dates). */
static void
check_same_file(const char *a, const char *b, bool pdf)
{
    size_t na = 0, nb = 0;
    uint8_t *fa = sep_slurp(a, &na), *fb = sep_slurp(b, &nb);
    GPT_REQUIRE(fa && fb);
    GPT_CHECK_MSG(na == nb && na > 1000, "%s: %zu bytes, %s: %zu", a, na, b, nb);
    if (pdf) {
        /* 2 uuids, the trailer's /ID and 5 dates */
        GPT_CHECK(mask_pdf_run(fa, na) == 8);
        GPT_CHECK(mask_pdf_run(fb, nb) == 8);
    }
    size_t first = 0;
    while (first < na && first < nb && fa[first] == fb[first])
        first++;
    GPT_CHECK_MSG(na == nb && first == na, "%s and %s differ from byte %zu", a, b, first);
    free(fa);
    free(fb);
}

static void
check_same_info(const gp_separation_info *a, const gp_separation_info *b)
{
    GPT_CHECK(a->format == b->format && a->bits == b->bits);
    GPT_CHECK(a->width == b->width && a->height == b->height);
    GPT_CHECK(a->pixels == b->pixels && a->pixels == (uint64_t)a->width * (uint64_t)a->height);
    GPT_CHECK_MSG(a->pixels_limited == b->pixels_limited, "%llu vs %llu pixels limited",
                  (unsigned long long)a->pixels_limited, (unsigned long long)b->pixels_limited);
    GPT_CHECK(a->max_coverage_percent == b->max_coverage_percent);
    GPT_CHECK(a->tac_percent == b->tac_percent && a->dpi == b->dpi);
    GPT_CHECK(a->bleed_mm == b->bleed_mm);
    GPT_CHECK(strcmp(a->white_name, b->white_name) == 0);
    GPT_CHECK(strcmp(a->press_profile_id, b->press_profile_id) == 0);
    GPT_CHECK(strcmp(a->condition, b->condition) == 0);
}

/* The same map and settings through gp_separate_inkmap, gp_separate_file and the writer in
 * strips: the same file and the same counts. */
static void
check_three_ways(const gp_separate_config *cfg, const char *suffix)
{
    gp_ctx *ctx = gpt_ctx();
    /* wide enough that the threads' pieces of 4096 pixels split rows */
    gp_inkmap *m = ramp_map(ctx, 301, 340); /* the strips cycle once and more */
    char inks[1024], whole[1024], file[1024], strips[1024];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("inks.tif"));
    snprintf(whole, sizeof whole, "%s%s", gpt_tmp("whole"), suffix);
    snprintf(file, sizeof file, "%s%s", gpt_tmp("file"), suffix);
    snprintf(strips, sizeof strips, "%s%s", gpt_tmp("strips"), suffix);
    GPT_OK(gp_inkmap_write(ctx, m, inks));
    gp_separation_info iw = GP_SEPARATION_INFO_INIT, iff = GP_SEPARATION_INFO_INIT,
                       is = GP_SEPARATION_INFO_INIT;
    GPT_OK(gp_separate_inkmap(ctx, m, whole, cfg, &iw));
    GPT_OK(gp_separate_file(ctx, inks, file, cfg, &iff));
    GPT_OK(write_in_strips(ctx, m, strips, cfg, &is));
    /* the limit changed some pixels and not all, so its counts are worth comparing */
    GPT_CHECK(is.pixels_limited > 0 && is.pixels_limited < is.pixels);
    bool pdf = strcmp(suffix, ".pdf") == 0;
    check_same_file(whole, strips, pdf);
    check_same_file(file, strips, pdf);
    check_same_info(&iw, &is);
    check_same_info(&iff, &is);
    if (pdf)
        GPT_CHECK(strcmp(iw.document_id, is.document_id) != 0); /* a new id for each job */
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 4);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST(strips_give_the_same_tiff)
{
    need_press();
    gp_separate_config cfg = GP_SEPARATE_INIT;
    cfg.tac_percent = 240;
    check_three_ways(&cfg, ".tif");
    cfg.bits = 16;
    cfg.tiff_form = GP_SEPARATE_TIFF_MULTIINK;
    cfg.tiff_lzw = 1;
    cfg.silver = 1;
    check_three_ways(&cfg, ".tif");
}

GP_TEST(strips_give_the_same_pdf)
{
    need_press();
    gp_separate_config cfg = GP_SEPARATE_INIT;
    cfg.tac_percent = 240;
    cfg.dpi = 100;
    cfg.bleed_mm = 0.6; /* 3 pixels: the first and the last row repeated */
    cfg.title = "job";  /* not the file's name, which differs between the three */
    check_three_ways(&cfg, ".pdf");
    cfg.bits = 16;
    cfg.white_name = "W1";
    cfg.white_alternate[1] = 0.5;
    check_three_ways(&cfg, ".pdf");
}

/* Counts the temporary files the library reports, created and gone. */
typedef struct temp_count {
    int created, gone;
} temp_count;

static void
count_temp(void *user, const char *path, int created)
{
    (void)path;
    temp_count *t = user;
    if (created)
        t->created++;
    else
        t->gone++;
}

GP_TEST(abort_leaves_no_file)
{
    need_press();
    temp_count temps = {0, 0};
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.temp = count_temp;
    config.temp_user = &temps;
    gp_ctx *ctx = gpt_ctx_from(&config);
    gp_inkmap *m = ramp_map(ctx, 40, 100);
    const uint8_t *inks = gp_inkmap_data_const(m);
    const char *formats[2] = {"job.pdf", "job.tif"};
    for (int f = 0; f < 2; f++) {
        char job[1024];
        snprintf(job, sizeof job, "%s", gpt_tmp(formats[f]));
        /* an older job at the path stays as it was */
        gpt_write_file(job, "older job", 9);
        gp_separation_writer *w = NULL;

        /* given up half way */
        GPT_OK(gp_separation_writer_open(ctx, job, 40, 100, NULL, &w));
        GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 2); /* the job and its temporary */
        GPT_OK(gp_separation_writer_write(w, 70, inks));
        GPT_OK(gp_separation_writer_close(w, 0, NULL));
        GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 1);

        /* committed one row short: refused, and nothing replaced */
        gp_separation_info info = GP_SEPARATION_INFO_INIT;
        memset(&info, 0x5a, sizeof info);
        info.size = sizeof info;
        GPT_OK(gp_separation_writer_open(ctx, job, 40, 100, NULL, &w));
        GPT_OK(gp_separation_writer_write(w, 99, inks));
        GPT_CHECK(gp_separation_writer_close(w, 1, &info) == GP_ERR_INVALID_ARG);
        GPT_CHECK(strstr(gpt_last_message(), "job.") != NULL);
        GPT_CHECK(strstr(gpt_last_message(), "after 99 of the ink map's 100 rows") != NULL);
        GPT_CHECK(info.pixels == 0x5a5a5a5a5a5a5a5aull); /* untouched */
        GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 1);

        /* a row too many: refused, kept, and the file removed at close */
        GPT_OK(gp_separation_writer_open(ctx, job, 40, 100, NULL, &w));
        GPT_OK(gp_separation_writer_write(w, 60, inks));
        GPT_CHECK(gp_separation_writer_write(w, 41, inks) == GP_ERR_INVALID_ARG);
        GPT_CHECK(strstr(gpt_last_message(), "more rows than it has") != NULL);
        GPT_CHECK(gp_separation_writer_write(w, 40, inks) == GP_ERR_INVALID_ARG);
        GPT_CHECK(gp_separation_writer_close(w, 1, NULL) == GP_ERR_INVALID_ARG);
        GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 1);

        size_t n = 0;
        uint8_t *kept = sep_slurp(job, &n);
        GPT_CHECK(kept && n == 9 && memcmp(kept, "older job", 9) == 0);
        free(kept);
        remove(job);
    }
    GPT_CHECK(temps.created == 6 && temps.gone == 6);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST(held_context_keeps_the_file_until_commit)
{
    need_press();
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = ramp_map(ctx, 50, 90);
    char job[1024], whole[1024];
    snprintf(job, sizeof job, "%s", gpt_tmp("job.tif"));
    snprintf(whole, sizeof whole, "%s", gpt_tmp("whole.tif"));
    GPT_OK(gp_separate_inkmap(ctx, m, whole, NULL, NULL));

    gp_ctx_hold_outputs(ctx);
    gp_separation_info info = GP_SEPARATION_INFO_INIT;
    GPT_OK(write_in_strips(ctx, m, job, NULL, &info));
    GPT_CHECK(info.pixels == 50 * 90);
    GPT_CHECK(!gpt_file_exists(job));
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 2); /* whole.tif and the held temporary */
    /* held outputs are written once per run */
    gp_separation_writer *w = NULL;
    GPT_CHECK(gp_separation_writer_open(ctx, job, 50, 90, NULL, &w) == GP_ERR_INVALID_ARG);
    GPT_CHECK(w == NULL && strstr(gpt_last_message(), "written twice") != NULL);
    GPT_OK(gp_ctx_commit_outputs(ctx));
    GPT_CHECK(gpt_file_exists(job));
    check_same_file(whole, job, false);

    /* discarded with the run's other outputs */
    remove(job);
    gp_ctx_hold_outputs(ctx);
    GPT_OK(write_in_strips(ctx, m, job, NULL, NULL));
    gp_ctx_discard_outputs(ctx);
    GPT_CHECK(!gpt_file_exists(job));
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 1);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST(bad_arguments)
{
    need_press();
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.max_width = 1000;
    gp_ctx *ctx = gpt_ctx_from(&config);
    const char *job = gpt_tmp("job.pdf");
    gp_separation_writer *w = (gp_separation_writer *)&config; /* must be reset to NULL */
    GPT_CHECK(gp_separation_writer_open(NULL, job, 8, 8, NULL, &w) == GP_ERR_INVALID_ARG);
    GPT_CHECK(w == NULL);
    GPT_CHECK(gp_separation_writer_open(ctx, NULL, 8, 8, NULL, &w) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_separation_writer_open(ctx, job, 8, 8, NULL, NULL) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_separation_writer_open(ctx, job, 0, 8, NULL, &w) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gpt_last_message(), "job.pdf: an ink map of 0x8 pixels") != NULL);
    GPT_CHECK(gp_separation_writer_open(ctx, job, 8, -1, NULL, &w) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_separation_writer_open(ctx, job, 1001, 8, NULL, &w) == GP_ERR_LIMIT);
    GPT_CHECK(strstr(gpt_last_message(), "job.pdf: width 1001 exceeds the limit of 1000") != NULL);
    GPT_CHECK(gp_separation_writer_open(ctx, gpt_tmp("job.png"), 8, 8, NULL, &w) ==
              GP_ERR_INVALID_ARG);
    gp_separate_config cfg = GP_SEPARATE_INIT;
    cfg.size = 8;
    GPT_CHECK(gp_separation_writer_open(ctx, job, 8, 8, &cfg, &w) == GP_ERR_INVALID_ARG);
    cfg = (gp_separate_config)GP_SEPARATE_INIT;
    cfg.press_profile = gpt_tmp("missing.icc");
    GPT_CHECK(gp_separation_writer_open(ctx, job, 8, 8, &cfg, &w) == GP_ERR_IO);
    GPT_CHECK(strstr(gpt_last_message(), "missing.icc: cannot open") != NULL);
    GPT_CHECK(w == NULL && gpt_dir_count(gpt_tmpdir()) == 0);
    GPT_CHECK(gp_separation_writer_write(NULL, 1, (const uint8_t *)"") == GP_ERR_INVALID_ARG);
    GPT_OK(gp_separation_writer_close(NULL, 1, NULL));

    /* zero rows is nothing; negative rows and missing inks are refused */
    uint8_t inks[8 * 4] = {0};
    GPT_OK(gp_separation_writer_open(ctx, job, 8, 1, NULL, &w));
    GPT_OK(gp_separation_writer_write(w, 0, NULL));
    GPT_CHECK(gp_separation_writer_write(w, -1, inks) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gpt_last_message(), "bad arguments") != NULL);
    GPT_OK(gp_separation_writer_close(w, 0, NULL));
    GPT_OK(gp_separation_writer_open(ctx, job, 8, 1, NULL, &w));
    GPT_CHECK(gp_separation_writer_write(w, 1, NULL) == GP_ERR_INVALID_ARG);
    GPT_OK(gp_separation_writer_close(w, 0, NULL));
    GPT_OK(gp_separation_writer_open(ctx, job, 8, 1, NULL, &w));
    GPT_OK(gp_separation_writer_write(w, 1, inks));
    GPT_OK(gp_separation_writer_write(w, 0, NULL)); /* after the last row too */
    GPT_OK(gp_separation_writer_close(w, 1, NULL));
    GPT_CHECK(gpt_file_exists(job) && gpt_dir_count(gpt_tmpdir()) == 1);
    gpt_ctx_destroy(ctx);
}

/* Cancels at the second progress report. */
static int
cancel_second(void *user, const char *stage, uint64_t done, uint64_t total)
{
    (void)total;
    int *calls = user;
    GPT_CHECK(strcmp(stage, "separate") == 0 && done > 0);
    return ++*calls >= 2;
}

GP_TEST(cancelled_by_progress)
{
    need_press();
    int calls = 0;
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.progress = cancel_second;
    config.progress_user = &calls;
    gp_ctx *ctx = gpt_ctx_from(&config);
    gp_inkmap *m = ramp_map(ctx, 30, 200);
    const char *job = gpt_tmp("job.tif");
    GPT_CHECK(write_in_strips(ctx, m, job, NULL, NULL) == GP_ERR_CANCELLED);
    GPT_CHECK(calls == 2 && !gpt_file_exists(job) && gpt_dir_count(gpt_tmpdir()) == 0);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

/* Every allocation of a writer's run fails in turn: NOMEM, no leak and no file, until one run
 * succeeds. */
GP_TEST(allocation_failures)
{
    need_press();
    for (int f = 0; f < 2; f++) {
        const char *job = gpt_tmp(f ? "job.tif" : "job.pdf");
        gp_separate_config cfg = GP_SEPARATE_INIT;
        cfg.bleed_mm = 1;
        bool done = false;
        for (long n = 1; n < 200 && !done; n++) {
            gp_ctx *ctx = gpt_ctx();
            gp_inkmap *m = ramp_map(ctx, 24, 150);
            gpt_fail_allocation(n);
            gp_status st = write_in_strips(ctx, m, job, &cfg, NULL);
            gpt_fail_allocation(0);
            if (st == GP_OK) {
                done = true;
                GPT_CHECK(gpt_file_exists(job));
            } else {
                GPT_CHECK_MSG(st == GP_ERR_NOMEM, "allocation %ld: %s: %s", n, gp_status_name(st),
                              gpt_last_message());
                GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 0);
            }
            gp_inkmap_destroy(m);
            gpt_ctx_destroy(ctx);
        }
        GPT_CHECK(done);
        remove(job);
    }
}

/* The filter type of every row of an 8-bit RGB PNG (IDAT chunks joined and inflated): the
 * one type all rows share, or -1 if they differ or the file cannot be read. */
static int
png_row_filter(const char *path, uint32_t width, uint32_t height)
{
    size_t n = 0;
    uint8_t *f = sep_slurp(path, &n);
    GPT_REQUIRE(f && n > 8);
    size_t idat_n = 0;
    uint8_t *idat = malloc(n);
    GPT_REQUIRE(idat != NULL);
    for (size_t at = 8; at + 12 <= n;) {
        uint32_t len = (uint32_t)f[at] << 24 | (uint32_t)f[at + 1] << 16 |
                       (uint32_t)f[at + 2] << 8 | f[at + 3];
        if (at + 12 + len > n)
            break;
        if (memcmp(f + at + 4, "IDAT", 4) == 0) {
            memcpy(idat + idat_n, f + at + 8, len);
            idat_n += len;
        }
        at += 12 + len;
    }
    size_t row = (size_t)width * 3 + 1, raw_n = row * height;
    uint8_t *raw = malloc(raw_n);
    GPT_REQUIRE(raw != NULL);
    uLongf got = (uLongf)raw_n;
    int filter = uncompress(raw, &got, idat, (uLong)idat_n) == Z_OK && got == raw_n ? raw[0] : -1;
    for (uint32_t y = 0; filter >= 0 && y < height; y++)
        filter = raw[(size_t)y * row] == filter ? filter : -1;
    free(raw);
    free(idat);
    free(f);
    return filter;
}

/* The proof (config.proof): the same PNG whether the rows come whole, from the file or in
 * strips, and whatever the job's white form (the proof takes the white from the ink map, not
 * from the fifth sample, which silver inverts); 16-bit samples give one too.
 * Cancelled or with any allocation failing, neither the job nor the proof is left. */
GP_TEST(proof_in_strips_cancelled_and_allocations_failing)
{
    need_press();
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = ramp_map(ctx, 301, 140);
    char inks[1024], p_whole[1024], p_file[1024], p_strips[1024], p_silver[1024], p_16[1024];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("inks.tif"));
    snprintf(p_whole, sizeof p_whole, "%s", gpt_tmp("whole.png"));
    snprintf(p_file, sizeof p_file, "%s", gpt_tmp("file.png"));
    snprintf(p_strips, sizeof p_strips, "%s", gpt_tmp("strips.png"));
    snprintf(p_silver, sizeof p_silver, "%s", gpt_tmp("silver.png"));
    snprintf(p_16, sizeof p_16, "%s", gpt_tmp("sixteen.png"));
    GPT_OK(gp_inkmap_write(ctx, m, inks));
    gp_separate_config cfg = GP_SEPARATE_INIT;
    cfg.proof = p_whole;
    GPT_OK(gp_separate_inkmap(ctx, m, gpt_tmp("whole.pdf"), &cfg, NULL));
    cfg.proof = p_file;
    GPT_OK(gp_separate_file(ctx, inks, gpt_tmp("file.tif"), &cfg, NULL));
    cfg.proof = p_strips;
    GPT_OK(write_in_strips(ctx, m, gpt_tmp("strips.tif"), &cfg, NULL));
    cfg.proof = p_silver;
    cfg.silver = 1;
    cfg.tiff_form = GP_SEPARATE_TIFF_MULTIINK;
    GPT_OK(write_in_strips(ctx, m, gpt_tmp("silver.tif"), &cfg, NULL));
    cfg.proof = p_16;
    cfg.silver = 0;
    cfg.bits = 16;
    GPT_OK(write_in_strips(ctx, m, gpt_tmp("sixteen.pdf"), &cfg, NULL));
    size_t n0 = 0, n1 = 0, n2 = 0, n3 = 0, n4 = 0;
    uint8_t *a = sep_slurp(p_whole, &n0), *b = sep_slurp(p_file, &n1),
            *c = sep_slurp(p_strips, &n2), *d = sep_slurp(p_silver, &n3), *e = sep_slurp(p_16, &n4);
    GPT_REQUIRE(a && b && c && d && e && n0 > 1000);
    GPT_CHECK(n0 == n1 && memcmp(a, b, n0) == 0);
    GPT_CHECK(n0 == n2 && memcmp(a, c, n0) == 0);
    GPT_CHECK(n0 == n3 && memcmp(a, d, n0) == 0);
    GPT_CHECK(n4 > 1000 && memcmp(a, e, 8) == 0); /* a PNG too */
    /* libpng's Sub filter on every row (1), not its heuristic among all five */
    GPT_CHECK(png_row_filter(p_strips, 301, 140) == 1);
    free(a);
    free(b);
    free(c);
    free(d);
    free(e);
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 11); /* inks, 5 jobs, 5 proofs */
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);

    /* cancelled at the second progress call */
    int calls = 0;
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.progress = cancel_second;
    config.progress_user = &calls;
    ctx = gpt_ctx_from(&config);
    m = ramp_map(ctx, 30, 200);
    gp_separate_config pc = GP_SEPARATE_INIT;
    char proof[1024]; /* gpt_tmp's buffers are reused */
    snprintf(proof, sizeof proof, "%s", gpt_tmp("proof.png"));
    pc.proof = proof;
    GPT_CHECK(write_in_strips(ctx, m, gpt_tmp("job.tif"), &pc, NULL) == GP_ERR_CANCELLED);
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 11);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);

    /* every allocation failing in turn */
    bool done = false;
    for (long n = 1; n < 300 && !done; n++) {
        ctx = gpt_ctx();
        m = ramp_map(ctx, 24, 150);
        gpt_fail_allocation(n);
        gp_status st = write_in_strips(ctx, m, gpt_tmp("job.pdf"), &pc, NULL);
        gpt_fail_allocation(0);
        if (st == GP_OK) {
            done = true;
            GPT_CHECK(gpt_file_exists(gpt_tmp("job.pdf")) && gpt_file_exists(gpt_tmp("proof.png")));
        } else {
            GPT_CHECK_MSG(st == GP_ERR_NOMEM, "allocation %ld: %s: %s", n, gp_status_name(st),
                          gpt_last_message());
            GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 11);
        }
        gp_inkmap_destroy(m);
        gpt_ctx_destroy(ctx);
    }
    GPT_CHECK(done);
}

/* What the sized allocator below tracks: the bytes held now and at most. */
typedef struct held_bytes {
    size_t now, peak;
} held_bytes;

static void *
sized_alloc(void *user, size_t size)
{
    held_bytes *h = user;
    size_t *p = malloc(size + 16);
    if (!p)
        return NULL;
    p[0] = size;
    h->now += size;
    h->peak = h->now > h->peak ? h->now : h->peak;
    return (uint8_t *)p + 16;
}

static void
sized_free(void *user, void *ptr)
{
    held_bytes *h = user;
    size_t *p = (size_t *)(void *)((uint8_t *)ptr - 16);
    h->now -= p[0];
    free(p);
}

/* The most bytes the library holds while it separates a map `w` wide and `h` high, with a
 * proof, fed 64 rows at a time from one strip. */
static size_t
peak_bytes_with_proof(int32_t w, int32_t h, const uint8_t *strip)
{
    held_bytes held = {0, 0};
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.alloc = sized_alloc;
    config.free = sized_free;
    config.alloc_user = &held;
    gp_ctx *ctx = NULL;
    GPT_OK(gp_ctx_create(&config, &ctx));
    char proof[1024];
    snprintf(proof, sizeof proof, "%s", gpt_tmp("tall.png"));
    gp_separate_config cfg = GP_SEPARATE_INIT;
    cfg.proof = proof;
    gp_separation_writer *sw = NULL;
    GPT_OK(gp_separation_writer_open(ctx, gpt_tmp("tall.pdf"), w, h, &cfg, &sw));
    for (int32_t y = 0; y < h; y += 64)
        GPT_OK(gp_separation_writer_write(sw, h - y < 64 ? h - y : 64, strip));
    GPT_OK(gp_separation_writer_close(sw, 1, NULL));
    gp_ctx_destroy(ctx);
    GPT_CHECK(held.now == 0);
    return held.peak;
}

/* The job and its proof hold the same memory whatever the map's height: strips, never the
 * image (a 48 MP job with its proof peaks under 19 MiB, bench/RESULTS.md). */
GP_TEST(proof_memory_does_not_grow_with_the_height)
{
    need_press();
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = ramp_map(ctx, 2000, 64);
    size_t low = peak_bytes_with_proof(2000, 64, gp_inkmap_data_const(m));
    size_t tall = peak_bytes_with_proof(2000, 64 * 40, gp_inkmap_data_const(m));
    fprintf(stderr, "peak held: %zu bytes for 64 rows, %zu for 2560\n", low, tall);
    GPT_CHECK(tall == low);
    /* the proof's strip and table: 64 rows of 2000 sRGB pixels and 64 KiB */
    GPT_CHECK(low < 8u << 20);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(strips_give_the_same_tiff), GPT_CASE(strips_give_the_same_pdf),
             GPT_CASE(abort_leaves_no_file), GPT_CASE(held_context_keeps_the_file_until_commit),
             GPT_CASE(bad_arguments), GPT_CASE(cancelled_by_progress),
             GPT_CASE(allocation_failures),
             GPT_CASE(proof_in_strips_cancelled_and_allocations_failing),
             GPT_CASE(proof_memory_does_not_grow_with_the_height))
