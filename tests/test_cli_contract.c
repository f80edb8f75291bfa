/* SPDX-License-Identifier: MIT */
/*
 * The exit-code and message contract everywhere: 0 ok, 1 usage, 2 bad input,
 * 3 I/O or resource; every error one line naming the file and the reason.
 */
#include "gptest.h"
#include "image/image.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UNDER_ASAN 1
#endif
#endif
#ifndef UNDER_ASAN
#define UNDER_ASAN 0
#endif

/* Runs the command under a shell prefix (ulimit ...); its exit code, stderr in err.txt. */
static int
limited(const char *limit, const char *args)
{
    char cmd[16384];
    int n = snprintf(cmd, sizeof cmd, "%s; exec '%s' %s >/dev/null 2>'%s' </dev/null", limit,
                     GP_CLI_PATH, args, gpt_tmp("err.txt"));
    GPT_REQUIRE(n > 0 && (size_t)n < sizeof cmd);
    int rc = system(cmd);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static const char *
err_text(void)
{
    static char buf[16384];
    FILE *fp = fopen(gpt_tmp("err.txt"), "r");
    size_t n = fp ? fread(buf, 1, sizeof buf - 1, fp) : 0;
    buf[n] = '\0';
    if (fp)
        fclose(fp);
    return buf;
}

static bool
one_line(const char *s)
{
    const char *nl = strchr(s, '\n');
    return nl && nl[1] == '\0';
}

static const char *
small_input(void)
{
    static char path[1024];
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "sunset", 32, 16);
    snprintf(path, sizeof path, "%s", gpt_tmp("in.pfm"));
    GPT_OK(gp_image_write(ctx, img, path, NULL));
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
    return path;
}

/* A full disk while writing OpenEXR (and every other format) is an I/O failure, exit 3. */
GP_TEST(full_disk_is_exit_3_in_every_writer)
{
    const char *in = small_input();
    static const char *const names[] = {"x.exr", "x.hdr", "x.pfm", "x.png", "x.tif"};
    for (int k = 0; k < 5; k++) {
        char args[4096];
        snprintf(args, sizeof args, "convert '%s' '%s' --exposure 0", in, gpt_tmp(names[k]));
        int rc = limited("ulimit -f 1", args);
        GPT_CHECK_MSG(rc == 3, "%s: exit %d: %s", names[k], rc, err_text());
        GPT_CHECK(strstr(err_text(), names[k]) != NULL && one_line(err_text()));
        GPT_CHECK(!gpt_file_exists(gpt_tmp(names[k])));
    }
    GPT_CHECK(gpt_dir_count_matching(gpt_tmpdir(), ".tmp-") == 0);
}

/* Under an address-space limit, libgomp cannot start its threads: the command uses fewer
 * instead of libgomp's own "Thread creation failed" and exit 1. (ASan needs terabytes of
 * address space, so this runs in the plain build only.) */
GP_TEST(thread_creation_failure_keeps_the_contract)
{
    if (UNDER_ASAN) {
        printf("note: not run under AddressSanitizer, which cannot run under ulimit -v\n");
        return;
    }
    const char *in = small_input();
    char args[4096];
    snprintf(args, sizeof args, "print '%s' -o '%s' --threads 64 --frames 4 --iterations 1", in,
             gpt_tmp("t.tif"));
    int rc = limited("ulimit -v 250000", args);
    GPT_CHECK_MSG(rc == 0 || rc == 3, "exit %d: %s", rc, err_text());
    GPT_CHECK(strstr(err_text(), "libgomp") == NULL);
}

