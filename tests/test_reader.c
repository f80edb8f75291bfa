/* SPDX-License-Identifier: MIT */
/*
 * The row reader (src/formats/image_reader.c and the decoders' row functions): every real file of
 * the shared data read in strips of odd heights, in two passes and backwards, against gp_image_read
 * bit for bit; the orientations of Radiance files; truncated files and files cut short after
 * opening; a stream; an image in memory; bad arguments.
 */
#include "gptest.h"
#include "internal.h"
#include "image/image.h"

#include <dirent.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* Reads the whole image through the reader in strips of `strip` rows, from the top (or from
 * the bottom strip up, `backwards`), into `out`. */
static gp_status
read_strips(gp_image_reader *r, int32_t strip, bool backwards, float *out)
{
    const int32_t w = gp_image_reader_width(r), h = gp_image_reader_height(r);
    int32_t nstrips = (h + strip - 1) / strip;
    for (int32_t k = 0; k < nstrips; k++) {
        int32_t i = backwards ? nstrips - 1 - k : k;
        int32_t y0 = i * strip, n = h - y0 < strip ? h - y0 : strip;
        gp_status st = gp_image_reader_read(r, y0, n, out + (size_t)y0 * (size_t)w * 3);
        if (st != GP_OK)
            return st;
    }
    return GP_OK;
}

/* Checks that a file read in strips (three passes: 7 rows, 13 rows, 7 rows backwards) gives
 * gp_image_read's pixels and info. */
static void
check_file(gp_ctx *ctx, const char *path)
{
    gp_image *img;
    gp_status st = gp_image_read(ctx, path, &img);
    if (st != GP_OK) {
        /* Files the reader refuses are refused the same way. */
        gp_image_reader *r = NULL;
        GPT_CHECK_MSG(gp_image_reader_open(ctx, path, &r) == st, "%s: not refused alike", path);
        gp_image_reader_close(r);
        return;
    }
    gp_image_reader *r;
    GPT_OK(gp_image_reader_open(ctx, path, &r));
    const int32_t w = gp_image_width(img), h = gp_image_height(img);
    GPT_REQUIRE(gp_image_reader_width(r) == w && gp_image_reader_height(r) == h);
    size_t n = (size_t)w * (size_t)h * 3;
    float *got = malloc(n * sizeof *got);
    GPT_REQUIRE(got);
    static const struct {
        int32_t strip;
        bool backwards;
    } passes[] = {{7, false}, {13, false}, {7, true}};
    for (size_t p = 0; p < sizeof passes / sizeof passes[0]; p++) {
        memset(got, 0xff, n * sizeof *got);
        st = read_strips(r, passes[p].strip, passes[p].backwards, got);
        GPT_CHECK_MSG(st == GP_OK, "%s: pass %zu: %s", path, p, gpt_last_message());
        GPT_CHECK_MSG(memcmp(got, gp_image_pixels_const(img), n * sizeof *got) == 0,
                      "%s: pass %zu (strips of %d%s) differs from gp_image_read", path, p,
                      (int)passes[p].strip, passes[p].backwards ? ", backwards" : "");
        const gp_image_info *a = gp_image_reader_info(r), *b = gp_image_get_info(img);
        GPT_CHECK_MSG(
            a->repaired_nan == b->repaired_nan && a->repaired_posinf == b->repaired_posinf &&
                a->repaired_negative == b->repaired_negative,
            "%s: pass %zu: repairs %llu/%llu/%llu, gp_image_read %llu/%llu/%llu", path, p,
            (unsigned long long)a->repaired_nan, (unsigned long long)a->repaired_posinf,
            (unsigned long long)a->repaired_negative, (unsigned long long)b->repaired_nan,
            (unsigned long long)b->repaired_posinf, (unsigned long long)b->repaired_negative);
        GPT_CHECK_MSG(a->format == b->format && strcmp(a->channels, b->channels) == 0 &&
                          strcmp(a->pixel_type, b->pixel_type) == 0 &&
                          strcmp(a->compression, b->compression) == 0 &&
                          strcmp(a->note, b->note) == 0 &&
                          a->has_chromaticities == b->has_chromaticities,
                      "%s: info differs (%s %s %s '%s')", path, a->channels, a->pixel_type,
                      a->compression, a->note);
    }
    free(got);
    gp_image_reader_close(r);
    gp_image_destroy(img);
}

