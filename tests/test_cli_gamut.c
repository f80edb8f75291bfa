/* SPDX-License-Identifier: MIT */
/* glossprint gamut: exit codes, outputs, one-line errors, and no partial file on failure. */
#include "gptest.h"
#include "image/image.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The error output is exactly one line. */
static bool
one_line(const char *s)
{
    const char *nl = strchr(s, '\n');
    return nl && nl[1] == '\0';
}

static int
count_lines(const char *path)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return -1;
    int n = 0, c;
    while ((c = fgetc(fp)) != EOF)
        n += c == '\n';
    fclose(fp);
    return n;
}

GP_TEST(help)
{
    GPT_CHECK(gpt_clif("gamut --help") == 0);
    GPT_CHECK(strstr(gpt_cli_stdout(), "usage: glossprint gamut virtual") != NULL);
    GPT_CHECK(strstr(gpt_cli_stdout(), "--probe-rotate") != NULL);
    GPT_CHECK(gpt_clif("gamut plot --help") == 0);
    GPT_CHECK(gpt_clif("gamut") == 1);
    GPT_CHECK(gpt_clif("gamut bogus") == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "unknown subcommand 'bogus'") != NULL);
}

GP_TEST(virtual_and_info)
{
    const char *csv = gpt_tmp("v3.csv");
    GPT_CHECK(gpt_clif("gamut virtual -o '%s' --levels 3", csv) == 0);
    GPT_REQUIRE(gpt_file_exists(csv));
    GPT_CHECK(count_lines(csv) == 1 + 81);
    GPT_CHECK(gpt_clif("gamut info '%s'", csv) == 0);
    GPT_CHECK(strstr(gpt_cli_stdout(), "81 samples, 3 x 3 x 3 x 3 levels") != NULL);
    GPT_CHECK(strstr(gpt_cli_stdout(), "alpha_r") != NULL);
    GPT_CHECK(gpt_clif("gamut info '%s' --json", csv) == 0);
    GPT_CHECK(strstr(gpt_cli_stdout(), "\"samples\": 81") != NULL);
    GPT_CHECK(strstr(gpt_cli_stdout(), "\"w\": [0, 127.5, 255]") != NULL);
    /* from standard input */
    GPT_CHECK(gpt_clif("gamut info - < '%s'", csv) == 0);
    GPT_CHECK(strstr(gpt_cli_stdout(), "81 samples") != NULL);
    /* usage errors */
    GPT_CHECK(gpt_clif("gamut virtual --levels 3") == 1);
    GPT_CHECK(gpt_clif("gamut virtual -o '%s' --levels 1", gpt_tmp("x.csv")) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "--levels '1'") != NULL);
    GPT_CHECK(gpt_clif("gamut info") == 1);
    GPT_CHECK(gpt_clif("gamut info '%s' --frobnicate", csv) == 1);
    /* I/O and bad input */
    GPT_CHECK(gpt_clif("gamut info '%s'", gpt_tmp("missing.csv")) == 3);
    GPT_CHECK(one_line(gpt_cli_stderr()));
    const char *bad = gpt_tmp("bad.csv");
    const char *text = "r,g,b,w,rd_r,rd_g,rd_b,rs_r,rs_g,rs_b,alpha_r,alpha_g\n";
    gpt_write_file(bad, text, strlen(text));
    GPT_CHECK(gpt_clif("gamut info '%s'", bad) == 2);
    GPT_CHECK(strstr(gpt_cli_stderr(), "bad.csv: line 1: missing column 'alpha_b'") != NULL);
    GPT_CHECK(one_line(gpt_cli_stderr()));
}

GP_TEST(params_failure_leaves_nothing)
{
    const char *params = gpt_tmp("press.txt");
    const char *text = "white_alpha = 0.3\nglitter = 1\n";
    gpt_write_file(params, text, strlen(text));
    int before = gpt_dir_count(gpt_tmpdir());
    const char *csv = gpt_tmp("never.csv");
    GPT_CHECK(gpt_clif("gamut virtual -o '%s' --levels 2 --params '%s'", csv, params) == 2);
    GPT_CHECK(strstr(gpt_cli_stderr(), "press.txt: line 2: unknown parameter 'glitter'") != NULL);
    GPT_CHECK(one_line(gpt_cli_stderr()));
    GPT_CHECK(!gpt_file_exists(csv));
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == before);
    text = "white_alpha = 0.3\n";
    gpt_write_file(params, text, strlen(text));
    GPT_CHECK(gpt_clif("gamut virtual -o '%s' --levels 2 --params '%s'", csv, params) == 0);
    GPT_CHECK(gpt_file_exists(csv));
}