/* Out of memory: the message names the file the run is about (8 commands). */
GP_TEST(out_of_memory_names_the_file)
{
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = gpt_real_image(ctx, "city", 64, 32);
    GPT_OK(gp_image_write(ctx, img, gpt_tmp("in.exr"), NULL));
    for (long n = 1; n < 8; n++) {
        gp_image *back = NULL;
        gpt_fail_allocation(n);
        gp_status st = gp_image_read(ctx, gpt_tmp("in.exr"), &back);
        gpt_fail_allocation(0);
        gp_image_destroy(back);
        if (st == GP_OK)
            break;
        GPT_CHECK(st == GP_ERR_NOMEM);
        GPT_CHECK_MSG(strstr(gpt_last_message(), "in.exr") != NULL, "%s", gpt_last_message());
    }
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
    if (UNDER_ASAN) {
        printf("note: the ulimit -v half is not run under AddressSanitizer\n");
        return;
    }
    const char *hdr = gpt_data("hdri/city.exr");
    char inks[1024];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("c.tif"));
    GPT_REQUIRE(gpt_clif("print '%s' -o '%s' -q --frames 8 --iterations 1", hdr, inks) == 0);
    GPT_REQUIRE(gpt_clif("gamut virtual -o '%s'", gpt_tmp("g.csv")) == 0);
    char cmds[8][4096];
    snprintf(cmds[0], 4096, "info '%s'", hdr);
    snprintf(cmds[1], 4096, "convert '%s' '%s'", hdr, gpt_tmp("x.pfm"));
    snprintf(cmds[2], 4096, "print '%s' -o '%s' -q", hdr, gpt_tmp("p.tif"));
    snprintf(cmds[3], 4096, "eval '%s' --hdr '%s' --frames 8 -q", inks, hdr);
    snprintf(cmds[4], 4096, "render '%s' -o '%s' --frame 0", inks, gpt_tmp("r.png"));
    snprintf(cmds[5], 4096, "report '%s' -o '%s'", inks, gpt_tmp("r.html"));
    snprintf(cmds[6], 4096, "gamut plot '%s' -o '%s'", gpt_tmp("g.csv"), gpt_tmp("g.png"));
    snprintf(cmds[7], 4096, "gamut appearance '%s' -o '%s'", gpt_tmp("g.csv"), gpt_tmp("a.csv"));
    static const char *const limits[] = {"ulimit -v 40000", "ulimit -v 60000", "ulimit -v 90000"};
    int failures_seen = 0;
    for (int k = 0; k < 8; k++)
        for (int l = 0; l < 3; l++) {
            int rc = limited(limits[l], cmds[k]);
            GPT_CHECK_MSG(rc == 0 || rc == 3, "%s under %s: exit %d: %s", cmds[k], limits[l], rc,
                          err_text());
            if (rc != 3)
                continue;
            failures_seen++;
            const char *e = strrchr(err_text(), '\n');
            (void)e;
            GPT_CHECK_MSG(strstr(err_text(), gpt_tmpdir()) || strstr(err_text(), "city.exr"),
                          "%s: %s", cmds[k], err_text());
        }
    GPT_CHECK(failures_seen > 0);
}

/* An empty output name is a usage error naming the option, never "cannot rename". */
GP_TEST(empty_output_name_is_a_usage_error)
{
    const char *in = small_input();
    GPT_CHECK(gpt_clif("print '%s' -o ''", in) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "-o") != NULL);
    GPT_CHECK(gpt_clif("print '%s' -o x.tif --report ''", in) == 1);
    GPT_CHECK(gpt_clif("convert '%s' ''", in) == 1);
    GPT_CHECK(gpt_clif("gamut virtual -o ''") == 1);
    GPT_CHECK(gpt_clif("render x.tif -o ''") == 1);
    GPT_CHECK(gpt_clif("report x.tif -o ''") == 1);
    GPT_CHECK(gpt_clif("eval x.tif --hdr '%s' --report ''", in) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "rename") == NULL);
    gp_ctx *ctx = gpt_ctx();
    gp_image *img = NULL;
    GPT_OK(gp_image_create(ctx, 2, 2, &img));
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    o.format = GP_FORMAT_PFM;
    GPT_CHECK(gp_image_write(ctx, img, "", &o) == GP_ERR_INVALID_ARG);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
}

/* gamut virtual's --levels: the help's range is what works. */
GP_TEST(virtual_levels_as_the_help_says)
{
    GPT_CHECK(gpt_clif("gamut --help") == 0);
    GPT_CHECK(strstr(gpt_cli_stdout(), "2 to 32") != NULL);
    GPT_CHECK(gpt_clif("gamut virtual --levels 256 -o '%s'", gpt_tmp("g.csv")) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "2 to 32") != NULL);
    GPT_CHECK(gpt_clif("gamut virtual --levels 33 -o '%s'", gpt_tmp("g.csv")) == 1);
    GPT_CHECK(gpt_clif("gamut virtual --levels 2 -o '%s'", gpt_tmp("g.csv")) == 0);
    GPT_CHECK(!gpt_file_exists(gpt_tmp("nothing")));
}

