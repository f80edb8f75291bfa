/* SPDX-License-Identifier: MIT */
/* PNG and TIFF output, the sRGB encoding, and atomic writes that leave nothing on failure. */
#include "gptest.h"
#include "internal.h"
#include "formats/fmt_tiff.h"
#include "image/image.h"

#include <fcntl.h>
#include <png.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static gp_image *
gradient(gp_ctx *ctx, int32_t w, int32_t h)
{
    gp_image *img;
    GPT_OK(gp_image_create(ctx, w, h, &img));
    float *p = gp_image_pixels(img);
    for (int32_t y = 0; y < h; y++)
        for (int32_t x = 0; x < w; x++)
            for (int c = 0; c < 3; c++)
                p[((size_t)y * (size_t)w + (size_t)x) * 3 + (size_t)c] =
                    (float)(x + 1) / (float)w * (float)(c + 1) / 3.0f * (float)(y + 1);
    return img;
}

/* Reads a PNG back with libpng itself, as 16-bit samples. */
static uint16_t *
read_png(const char *path, png_uint_32 *w, png_uint_32 *h, int *bits)
{
    png_image image;
    memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    GPT_REQUIRE(png_image_begin_read_from_file(&image, path));
    *w = image.width;
    *h = image.height;
    *bits = (image.format & PNG_FORMAT_FLAG_LINEAR) ? 16 : 8;
    image.format = PNG_FORMAT_RGB;
    uint8_t *buf8 = malloc(PNG_IMAGE_SIZE(image));
    GPT_REQUIRE(png_image_finish_read(&image, NULL, buf8, 0, NULL));
    uint16_t *out = malloc(sizeof(uint16_t) * image.width * image.height * 3);
    for (size_t i = 0; i < (size_t)image.width * image.height * 3; i++)
        out[i] = (uint16_t)(buf8[i] * 257);
    free(buf8);
    return out;
}

GP_TEST(png_8bit)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 17, 5);
    const char *path = gpt_tmp("g.png");
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.exposure_stops = -1;
    GPT_OK(gp_image_write(ctx, img, path, &o));
    png_uint_32 w, h;
    int bits;
    uint16_t *px = read_png(path, &w, &h, &bits);
    GPT_CHECK(w == 17 && h == 5 && bits == 8);
    const float *src = gp_image_pixels_const(img);
    for (size_t i = 0; i < (size_t)w * h * 3; i++) {
        double want = gp_srgb_encode(src[i] * 0.5f) * 255.0;
        GPT_NEAR(px[i] / 257.0, want, 0.51);
    }
    free(px);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(png_16bit_has_srgb_chunk)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 8, 8);
    const char *path = gpt_tmp("g16.png");
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.bits = 16;
    GPT_OK(gp_image_write(ctx, img, path, &o));
    FILE *fp = fopen(path, "rb");
    GPT_REQUIRE(fp);
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png)))
        gpt_abort();
    png_init_io(png, fp);
    png_read_info(png, info);
    int intent = -1;
    GPT_CHECK(png_get_sRGB(png, info, &intent) != 0);
    GPT_CHECK(png_get_bit_depth(png, info) == 16);
    png_set_swap(png);
    uint16_t row[8 * 3];
    png_read_row(png, (png_bytep)row, NULL);
    /* Pixel (0,0), green: (1/8) * (2/3) * 1 in linear light. */
    GPT_NEAR(row[1] / 65535.0, gp_srgb_encode(1.0f / 8 * 2.0f / 3), 1.0 / 65535);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(fp);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(tiff_roundtrip)
{
    gp_ctx *ctx = gpt_ctx();
    const int32_t w = 33, h = 7;
    for (int bits = 8; bits <= 16; bits += 8) {
        for (int spp = 3; spp <= 4; spp++) {
            for (int lzw = 0; lzw <= 1; lzw++) {
                size_t n = (size_t)w * (size_t)h * (size_t)spp;
                uint16_t *src16 = malloc(n * 2);
                uint8_t *src8 = malloc(n);
                for (size_t i = 0; i < n; i++) {
                    src16[i] = (uint16_t)(i * 2654435761u >> 16);
                    src8[i] = (uint8_t)(i * 31u);
                }
                const char *path = gpt_tmp("t.tif");
                gp__tiff_layout layout = {w, h, spp, bits, lzw};
                GPT_OK(gp__tiff_write(ctx, path, path, &layout,
                                      bits == 8 ? (void *)src8 : (void *)src16));
                gp__tiff_layout got;
                uint16_t *px;
                GPT_OK(gp__tiff_read(ctx, path, &got, &px));
                GPT_CHECK(got.width == w && got.height == h && got.samples == spp &&
                          got.bits == bits);
                size_t bad = 0;
                for (size_t i = 0; i < n; i++)
                    if (px[i] != (bits == 8 ? (uint16_t)(src8[i] * 257) : src16[i]))
                        bad++;
                GPT_CHECK_MSG(bad == 0, "%zu samples differ (bits %d spp %d lzw %d)", bad, bits,
                              spp, lzw);
                gp__free(ctx, px);
                free(src16);
                free(src8);
            }
        }
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST(tiff_read_rejects_non_tiff)
{
    gp_ctx *ctx = gpt_ctx();
    const char *path = gpt_tmp("not.tif");
    gpt_write_file(path, "hello, not a tiff", 17);
    gp__tiff_layout layout;
    uint16_t *px;
    gp_status st = gp__tiff_read(ctx, path, &layout, &px);
    GPT_CHECK(st == GP_ERR_BAD_INPUT);
    GPT_CHECK(px == NULL);
    GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), path) != NULL, "%s", gp_ctx_last_error(ctx));
    st = gp__tiff_read(ctx, gpt_tmp("missing.tif"), &layout, &px);
    GPT_CHECK(st == GP_ERR_IO || st == GP_ERR_BAD_INPUT);
    gpt_ctx_destroy(ctx);
}