GP_TEST(appearance_table)
{
    const char *csv = gpt_tmp("v2.csv");
    GPT_REQUIRE(gpt_clif("gamut virtual -o '%s' --levels 2", csv) == 0);
    const char *table = gpt_tmp("table.csv");
    GPT_CHECK(
        gpt_clif("gamut appearance '%s' -o '%s' --frames 4 --scenario tilt --ambient-ratio 0.05 "
                 "--light-color 1,0.9,0.8 --normalize frame",
                 csv, table) == 0);
    GPT_REQUIRE(gpt_file_exists(table));
    GPT_CHECK(count_lines(table) == 1 + 16 * 4);
    FILE *fp = fopen(table, "r");
    GPT_REQUIRE(fp != NULL);
    char line[256];
    GPT_CHECK(fgets(line, sizeof line, fp) &&
              strcmp(line, "r,g,b,w,frame,half_angle_deg,R,G,B\n") == 0);
    GPT_CHECK(fgets(line, sizeof line, fp) && strncmp(line, "0,0,0,0,0,0,", 12) == 0);
    GPT_CHECK(fgets(line, sizeof line, fp) && strncmp(line, "0,0,0,0,1,15,", 13) == 0);
    /* every value normalized into [0, 1], the largest of each frame exactly 1 */
    double top[4] = {0, 0, 0, 0};
    int frame;
    double r, g, b, w, h, R, G, B;
    rewind(fp);
    GPT_CHECK(fgets(line, sizeof line, fp) != NULL);
    while (fscanf(fp, "%lf,%lf,%lf,%lf,%d,%lf,%lf,%lf,%lf", &r, &g, &b, &w, &frame, &h, &R, &G,
                  &B) == 9) {
        GPT_CHECK(frame >= 0 && frame < 4 && R >= 0 && R <= 1 && G <= 1 && B <= 1);
        double m = R > G ? (R > B ? R : B) : (G > B ? G : B);
        top[frame] = m > top[frame] ? m : top[frame];
    }
    fclose(fp);
    for (int t = 0; t < 4; t++)
        GPT_NEAR(top[t], 1.0, 1e-6);
    /* a bad setting: exit 1, one line naming the setting and frame, no file */
    const char *never = gpt_tmp("never_table.csv");
    GPT_CHECK(gpt_clif("gamut appearance '%s' -o '%s' --view-angle 10 --half-angle-max 60", csv,
                       never) == 1);
    GPT_CHECK_MSG(strstr(gpt_cli_stderr(), "frame 16") != NULL, "%s", gpt_cli_stderr());
    GPT_CHECK(strstr(gpt_cli_stderr(), "view_angle_deg 10") != NULL);
    GPT_CHECK(one_line(gpt_cli_stderr()));
    GPT_CHECK(!gpt_file_exists(never));
    GPT_CHECK(gpt_clif("gamut appearance '%s' -o '%s' --frames 0", csv, never) == 1);
    GPT_CHECK(strstr(gpt_cli_stderr(), "--frames '0'") != NULL);
    GPT_CHECK(gpt_clif("gamut appearance '%s' -o '%s' --light-color 1,1", csv, never) == 1);
    GPT_CHECK(gpt_clif("gamut appearance '%s' -o '%s' --scenario spin", csv, never) == 1);
    GPT_CHECK(gpt_clif("gamut appearance '%s' -o '%s' --probe '%s'", csv, never,
                       gpt_tmp("noprobe.exr")) == 3);
    GPT_CHECK(!gpt_file_exists(never));
    /* to standard output, --frames=2 form */
    GPT_CHECK(gpt_clif("gamut appearance '%s' -o - --frames=2", csv) == 0);
    GPT_CHECK(strncmp(gpt_cli_stdout(), "r,g,b,w,frame,half_angle_deg,R,G,B\n", 35) == 0);
}

GP_TEST(plot)
{
    const char *csv = gpt_tmp("v2p.csv");
    GPT_REQUIRE(gpt_clif("gamut virtual -o '%s' --levels 2", csv) == 0);
    const char *png = gpt_tmp("plot.png");
    GPT_CHECK(gpt_clif("gamut plot '%s' -o '%s' --size 64x32", csv, png) == 0);
    GPT_CHECK(gpt_file_exists(png));
    const char *pfm = gpt_tmp("plot.pfm");
    GPT_CHECK(gpt_clif("gamut plot '%s' -o '%s' --size 40x20 --linear --frames 5", csv, pfm) == 0);
    gp_ctx *ctx = gpt_ctx();
    gp_image *img;
    GPT_OK(gp_image_read(ctx, pfm, &img));
    GPT_CHECK(gp_image_width(img) == 40 && gp_image_height(img) == 20);
    double sum = 0;
    for (int i = 0; i < 40 * 20 * 3; i++)
        sum += gp_image_pixels(img)[i];
    GPT_CHECK(sum > 0);
    gp_image_destroy(img);
    gpt_ctx_destroy(ctx);
    GPT_CHECK(gpt_clif("gamut plot '%s' -o '%s' --size 4x4", csv, png) == 1);
    GPT_CHECK(gpt_clif("gamut plot '%s'", csv) == 1);
    const char *never = gpt_tmp("never.png");
    GPT_CHECK(gpt_clif("gamut plot '%s' -o '%s' --half-angle-min 30 --half-angle-max 10", csv,
                       never) == 1);
    GPT_CHECK(!gpt_file_exists(never));
}

GP_TEST(probe_plot)
{
    const char *probe = gpt_data("hdri/studio.exr");
    const char *csv = gpt_tmp("v2q.csv");
    GPT_REQUIRE(gpt_clif("gamut virtual -o '%s' --levels 2", csv) == 0);
    const char *table = gpt_tmp("probe_table.csv");
    GPT_CHECK(gpt_clif("gamut appearance '%s' -o '%s' --probe '%s' --probe-rotate 45 --frames 3",
                       csv, table, probe) == 0);
    GPT_CHECK(count_lines(table) == 1 + 16 * 3);
}

GP_TEST_MAIN(GPT_CASE(help), GPT_CASE(virtual_and_info), GPT_CASE(params_failure_leaves_nothing),
             GPT_CASE(appearance_table), GPT_CASE(plot), GPT_CASE(probe_plot))