/* A gamut that reflects nothing is bad input (exit 2) named by its file. */
GP_TEST(zero_gamut_is_bad_input_naming_it)
{
    const char *in = small_input();
    FILE *fp = fopen(gpt_tmp("zero.csv"), "w");
    GPT_REQUIRE(fp);
    fputs("r,g,b,w,rd_r,rd_g,rd_b,rs_r,rs_g,rs_b,alpha_r,alpha_g,alpha_b\n", fp);
    for (int k = 0; k < 16; k++)
        fprintf(fp, "%d,%d,%d,%d,0,0,0,0,0,0,0.1,0.1,0.1\n", (k & 1) * 255, (k >> 1 & 1) * 255,
                (k >> 2 & 1) * 255, (k >> 3 & 1) * 255);
    fclose(fp);
    GPT_CHECK(gpt_clif("print '%s' --gamut '%s' -o '%s'", in, gpt_tmp("zero.csv"),
                       gpt_tmp("z.tif")) == 2);
    GPT_CHECK(strstr(gpt_cli_stderr(), "zero.csv") != NULL && one_line(gpt_cli_stderr()));
}

/* A float at exactly FLT_MAX is a float; just past it is not. */
GP_TEST(gamut_float_at_flt_max_accepted)
{
    for (int past = 0; past < 2; past++) {
        FILE *fp = fopen(gpt_tmp("big.csv"), "w");
        GPT_REQUIRE(fp);
        fputs("r,g,b,w,rd_r,rd_g,rd_b,rs_r,rs_g,rs_b,alpha_r,alpha_g,alpha_b\n", fp);
        for (int k = 0; k < 16; k++)
            fprintf(fp, "%d,%d,%d,%d,%s,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1\n", (k & 1) * 255,
                    (k >> 1 & 1) * 255, (k >> 2 & 1) * 255, (k >> 3 & 1) * 255,
                    k ? "0.1" : (past ? "3.5e38" : "3.40282347e+38"));
        fclose(fp);
        gp_ctx *ctx = gpt_ctx();
        gp_gamut *g = NULL;
        gp_status st = gp_gamut_load(ctx, gpt_tmp("big.csv"), &g);
        GPT_CHECK_MSG(past ? st == GP_ERR_BAD_INPUT : st == GP_OK, "%s", gpt_last_message());
        gp_gamut_destroy(g);
        gpt_ctx_destroy(ctx);
    }
}

/* Messages: --ambient-ratio names its real limit; a very long output name keeps the reason. */
GP_TEST(messages_say_the_real_limit_and_reason)
{
    const char *in = small_input();
    GPT_CHECK(gpt_clif("print '%s' -o x.tif --ambient-ratio 1e30", in) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "1e6") != NULL);
    GPT_REQUIRE(gpt_clif("print '%s' -o '%s' --frames 2 --iterations 1 -q", in, gpt_tmp("c.tif")) ==
                0);
    char name[3000];
    memset(name, 'x', sizeof name - 8);
    memcpy(name + sizeof name - 8, "f%d.png", 8);
    GPT_CHECK(gpt_clif("render '%s' -o '%s/%s'", gpt_tmp("c.tif"), gpt_tmpdir(), name) == 3);
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "too long") != NULL, "%s", gpt_cli_stderr());
    GPT_CHECK(one_line(gpt_cli_stderr()));
}

/* The exposures file: a JSON array, and nothing after it. */
GP_TEST(text_after_exposures_refused)
{
    const char *in = small_input();
    GPT_REQUIRE(gpt_clif("print '%s' -o '%s' --frames 3 --iterations 1 -q", in, gpt_tmp("c.tif")) ==
                0);
    gpt_write_file(gpt_tmp("e.json"), "[1, 2, 3] garbage", 17);
    GPT_CHECK(gpt_clif("eval '%s' --hdr '%s' --frames 3 --exposures '%s'", gpt_tmp("c.tif"), in,
                       gpt_tmp("e.json")) == 2);
    GPT_CHECK(strstr(gpt_cli_stderr(), "e.json") != NULL);
    gpt_write_file(gpt_tmp("e.json"), "[1, 2, 3]\n", 10);
    GPT_CHECK(gpt_clif("eval '%s' --hdr '%s' --frames 3 --exposures '%s' -q", gpt_tmp("c.tif"), in,
                       gpt_tmp("e.json")) == 0);
}