GP_TEST(write_failure_leaves_nothing)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 4, 4);
    /* A directory that does not exist: nothing can be created. */
    gp_status st = gp_image_write(ctx, img, gpt_tmp("nodir/x.png"), NULL);
    GPT_CHECK(st == GP_ERR_IO);
    GPT_CHECK_MSG(strstr(gp_ctx_last_error(ctx), "nodir/x.png") != NULL, "%s",
                  gp_ctx_last_error(ctx));
    /* An allocation failing half-way: the target keeps its old content, no temporary stays. */
    const char *path = gpt_tmp("keep.png");
    gpt_write_file(path, "old", 3);
    int before = gpt_dir_count(gpt_tmpdir());
    for (long n = 1; n <= 4; n++) {
        gpt_fail_allocation(n);
        st = gp_image_write(ctx, img, path, NULL);
        gpt_fail_allocation(0);
        if (st == GP_OK)
            break;
        GPT_CHECK(st == GP_ERR_NOMEM);
        struct stat sb;
        GPT_CHECK(stat(path, &sb) == 0 && sb.st_size == 3);
        GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == before);
    }
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(written_file_mode)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 2, 2);
    const char *path = gpt_tmp("mode.pfm");
    mode_t old = umask(022);
    GPT_OK(gp_image_write(ctx, img, path, NULL));
    struct stat sb;
    GPT_CHECK(stat(path, &sb) == 0 && (sb.st_mode & 0777) == 0644);
    /* A file that is replaced keeps its mode. */
    chmod(path, 0640);
    GPT_OK(gp_image_write(ctx, img, path, NULL));
    GPT_CHECK(stat(path, &sb) == 0 && (sb.st_mode & 0777) == 0640);
    umask(old);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST(write_options_checked)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 2, 2);
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.bits = 12;
    GPT_CHECK(gp_image_write(ctx, img, gpt_tmp("a.png"), &o) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gp_image_write(ctx, img, gpt_tmp("a.xyz"), NULL) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "a.xyz") != NULL);
    o = (gp_write_options)GP_WRITE_OPTIONS_INIT;
    o.exposure_stops = NAN;
    GPT_CHECK(gp_image_write(ctx, img, gpt_tmp("a.png"), &o) == GP_ERR_INVALID_ARG);
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 0);
    GPT_CHECK(gp_format_from_path("x.EXR") == GP_FORMAT_OPENEXR);
    GPT_CHECK(gp_format_from_path("dir.png/x") == GP_FORMAT_UNKNOWN);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* A commit's renames, the signal raised at the k-th. */
static volatile sig_atomic_t renames_done, renames_at_signal, raise_at;

static void
count_renames(void *user, const char *path, int created)
{
    (void)user;
    (void)path;
    /* a temporary gone during the commit is one renamed into place */
    if (!created && ++renames_done == raise_at)
        raise(SIGTERM);
}

static void
on_term(int sig)
{
    (void)sig;
    renames_at_signal = renames_done;
}

/* A SIGTERM that comes at any rename of a commit waits until the last is done: the outputs are
 * all old or all new for the command's handler (which removes what is left and dies). */
GP_TEST(commit_holds_signals_over_every_rename)
{
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_term;
    sigemptyset(&sa.sa_mask);
    GPT_REQUIRE(sigaction(SIGTERM, &sa, &old) == 0);
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.temp = count_renames;
    static const char *const names[3] = {"a.pfm", "b.pfm", "c.pfm"};
    for (int k = 1; k <= 3; k++) {
        gp_ctx *ctx = gpt_ctx_from(&config);
        gp_image *img = gradient(ctx, 3, 2);
        gp_ctx_hold_outputs(ctx);
        for (int i = 0; i < 3; i++)
            GPT_OK(gp_image_write(ctx, img, gpt_tmp(names[i]), NULL));
        renames_done = 0;
        renames_at_signal = -1;
        raise_at = k;
        GPT_OK(gp_ctx_commit_outputs(ctx));
        GPT_CHECK_MSG(renames_at_signal == 3, "signal raised at rename %d came after %d of 3", k,
                      (int)renames_at_signal);
        for (int i = 0; i < 3; i++)
            GPT_CHECK(gpt_file_exists(gpt_tmp(names[i])));
        raise_at = 0;
        gp_image_destroy(img);
        gpt_ctx_destroy(ctx);
    }
    sigaction(SIGTERM, &old, NULL);
}

