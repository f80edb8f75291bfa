/* SPDX-License-Identifier: MIT */
/* The command itself, info and convert: exit codes, one-line errors, outputs. */
#include "gptest.h"

#include <dirent.h>
#include <string.h>

#define BUNDLED GP_SOURCE_DIR "/data/courtyard.exr"

static int
count_lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

GP_TEST(version_and_help)
{
    GPT_CHECK(gpt_cli("--version") == 0);
    GPT_CHECK(strcmp(gpt_cli_stdout(), "glossprint " GP_VERSION_STRING "\n") == 0);
    GPT_CHECK(gpt_cli("--help") == 0);
    GPT_CHECK(strstr(gpt_cli_stdout(), "usage: glossprint") != NULL);
    const char *commands[] = {"info", "convert", "gamut", "print", "eval", "render", "report"};
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        char args[64];
        snprintf(args, sizeof args, "%s --help", commands[i]);
        GPT_CHECK_MSG(gpt_cli(args) == 0, "%s", args);
        GPT_CHECK_MSG(strstr(gpt_cli_stdout(), "usage: glossprint") != NULL, "%s", args);
    }
    GPT_CHECK(gpt_cli("") == 1);
    GPT_CHECK(gpt_cli("frobnicate") == 1);
    GPT_CHECK(count_lines(gpt_cli_stderr()) == 1);
    GPT_CHECK(gpt_cli("info --bogus x") == 1);
    GPT_CHECK(gpt_cli("info") == 1);
}

GP_TEST(info_text_and_json)
{
    GPT_CHECK(gpt_cli("info " BUNDLED) == 0);
    GPT_CHECK(strstr(gpt_cli_stdout(), "1024 x 512") != NULL);
    GPT_CHECK(strstr(gpt_cli_stdout(), "dwab") != NULL);
    GPT_CHECK(gpt_cli("info --json " BUNDLED) == 0);
    const char *j = gpt_cli_stdout();
    const char *keys[] = {"\"format\":\"openexr\"",
                          "\"width\":1024",
                          "\"height\":512",
                          "\"key\":",
                          "\"y_max\":",
                          "\"y_min_nonzero\":",
                          "\"range_stops\":",
                          "\"mean_rgb\":[",
                          "\"repaired\":{"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        GPT_CHECK_MSG(strstr(j, keys[i]) != NULL, "missing %s in %s", keys[i], j);
    GPT_CHECK(count_lines(j) == 1);
    /* Standard input reads the same. */
    GPT_CHECK(gpt_cli("info --json - < " BUNDLED) == 0);
    GPT_CHECK(strstr(gpt_cli_stdout(), "\"width\":1024") != NULL);
}

GP_TEST(info_errors)
{
    GPT_CHECK(gpt_cli("info /nonexistent/x.exr") == 3);
    GPT_CHECK(strstr(gpt_cli_stderr(), "/nonexistent/x.exr") != NULL);
    GPT_CHECK(count_lines(gpt_cli_stderr()) == 1);
    const char *junk = gpt_tmp("junk.exr");
    gpt_write_file(junk, "this is not an image\n", 21);
    char args[1200];
    snprintf(args, sizeof args, "info '%s'", junk);
    GPT_CHECK(gpt_cli(args) == 2);
    GPT_CHECK(strstr(gpt_cli_stderr(), "junk.exr: unknown image format (supported:") != NULL);
    GPT_CHECK(count_lines(gpt_cli_stderr()) == 1);
    /* One bad file among good ones: the good ones are still described, the exit code is 2. */
    snprintf(args, sizeof args, "info --json " BUNDLED " '%s' " BUNDLED, junk);
    GPT_CHECK(gpt_cli(args) == 2);
    GPT_CHECK(count_lines(gpt_cli_stdout()) == 2);
}

GP_TEST(convert_all_formats)
{
    const char *exts[] = {"png", "tif", "exr", "hdr", "pfm"};
    for (size_t i = 0; i < sizeof exts / sizeof exts[0]; i++) {
        char name[32], args[1200];
        snprintf(name, sizeof name, "out.%s", exts[i]);
        const char *out = gpt_tmp(name);
        snprintf(args, sizeof args, "convert --exposure -1 " BUNDLED " '%s'", out);
        GPT_CHECK_MSG(gpt_cli(args) == 0, "%s: %s", args, gpt_cli_stderr());
        GPT_CHECK(gpt_file_exists(out));
    }
    char args[1200];
    snprintf(args, sizeof args, "convert --bits 16 " BUNDLED " '%s'", gpt_tmp("out16.png"));
    GPT_CHECK(gpt_cli(args) == 0);
    /* The HDR outputs read back with the same size. */
    snprintf(args, sizeof args, "info --json '%s' '%s' '%s'", gpt_tmp("out.exr"),
             gpt_tmp("out.hdr"), gpt_tmp("out.pfm"));
    GPT_CHECK_MSG(gpt_cli(args) == 0, "%s", gpt_cli_stderr());
    GPT_CHECK(count_lines(gpt_cli_stdout()) == 3);
    GPT_CHECK(strstr(gpt_cli_stdout(), "\"format\":\"radiance\"") != NULL);
    GPT_CHECK(strstr(gpt_cli_stdout(), "\"format\":\"pfm\"") != NULL);
}

GP_TEST(convert_errors_leave_nothing)
{
    int before = gpt_dir_count(gpt_tmpdir());
    char args[1200];
    snprintf(args, sizeof args, "convert " BUNDLED " '%s'", gpt_tmp("out.xyz"));
    GPT_CHECK(gpt_cli(args) == 1);
    snprintf(args, sizeof args, "convert " BUNDLED " '%s'", gpt_tmp("missing-dir/out.png"));
    GPT_CHECK(gpt_cli(args) == 3);
    GPT_CHECK(strstr(gpt_cli_stderr(), "missing-dir/out.png") != NULL);
    snprintf(args, sizeof args, "convert /nonexistent.exr '%s'", gpt_tmp("out.png"));
    GPT_CHECK(gpt_cli(args) == 3);
    GPT_CHECK(gpt_cli("convert --exposure lots " BUNDLED " x.png") == 1);
    GPT_CHECK(gpt_cli("convert --bits 12 " BUNDLED " x.png") == 1);
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == before);
    /* The output may not be the input. */
    const char *copy = gpt_tmp("copy.pfm");
    snprintf(args, sizeof args, "convert " BUNDLED " '%s'", copy);
    GPT_CHECK(gpt_cli(args) == 0);
    snprintf(args, sizeof args, "convert '%s' '%s'", copy, copy);
    GPT_CHECK(gpt_cli(args) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "is the input") != NULL);
}

