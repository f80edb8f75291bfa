/* SPDX-License-Identifier: MIT */
/*
 * Inputs that are not regular files: a stream is read no further than its
 * format's header describes (and text no further than a small cap), a FIFO with no writer is
 * refused after a wait instead of hanging in open, and a format read by seeking refuses them.
 */
#include "gptest.h"
#include "image/image.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Runs a shell line (the command is $G), killed after `seconds`; its exit code, -1 if killed. */
static int
shell(int seconds, const char *line)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "cd '%s' && G='%s' timeout -s KILL %d sh -c '%s' >'%s' 2>'%s'",
             gpt_tmpdir(), GP_CLI_PATH, seconds, line, gpt_tmp("out.txt"), gpt_tmp("err.txt"));
    int rc = system(cmd);
    if (!WIFEXITED(rc) || WEXITSTATUS(rc) == 137)
        return -1;
    return WEXITSTATUS(rc);
}

static char *
slurp(const char *path)
{
    static char buf[65536];
    FILE *fp = fopen(path, "r");
    size_t n = fp ? fread(buf, 1, sizeof buf - 1, fp) : 0;
    buf[n] = '\0';
    if (fp)
        fclose(fp);
    return buf;
}

/* /dev/zero as an image, a gamut and through standard input: refused at once, not read for
 * 16 GiB. */
GP_TEST(endless_device_refused_at_once)
{
    static const char *const lines[] = {
        "$G info /dev/zero",           "$G info - </dev/zero",         "$G gamut info /dev/zero",
        "$G print /dev/zero -o x.tif", "$G render /dev/zero -o x.png",
    };
    static const int want[] = {2, 2, 2, 2, 2};
    for (size_t i = 0; i < sizeof lines / sizeof lines[0]; i++) {
        double t0 = gp_clock_seconds();
        int rc = shell(60, lines[i]);
        GPT_CHECK_MSG(rc == want[i], "%s: exit %d: %s", lines[i], rc, slurp(gpt_tmp("err.txt")));
        GPT_CHECK_MSG(gp_clock_seconds() - t0 < 20, "%s took %.1f s", lines[i],
                      gp_clock_seconds() - t0);
        GPT_CHECK(strchr(slurp(gpt_tmp("err.txt")), '\n') ==
                  strrchr(slurp(gpt_tmp("err.txt")), '\n'));
    }
}

/* A valid header, then zeros for ever: read as far as the header says, then stop. */
GP_TEST(stream_read_as_far_as_its_header)
{
    GPT_CHECK(shell(60, "(printf \"PF\\n4 2\\n-1\\n\"; cat /dev/zero) | $G info -") == 0);
    GPT_CHECK(strstr(slurp(gpt_tmp("out.txt")), "4 x 2") != NULL);
    GPT_CHECK(shell(60, "(printf \"#?RADIANCE\\nFORMAT=32-bit_rle_rgbe\\n\\n-Y 2 +X 4\\n\"; cat "
                        "/dev/zero) | $G info -") == 0);
    GPT_CHECK(strstr(slurp(gpt_tmp("out.txt")), "4 x 2") != NULL);
    /* an OpenEXR header (the OpenEXR library parses it) and then zeros: bad chunks, exit 2 */
    char line[4096];
    snprintf(line, sizeof line, "(head -c 4000 \"%s\"; cat /dev/zero) | $G info -",
             gpt_data("hdri/city.exr"));
    GPT_CHECK(shell(120, line) == 2);
    /* and a whole file through a pipe still reads */
    snprintf(line, sizeof line, "cat \"%s\" | $G info -", gpt_data("hdri/city.exr"));
    GPT_CHECK(shell(60, line) == 0);
    GPT_CHECK(strstr(slurp(gpt_tmp("out.txt")), "1024 x 512") != NULL);
}

/* A FIFO with no writer: the library gives up after config.fifo_wait_ms. */
GP_TEST(fifo_without_writer_refused)
{
    const char *fifo = gpt_tmp("in.fifo");
    GPT_REQUIRE(mkfifo(fifo, 0644) == 0);
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.fifo_wait_ms = 300;
    gp_ctx *ctx = gpt_ctx_from(&config);
    gp_image *img = NULL;
    double t0 = gp_clock_seconds();
    GPT_CHECK(gp_image_read(ctx, fifo, &img) == GP_ERR_IO);
    GPT_CHECK(gp_clock_seconds() - t0 < 5);
    GPT_CHECK(strstr(gpt_last_message(), fifo) != NULL);
    GPT_CHECK(strstr(gpt_last_message(), "FIFO") != NULL);
    gp_gamut *g = NULL;
    GPT_CHECK(gp_gamut_load(ctx, fifo, &g) == GP_ERR_IO);
    /* TIFF is read by seeking: refused without waiting */
    gp_inkmap *m = NULL;
    t0 = gp_clock_seconds();
    GPT_CHECK(gp_inkmap_read(ctx, fifo, &m) == GP_ERR_UNSUPPORTED);
    GPT_CHECK(gp_clock_seconds() - t0 < 1);
    char *text = NULL;
    size_t size = 0;
    GPT_CHECK(gp_file_read(ctx, fifo, 0, &text, &size) == GP_ERR_IO);
    gpt_ctx_destroy(ctx);
    /* the command, with its default wait */
    t0 = gp_clock_seconds();
    GPT_CHECK(gpt_cli_timed(60, fifo) == 1); /* no subcommand: usage, does not open it */
    char args[2048];
    snprintf(args, sizeof args, "info '%s'", fifo);
    GPT_CHECK(gpt_cli_timed(60, args) == 3);
    GPT_CHECK(strstr(gpt_cli_stderr(), fifo) != NULL);
    GPT_CHECK(gp_clock_seconds() - t0 < 30);
}

/* A FIFO whose writer comes is read like a file. */
GP_TEST(fifo_with_writer_read)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "sunset", 16, 8);
    GPT_OK(gp_image_write(ctx, img, gpt_tmp("in.pfm"), NULL));
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
    const char *fifo = gpt_tmp("in.fifo");
    GPT_REQUIRE(mkfifo(fifo, 0644) == 0);
    char line[4096];
    snprintf(line, sizeof line, "(sleep 1; cat \"%s\" > \"%s\") & $G info \"%s\"; wait",
             gpt_tmp("in.pfm"), fifo, fifo);
    GPT_CHECK_MSG(shell(60, line) == 0, "%s", slurp(gpt_tmp("err.txt")));
    GPT_CHECK(strstr(slurp(gpt_tmp("out.txt")), "16 x 8") != NULL);
}

/* A directory is refused by name and reason. */
GP_TEST(directory_refused)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = NULL;
    GPT_CHECK(gp_image_read(ctx, gpt_tmpdir(), &img) == GP_ERR_IO);
    GPT_CHECK(strstr(gpt_last_message(), "directory") != NULL);
    gp_inkmap *m = NULL;
    GPT_CHECK(gp_inkmap_read(ctx, gpt_tmpdir(), &m) == GP_ERR_IO);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(endless_device_refused_at_once), GPT_CASE(stream_read_as_far_as_its_header),
             GPT_CASE(fifo_without_writer_refused), GPT_CASE(fifo_with_writer_read),
             GPT_CASE(directory_refused))