/* Every regular file of a shared data folder whose name ends in `suffix` ("" for any). */
static int
check_folder(gp_ctx *ctx, const char *folder, const char *suffix)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", gpt_data(folder));
    DIR *d = opendir(dir);
    GPT_REQUIRE(d);
    int count = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name), sl = strlen(suffix);
        if (e->d_name[0] == '.' || len < sl || strcmp(e->d_name + len - sl, suffix) != 0 ||
            strstr(e->d_name, ".rst") || strstr(e->d_name, ".txt") ||
            strcmp(e->d_name, "LICENSE") == 0)
            continue;
        char path[8192];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        check_file(ctx, path);
        count++;
    }
    closedir(d);
    return count;
}

GP_TEST(real_files_in_strips)
{
    gp_ctx *ctx = gpt_ctx();
    int n = check_folder(ctx, "hdri", ".exr") + check_folder(ctx, "radiance", "") +
            check_folder(ctx, "openexr-images/ScanLines", ".exr") +
            check_folder(ctx, "openexr-images/Chromaticities", ".exr") +
            check_folder(ctx, "openexr-images/TestImages", ".exr");
    GPT_CHECK_MSG(n >= 25, "only %d files found", n);
    gpt_ctx_destroy(ctx);
}

/* A small image with every kind of value the repair meets, including +Inf. */
static gp_image *
test_image(gp_ctx *ctx, int32_t w, int32_t h)
{
    gp_image *img;
    GPT_OK(gp_image_create(ctx, w, h, &img));
    float *p = gp_image_pixels(img);
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++)
            for (int c = 0; c < 3; c++)
                p[((size_t)y * (size_t)w + (size_t)x) * 3 + (size_t)c] =
                    (float)(0.01 + 0.5 * (x % 17) + 0.25 * (y % 29) + c) * ((x + y) % 5 ? 1 : 8);
    return img;
}

/* Replaces the first occurrence of `from` in a file with `to` (same length). */
static void
patch_file(const char *path, const char *from, const char *to)
{
    FILE *f = fopen(path, "r+b");
    GPT_REQUIRE(f);
    char head[512];
    size_t n = fread(head, 1, sizeof head - 1, f);
    head[n] = '\0';
    char *at = strstr(head, from);
    GPT_REQUIRE(at && strlen(from) == strlen(to));
    fseek(f, (long)(at - head), SEEK_SET);
    fwrite(to, 1, strlen(to), f);
    fclose(f);
}