GP_TEST(convert_to_stdout)
{
    GPT_CHECK(gpt_cli("convert --format pfm " BUNDLED " -") == 0);
    GPT_CHECK(strncmp(gpt_cli_stdout(), "PF\n1024 512\n", 12) == 0);
    GPT_CHECK(gpt_cli("convert " BUNDLED " -") == 1);
}

/* Every damaged file: exit 2 with one line naming the file, or exit 0 with a summary; never a
 * crash, a hang (10 s each) or a sanitizer report (which would exit otherwise). */
GP_TEST(damaged_files)
{
    const char *dir = gpt_data("openexr-images/Damaged");
    char dirpath[1024];
    snprintf(dirpath, sizeof dirpath, "%s", dir);
    DIR *d = opendir(dirpath);
    GPT_REQUIRE(d != NULL);
    struct dirent *e;
    int read_ok = 0, rejected = 0;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || strstr(e->d_name, ".rst"))
            continue;
        char args[2400];
        snprintf(args, sizeof args, "info --json '%s/%s'", dirpath, e->d_name);
        int rc = gpt_cli_timed(10, args);
        if (rc == 0) {
            read_ok++;
            GPT_CHECK_MSG(strstr(gpt_cli_stdout(), "\"width\":") != NULL, "%s", e->d_name);
        } else {
            rejected++;
            GPT_CHECK_MSG(rc == 2, "%s: exit %d: %s", e->d_name, rc, gpt_cli_stderr());
            GPT_CHECK_MSG(count_lines(gpt_cli_stderr()) == 1, "%s: %s", e->d_name,
                          gpt_cli_stderr());
            GPT_CHECK_MSG(strstr(gpt_cli_stderr(), e->d_name) != NULL, "%s", gpt_cli_stderr());
        }
    }
    closedir(d);
    fprintf(stderr, "damaged files: %d read, %d rejected\n", read_ok, rejected);
    GPT_CHECK(read_ok + rejected == 185);
}

GP_TEST_MAIN(GPT_CASE(version_and_help), GPT_CASE(info_text_and_json), GPT_CASE(info_errors),
             GPT_CASE(convert_all_formats), GPT_CASE(convert_errors_leave_nothing),
             GPT_CASE(convert_to_stdout), GPT_CASE(damaged_files))