/* Two runs committing into one folder take turns: while another holds the folder's lock, a
 * commit waits with its outputs under their temporary names. */
GP_TEST(commit_waits_for_the_folder_lock)
{
    const char *dir = gpt_tmpdir();
    const char *path = gpt_tmp("locked.pfm");
    int lock = open(dir, O_RDONLY | O_DIRECTORY);
    GPT_REQUIRE(lock >= 0 && flock(lock, LOCK_EX) == 0);
    fflush(NULL);
    pid_t pid = fork();
    GPT_REQUIRE(pid >= 0);
    if (pid == 0) {
        close(lock); /* the lock is the parent's: a copy of its descriptor would hold it too */
        gp_ctx_config config = GP_CTX_CONFIG_INIT;
        gp_ctx *ctx = NULL;
        if (gp_ctx_create(&config, &ctx) != GP_OK)
            _exit(2);
        gp_image *img = NULL;
        if (gp_image_create(ctx, 2, 2, &img) != GP_OK)
            _exit(2);
        gp_ctx_hold_outputs(ctx);
        if (gp_image_write(ctx, img, path, NULL) != GP_OK)
            _exit(2);
        _exit(gp_ctx_commit_outputs(ctx) == GP_OK ? 0 : 3);
    }
    struct timespec pause = {0, 20000000};
    for (int i = 0; i < 25; i++) /* half a second: ample for the child to reach its commit */
        nanosleep(&pause, NULL);
    GPT_CHECK_MSG(!gpt_file_exists(path), "committed while another held the folder's lock");
    GPT_CHECK(gpt_dir_count_matching(dir, "locked.pfm.tmp-") == 1);
    close(lock);
    int status = 0;
    GPT_REQUIRE(waitpid(pid, &status, 0) == pid);
    GPT_CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    GPT_CHECK(gpt_file_exists(path));
    GPT_CHECK(gpt_dir_count_matching(dir, ".tmp-") == 0);
}

/* The digest a report records: SHA-256 of the bytes, of a held output before it is in place. */
GP_TEST(file_sha256)
{
    gp_ctx *ctx = gpt_ctx();
    char hex[GP_SHA256_HEX_SIZE];
    const char *abc = gpt_tmp("abc.txt");
    gpt_write_file(abc, "abc", 3);
    GPT_OK(gp_file_sha256(ctx, abc, hex));
    GPT_CHECK_MSG(strcmp(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad") ==
                      0,
                  "%s", hex);
    /* a held output: its temporary's digest, the same once in place */
    gp_image *img = gradient(ctx, 5, 3);
    const char *path = gpt_tmp("held.pfm");
    gp_ctx_hold_outputs(ctx);
    GPT_OK(gp_image_write(ctx, img, path, NULL));
    GPT_CHECK(!gpt_file_exists(path));
    char held[GP_SHA256_HEX_SIZE];
    GPT_OK(gp_file_sha256(ctx, path, held));
    GPT_OK(gp_ctx_commit_outputs(ctx));
    GPT_OK(gp_file_sha256(ctx, path, hex));
    GPT_CHECK(strcmp(hex, held) == 0 && strlen(hex) == 64);
    /* missing, or not a regular file: an I/O error naming it */
    GPT_CHECK(gp_file_sha256(ctx, gpt_tmp("missing"), hex) == GP_ERR_IO);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "missing") != NULL);
    GPT_CHECK(gp_file_sha256(ctx, gpt_tmpdir(), hex) == GP_ERR_IO);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* A replaced file's set-user-ID, set-group-ID and sticky bits are not carried
 * over to the output (cp and install drop them too); its permissions are. */
GP_TEST(replaced_file_loses_setuid)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gradient(ctx, 2, 2);
    const char *path = gpt_tmp("s.pfm");
    static const mode_t modes[3] = {04755, 02750, 06711};
    for (int i = 0; i < 3; i++) {
        gpt_write_file(path, "old", 3);
        GPT_REQUIRE(chmod(path, modes[i]) == 0);
        GPT_OK(gp_image_write(ctx, img, path, NULL));
        struct stat sb;
        GPT_REQUIRE(stat(path, &sb) == 0);
        GPT_CHECK_MSG((sb.st_mode & 07777) == (modes[i] & 0777), "%o replaced: %o", modes[i],
                      (unsigned)(sb.st_mode & 07777));
    }
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(png_8bit), GPT_CASE(png_16bit_has_srgb_chunk), GPT_CASE(tiff_roundtrip),
             GPT_CASE(tiff_read_rejects_non_tiff), GPT_CASE(write_failure_leaves_nothing),
             GPT_CASE(write_options_checked), GPT_CASE(written_file_mode),
             GPT_CASE(commit_holds_signals_over_every_rename),
             GPT_CASE(commit_waits_for_the_folder_lock), GPT_CASE(file_sha256),
             GPT_CASE(replaced_file_loses_setuid))