GP_TEST(rgbe_orientations)
{
    gp_ctx *ctx = gpt_ctx();
    /* Square, so that every resolution string describes the same bytes; tall enough to pass
     * several remembered scanlines (every 64). */
    gp_image *img = test_image(ctx, 150, 150);
    static const char *const orders[] = {"-Y 150 +X 150", "+Y 150 +X 150", "-Y 150 -X 150",
                                         "+Y 150 -X 150", "+X 150 -Y 150", "-X 150 +Y 150"};
    for (size_t k = 0; k < sizeof orders / sizeof orders[0]; k++) {
        char name[32];
        snprintf(name, sizeof name, "order%zu.hdr", k);
        const char *path = gpt_tmp(name);
        char copy[4096];
        snprintf(copy, sizeof copy, "%s", path);
        GPT_OK(gp_image_write(ctx, img, copy, NULL));
        patch_file(copy, "-Y 150 +X 150", orders[k]);
        check_file(ctx, copy);
    }
    /* Flat scanlines (too short for run-length encoding). */
    gp_image *narrow = test_image(ctx, 5, 130);
    char path[4096];
    snprintf(path, sizeof path, "%s", gpt_tmp("narrow.hdr"));
    GPT_OK(gp_image_write(ctx, narrow, path, NULL));
    check_file(ctx, path);
    snprintf(path, sizeof path, "%s", gpt_tmp("narrow.pfm"));
    GPT_OK(gp_image_write(ctx, narrow, path, NULL));
    check_file(ctx, path);
    gp_image_destroy(narrow);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* Writes the first `keep` of `size` bytes of `src` to `dst`. */
static void
copy_prefix(const char *src, const char *dst, double keep)
{
    FILE *f = fopen(src, "rb");
    GPT_REQUIRE(f);
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    size_t n = (size_t)((double)size * keep);
    char *buf = malloc(n + 1);
    GPT_REQUIRE(buf && fread(buf, 1, n, f) == n);
    fclose(f);
    gpt_write_file(dst, buf, n);
    free(buf);
}

/* Opens and reads every row of a damaged file; returns the status of the first failure. */
static gp_status
open_and_read(gp_ctx *ctx, const char *path, bool *failed_in_read)
{
    *failed_in_read = false;
    gp_image_reader *r;
    gp_status st = gp_image_reader_open(ctx, path, &r);
    if (st != GP_OK)
        return st;
    size_t w = (size_t)gp_image_reader_width(r);
    float *buf = malloc(w * 7 * 3 * sizeof *buf);
    GPT_REQUIRE(buf);
    for (int32_t y = 0; y < gp_image_reader_height(r) && st == GP_OK; y += 7) {
        int32_t n = gp_image_reader_height(r) - y < 7 ? gp_image_reader_height(r) - y : 7;
        st = gp_image_reader_read(r, y, n, buf);
    }
    *failed_in_read = st != GP_OK;
    free(buf);
    gp_image_reader_close(r);
    return st;
}

static void
check_message(const char *path)
{
    const char *msg = gpt_last_message();
    GPT_CHECK_MSG(strncmp(msg, path, strlen(path)) == 0, "message does not name %s: %s", path, msg);
    GPT_CHECK_MSG(strchr(msg, '\n') == NULL, "message has a newline: %s", msg);
}

GP_TEST(truncated_files)
{
    gp_ctx *ctx = gpt_ctx();
    char src[4096], path[4096];
    bool in_read;
    /* Radiance: run-length scanlines cannot be counted without decoding them, so the header
     * passes and the read fails at the first missing scanline. */
    snprintf(src, sizeof src, "%s", gpt_data("radiance/courtyard.hdr"));
    snprintf(path, sizeof path, "%s", gpt_tmp("cut.hdr"));
    copy_prefix(src, path, 0.6);
    GPT_CHECK(open_and_read(ctx, path, &in_read) == GP_ERR_BAD_INPUT);
    GPT_CHECK_MSG(in_read, "the cut file failed before gp_image_reader_read");
    check_message(path);
    GPT_CHECK(strstr(gpt_last_message(), "truncated in scanline") != NULL);
    /* OpenEXR, scanline and DWA: the chunk table or a chunk is missing. */
    static const char *const exrs[] = {"openexr-images/ScanLines/Desk.exr", "hdri/studio.exr"};
    for (size_t k = 0; k < 2; k++) {
        snprintf(src, sizeof src, "%s", gpt_data(exrs[k]));
        snprintf(path, sizeof path, "%s", gpt_tmp(k ? "cut_dwa.exr" : "cut.exr"));
        copy_prefix(src, path, 0.6);
        gp_status st = open_and_read(ctx, path, &in_read);
        GPT_CHECK_MSG(st == GP_ERR_BAD_INPUT, "%s: %s", path, gpt_last_message());
        check_message(path);
    }
    /* PFM: the size is known from the header, so opening fails. */
    snprintf(src, sizeof src, "%s", gpt_data("radiance/sunset.pfm"));
    snprintf(path, sizeof path, "%s", gpt_tmp("cut.pfm"));
    copy_prefix(src, path, 0.6);
    GPT_CHECK(open_and_read(ctx, path, &in_read) == GP_ERR_BAD_INPUT);
    check_message(path);
    gpt_ctx_destroy(ctx);
}

GP_TEST(file_cut_after_open)
{
    /* A file read in place can shrink under the reader: rows past its new end are an error
     * naming the file, never garbage or a crash. Large enough that the readers' windows
     * (1 MiB for Radiance) cannot hold it. */
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = test_image(ctx, 1024, 1024);
    static const char *const names[] = {"shrink.pfm", "shrink.hdr", "shrink.exr"};
    for (size_t k = 0; k < 3; k++) {
        char path[4096];
        snprintf(path, sizeof path, "%s", gpt_tmp(names[k]));
        GPT_OK(gp_image_write(ctx, img, path, NULL));
        gp_image_reader *r;
        GPT_OK(gp_image_reader_open(ctx, path, &r));
        struct stat sb;
        GPT_REQUIRE(stat(path, &sb) == 0);
        /* PFM stores the bottom row first: the top rows are at the end. */
        GPT_REQUIRE(truncate(path, sb.st_size / 2) == 0);
        float *buf = malloc(1024 * 1024 * 3 * sizeof *buf);
        GPT_REQUIRE(buf);
        gp_status st = read_strips(r, 7, false, buf);
        GPT_CHECK_MSG(st == GP_ERR_BAD_INPUT, "%s: %s", names[k], gp_status_name(st));
        check_message(path);
        free(buf);
        gp_image_reader_close(r);
    }
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(stream_from_fifo)
{
    gp_ctx *ctx = gpt_ctx();
    char src[4096], fifo[4096];
    snprintf(src, sizeof src, "%s", gpt_data("radiance/night.hdr"));
    snprintf(fifo, sizeof fifo, "%s", gpt_tmp("in.fifo"));
    GPT_REQUIRE(mkfifo(fifo, 0600) == 0);
    gp_image *img;
    GPT_OK(gp_image_read(ctx, src, &img));
    pid_t pid = fork();
    GPT_REQUIRE(pid >= 0);
    if (pid == 0) {
        char cmd[9000];
        snprintf(cmd, sizeof cmd, "cat '%s' > '%s'", src, fifo);
        _exit(system(cmd) == 0 ? 0 : 1);
    }
    gp_image_reader *r;
    GPT_OK(gp_image_reader_open(ctx, fifo, &r));
    size_t n = (size_t)gp_image_width(img) * (size_t)gp_image_height(img) * 3;
    float *got = malloc(n * sizeof *got);
    GPT_REQUIRE(got);
    /* Served from memory: both passes work although the stream can be read only once. */
    for (int pass = 0; pass < 2; pass++) {
        GPT_OK(read_strips(r, 7, pass == 1, got));
        GPT_CHECK(memcmp(got, gp_image_pixels_const(img), n * sizeof *got) == 0);
    }
    int status;
    waitpid(pid, &status, 0);
    GPT_CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    free(got);
    gp_image_reader_close(r);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(image_in_memory)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = test_image(ctx, 31, 17);
    gp_image_reader *r;
    GPT_OK(gp_image_reader_open_image(ctx, img, &r));
    GPT_CHECK(gp_image_reader_width(r) == 31 && gp_image_reader_height(r) == 17);
    float rows[5 * 31 * 3];
    GPT_OK(gp_image_reader_read(r, 9, 5, rows));
    GPT_CHECK(memcmp(rows, gp_image_pixels_const(img) + 9 * 31 * 3, sizeof rows) == 0);
    GPT_OK(gp_image_reader_read(r, 0, 5, rows));
    GPT_CHECK(memcmp(rows, gp_image_pixels_const(img), sizeof rows) == 0);
    GPT_CHECK(gp_image_reader_read(r, 13, 5, rows) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_image_reader_read(r, -1, 2, rows) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_image_reader_read(r, 0, 1, NULL) == GP_ERR_INVALID_ARG);
    GPT_OK(gp_image_reader_read(r, 17, 0, rows));
    gp_image_reader_close(r);
    gp_image_reader_close(NULL);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(bad_arguments)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image_reader *r = (gp_image_reader *)1;
    GPT_CHECK(gp_image_reader_open(ctx, NULL, &r) == GP_ERR_INVALID_ARG && r == NULL);
    GPT_CHECK(gp_image_reader_open(NULL, "x.exr", &r) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_image_reader_open(ctx, gpt_tmp("missing.exr"), &r) == GP_ERR_IO && r == NULL);
    GPT_CHECK(gp_image_reader_open_image(ctx, NULL, &r) == GP_ERR_INVALID_ARG);
    const char *dir = gpt_tmpdir();
    GPT_CHECK(gp_image_reader_open(ctx, dir, &r) == GP_ERR_IO);
    gpt_write_file(gpt_tmp("text.hdr"), "hello\n", 6);
    GPT_CHECK(gp_image_reader_open(ctx, gpt_tmp("text.hdr"), &r) == GP_ERR_UNSUPPORTED);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(real_files_in_strips), GPT_CASE(rgbe_orientations), GPT_CASE(truncated_files),
             GPT_CASE(file_cut_after_open), GPT_CASE(stream_from_fifo), GPT_CASE(image_in_memory),
             GPT_CASE(bad_arguments))