/* A report JSON value out of range is bad input naming the file and key, not a default. */
GP_TEST(report_json_values_checked)
{
    const char *in = small_input();
    GPT_REQUIRE(gpt_clif("print '%s' -o '%s' --frames 3 --iterations 1 -q", in, gpt_tmp("c.tif")) ==
                0);
    static const char *const bodies[] = {
        "{\"viewing\": {\"frames\": 300}}",
        "{\"viewing\": {\"frames\": NaN}}",
        "{\"viewing\": {\"ambient_ratio\": -1}}",
        "{\"viewing\": {\"scenario\": \"sideways\"}}",
        "{\"gamut\": {\"path\": null, \"levels\": [1000, 1000, 1000, 1000]}}",
        "{\"method\": {\"percentile\": 80}}",
        "{\"viewing\": {\"frames\": 3}} trailing",
    };
    static const char *const keys[] = {"frames", "",           "ambient_ratio", "scenario",
                                       "levels", "percentile", "after"};
    for (size_t k = 0; k < sizeof bodies / sizeof bodies[0]; k++) {
        gpt_write_file(gpt_tmp("bad.json"), bodies[k], strlen(bodies[k]));
        GPT_CHECK(gpt_clif("render '%s' --json '%s' -o '%s' --frame 0", gpt_tmp("c.tif"),
                           gpt_tmp("bad.json"), gpt_tmp("r.png")) == 2);
        GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "bad.json") && strstr(gpt_cli_stderr(), keys[k]),
                      "%s: %s", bodies[k], gpt_cli_stderr());
        GPT_CHECK(!gpt_file_exists(gpt_tmp("r.png")));
    }
}

/* print records its input by absolute path: report from another folder finds the image. */
GP_TEST(report_finds_the_input_from_another_folder)
{
    small_input();
    char a[1024], b[1024];
    snprintf(a, sizeof a, "%s", gpt_tmp("a"));
    snprintf(b, sizeof b, "%s", gpt_tmp("b"));
    GPT_REQUIRE(mkdir(a, 0755) == 0 && mkdir(b, 0755) == 0);
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && cp ../in.pfm . && '%s' print in.pfm -o c.tif --frames 3 --iterations 1 "
             "-q && cd '%s' && '%s' report ../a/c.tif -o r.html 2>'%s'",
             a, GP_CLI_PATH, b, GP_CLI_PATH, gpt_tmp("err.txt"));
    GPT_REQUIRE(system(cmd) == 0);
    GPT_CHECK_MSG(strstr(err_text(), "not found") == NULL, "%s", err_text());
    struct stat sb;
    GPT_REQUIRE(stat(gpt_tmp("b/r.html"), &sb) == 0);
    /* a report whose input is gone says so instead of dropping it silently */
    snprintf(cmd, sizeof cmd,
             "rm '%s/in.pfm' && cd '%s' && '%s' report ../a/c.tif -o s.html 2>'%s'", a, b,
             GP_CLI_PATH, gpt_tmp("err.txt"));
    GPT_REQUIRE(system(cmd) == 0);
    GPT_CHECK(strstr(err_text(), "not found") != NULL);
}

/* An ink map is a TIFF: a .png name is refused before any work, and by the library. */
GP_TEST(inkmap_named_png_refused)
{
    const char *in = small_input();
    GPT_CHECK(gpt_clif("print '%s' -o '%s'", in, gpt_tmp("ink.png")) == 1);
    GPT_CHECK(!gpt_file_exists(gpt_tmp("ink.png")));
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = NULL;
    GPT_OK(gp_inkmap_create(ctx, 2, 2, &m));
    GPT_CHECK(gp_inkmap_write(ctx, m, gpt_tmp("ink.png")) == GP_ERR_INVALID_ARG);
    GPT_CHECK(!gpt_file_exists(gpt_tmp("ink.png")));
    GPT_OK(gp_inkmap_write(ctx, m, gpt_tmp("ink.tif")));
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(full_disk_is_exit_3_in_every_writer),
             GPT_CASE(thread_creation_failure_keeps_the_contract),
             GPT_CASE(out_of_memory_names_the_file), GPT_CASE(empty_output_name_is_a_usage_error),
             GPT_CASE(virtual_levels_as_the_help_says), GPT_CASE(zero_gamut_is_bad_input_naming_it),
             GPT_CASE(gamut_float_at_flt_max_accepted),
             GPT_CASE(messages_say_the_real_limit_and_reason),
             GPT_CASE(text_after_exposures_refused), GPT_CASE(report_json_values_checked),
             GPT_CASE(report_finds_the_input_from_another_folder),
             GPT_CASE(inkmap_named_png_refused))
