/* SPDX-License-Identifier: MIT */
/* The gamut: grids of any levels, the multilinear blend, and the CSV format with every defect
 * reported by line. */
#include "gptest.h"
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *header = "r,g,b,w,rd_r,rd_g,rd_b,rs_r,rs_g,rs_b,alpha_r,alpha_g,alpha_b\n";

/* A gamut on the given levels whose parameters are distinct, awkward floats. */
static gp_gamut *
make_gamut(gp_ctx *ctx, const int count[4])
{
    gp_gamut_levels lv;
    memset(&lv, 0, sizeof lv);
    for (int c = 0; c < 4; c++) {
        lv.count[c] = count[c];
        for (int i = 0; i < count[c]; i++)
            /* uneven: a square law, always strictly increasing */
            lv.value[c][i] = (float)(255.0 * i * i / ((count[c] - 1.0) * (count[c] - 1.0)));
    }
    gp_gamut *g;
    GPT_OK(gp_gamut_create(ctx, &lv, &g));
    gp_ward *s = gp_gamut_samples(g);
    for (size_t k = 0; k < gp_gamut_sample_count(g); k++)
        for (int ch = 0; ch < 3; ch++) {
            s[k].rho_d[ch] = (float)(0.1 + 0.3 * sin((double)k * 0.7 + ch)) * 0.5f + 0.2f;
            s[k].rho_s[ch] = (float)(1.0 / 3.0 + 1e-7 * (double)k);
            s[k].alpha[ch] = (float)(0.01 + 0.001 * (double)((k * 7 + (size_t)ch) % 97));
        }
    return g;
}

/* Writes a CSV of the 2x2x2x2 grid {0,255}^4 with `edit` applied: the row (1-based, after the
 * header) given by edit_row is replaced by edit_text (NULL: removed). */
static const char *
write_grid(const char *name, const char *head, int edit_row, const char *edit_text)
{
    const char *path = gpt_tmp(name);
    FILE *fp = fopen(path, "w");
    GPT_REQUIRE(fp != NULL);
    fputs(head ? head : header, fp);
    for (int i = 0; i < 16; i++) {
        if (i + 1 == edit_row) {
            if (edit_text)
                fputs(edit_text, fp);
            continue;
        }
        fprintf(fp, "%d,%d,%d,%d,0.1,0.2,0.3,0.5,0.5,0.5,0.05,0.06,0.07\n", (i >> 3) & 1 ? 255 : 0,
                (i >> 2) & 1 ? 255 : 0, (i >> 1) & 1 ? 255 : 0, i & 1 ? 255 : 0);
    }
    fclose(fp);
    return path;
}

static void
expect_bad(const char *path, const char *substring)
{
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g = (gp_gamut *)1;
    gp_status st = gp_gamut_load(ctx, path, &g);
    GPT_CHECK_MSG(st == GP_ERR_BAD_INPUT, "status %s for %s", gp_status_name(st), substring);
    GPT_CHECK(g == NULL);
    const char *msg = gp_ctx_last_error(ctx);
    GPT_CHECK_MSG(strstr(msg, substring) != NULL, "'%s' lacks '%s'", msg, substring);
    GPT_CHECK_MSG(strstr(msg, path) == msg, "'%s' does not start with the path", msg);
    gpt_ctx_destroy(ctx);
}

GP_TEST(levels_and_index)
{
    gp_ctx *ctx = gpt_ctx();
    const int count[4] = {3, 5, 2, 4};
    gp_gamut *g = make_gamut(ctx, count);
    GPT_CHECK(gp_gamut_sample_count(g) == 3 * 5 * 2 * 4);
    const gp_gamut_levels *lv = gp_gamut_get_levels(g);
    /* k = ((ir * nG + ig) * nB + ib) * nW + iw */
    float ink[4];
    size_t k = ((2 * 5 + 3) * 2 + 1) * 4 + 2;
    gp_gamut_sample_ink(g, k, ink);
    GPT_CHECK(ink[0] == lv->value[0][2] && ink[1] == lv->value[1][3]);
    GPT_CHECK(ink[2] == lv->value[2][1] && ink[3] == lv->value[3][2]);
    gp_gamut_destroy(g);
    /* bad grids */
    gp_gamut_levels bad;
    memset(&bad, 0, sizeof bad);
    for (int c = 0; c < 4; c++) {
        bad.count[c] = 2;
        bad.value[c][1] = 255;
    }
    bad.count[2] = 1;
    GPT_CHECK(gp_gamut_create(ctx, &bad, &g) == GP_ERR_INVALID_ARG && g == NULL);
    bad.count[2] = 257;
    GPT_CHECK(gp_gamut_create(ctx, &bad, &g) == GP_ERR_INVALID_ARG);
    bad.count[2] = 2;
    bad.value[1][1] = 0; /* not increasing */
    GPT_CHECK(gp_gamut_create(ctx, &bad, &g) == GP_ERR_INVALID_ARG);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "increasing") != NULL);
    bad.value[1][1] = 256;
    GPT_CHECK(gp_gamut_create(ctx, &bad, &g) == GP_ERR_INVALID_ARG);
    gpt_ctx_destroy(ctx);
}

GP_TEST(blend)
{
    gp_ctx *ctx = gpt_ctx();
    const int count[4] = {4, 3, 5, 6};
    gp_gamut *g = make_gamut(ctx, count);
    const gp_gamut_levels *lv = gp_gamut_get_levels(g);
    const gp_ward *s = gp_gamut_samples_const(g);
    gp_blend b;
    /* On a node: one sample, weight 1. */
    float node[4];
    gp_gamut_sample_ink(g, 77, node);
    gp_gamut_blend(g, node, &b);
    GPT_CHECK(b.count == 1 && b.index[0] == 77 && b.weight[0] == 1.0f);
    /* Inside a cell: 16 samples, weights sum to 1, and the blend reproduces each coordinate
     * (multilinear interpolation is exact for the coordinates themselves). */
    unsigned seed = 7;
    for (int trial = 0; trial < 200; trial++) {
        float ink[4];
        for (int c = 0; c < 4; c++)
            ink[c] = (float)(rand_r(&seed) % 25500) / 100.0f;
        gp_gamut_blend(g, ink, &b);
        double sum = 0, x[4] = {0, 0, 0, 0};
        for (int i = 0; i < b.count; i++) {
            GPT_CHECK(b.weight[i] > 0 && b.index[i] < gp_gamut_sample_count(g));
            float at[4];
            gp_gamut_sample_ink(g, b.index[i], at);
            for (int c = 0; c < 4; c++)
                x[c] += b.weight[i] * at[c];
            sum += b.weight[i];
        }
        GPT_NEAR(sum, 1.0, 1e-6);
        for (int c = 0; c < 4; c++)
            GPT_NEAR(x[c], ink[c], 2e-4);
        GPT_CHECK(b.count <= 16);
    }
    /* On an edge (two coordinates on nodes): 4 samples. */
    float edge[4] = {lv->value[0][1], 10.0f, lv->value[2][2], 200.0f};
    gp_gamut_blend(g, edge, &b);
    GPT_CHECK(b.count == 4);
    /* Outside the grid: clamped to the boundary. */
    float out[4] = {-5, 300, 0, 255};
    gp_gamut_blend(g, out, &b);
    GPT_CHECK(b.count == 1);
    float at[4];
    gp_gamut_sample_ink(g, b.index[0], at);
    GPT_CHECK(at[0] == 0 && at[1] == 255 && at[2] == 0 && at[3] == 255);
    (void)s;
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(csv_round_trip)
{
    gp_ctx *ctx = gpt_ctx();
    const int shapes[3][4] = {{2, 2, 2, 2}, {3, 7, 2, 5}, {256, 2, 2, 2}};
    for (int s = 0; s < 3; s++) {
        gp_gamut *g = make_gamut(ctx, shapes[s]), *back;
        const char *path = gpt_tmp("round.csv");
        GPT_OK(gp_gamut_save(ctx, g, path));
        GPT_OK(gp_gamut_load(ctx, path, &back));
        GPT_REQUIRE(gp_gamut_sample_count(back) == gp_gamut_sample_count(g));
        GPT_CHECK(memcmp(gp_gamut_get_levels(g), gp_gamut_get_levels(back),
                         sizeof(gp_gamut_levels)) == 0);
        GPT_CHECK(memcmp(gp_gamut_samples_const(g), gp_gamut_samples_const(back),
                         gp_gamut_sample_count(g) * sizeof(gp_ward)) == 0);
        gp_gamut_destroy(g);
        gp_gamut_destroy(back);
    }
    gpt_ctx_destroy(ctx);
}

GP_TEST(csv_any_order_and_shuffled)
{
    /* Columns in another order, rows shuffled, CRLF, quotes and blanks: still the grid. */
    const char *path = gpt_tmp("order.csv");
    FILE *fp = fopen(path, "w");
    GPT_REQUIRE(fp != NULL);
    fputs("\"w\",b,g,r,alpha_b,alpha_g,alpha_r,rs_b,rs_g,rs_r,rd_b,rd_g,rd_r\r\n", fp);
    for (int i = 15; i >= 0; i--)
        fprintf(fp, "%d, %d,%d,%d,0.3,0.2,0.1,0.6,0.5,0.4,0.03,0.02,%d\r\n", i & 1 ? 255 : 0,
                (i >> 1) & 1 ? 255 : 0, (i >> 2) & 1 ? 255 : 0, (i >> 3) & 1 ? 128 : 0, i);
    fputs("\r\n", fp);
    fclose(fp);
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    GPT_OK(gp_gamut_load(ctx, path, &g));
    const gp_gamut_levels *lv = gp_gamut_get_levels(g);
    GPT_CHECK(lv->count[0] == 2 && lv->value[0][1] == 128);
    const gp_ward *s = gp_gamut_samples_const(g);
    for (size_t k = 0; k < 16; k++) {
        /* i encoded r in bit 3 .. w in bit 0, which is k's own order */
        GPT_CHECK(s[k].rho_d[0] == (float)k);
        GPT_CHECK(s[k].alpha[2] == 0.3f && s[k].rho_s[0] == 0.4f);
    }
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST(csv_defects)
{
    expect_bad(
        write_grid("h1.csv", "r,g,b,w,rd_r,rd_g,rd_b,rs_r,rs_g,rs_b,alpha_r,alpha_g\n", 0, NULL),
        "line 1: missing column 'alpha_b'");
    expect_bad(write_grid("h2.csv",
                          "r,g,b,w,rd_r,rd_g,rd_b,rs_r,rs_g,rs_b,alpha_r,alpha_g,alpha_x\n", 0,
                          NULL),
               "line 1: unknown column 'alpha_x'");
    expect_bad(
        write_grid("h3.csv", "r,g,b,w,rd_r,rd_g,rd_b,rs_r,rs_g,rs_b,alpha_r,alpha_g,r\n", 0, NULL),
        "line 1: column 'r' appears twice");
    expect_bad(write_grid("n1.csv", NULL, 3, "0,0,255,0,0.1,zero,0.3,0.5,0.5,0.5,0.05,0.06,0.07\n"),
               "line 4: rd_g 'zero' is not a number");
    expect_bad(write_grid("n2.csv", NULL, 5, "0,255,0,0,0.1,0.2,0.3,0.5,0.5,0.5,0.05,0.06\n"),
               "line 6: 12 fields, expected 13");
    expect_bad(write_grid("i1.csv", NULL, 2, "0,0,0,256,0.1,0.2,0.3,0.5,0.5,0.5,0.05,0.06,0.07\n"),
               "line 3: ink w = 256 is outside 0-255");
    expect_bad(write_grid("i2.csv", NULL, 2, "-1,0,0,255,0.1,0.2,0.3,0.5,0.5,0.5,0.05,0.06,0.07\n"),
               "line 3: ink r = -1 is outside 0-255");
    expect_bad(write_grid("d1.csv", NULL, 9, "0,0,0,0,0.1,0.2,0.3,0.5,0.5,0.5,0.05,0.06,0.07\n"),
               "line 10: duplicate ink r=0 g=0 b=0 w=0 (first on line 2)");
    expect_bad(write_grid("g1.csv", NULL, 7, NULL),
               "hole in the grid: no row for r=0 g=255 b=255 w=0");
    expect_bad(
        write_grid("p1.csv", NULL, 4, "0,0,255,255,0.1,0.2,-0.3,0.5,0.5,0.5,0.05,0.06,0.07\n"),
        "line 5: rd_b = -0.3 is negative");
    expect_bad(
        write_grid("p2.csv", NULL, 4, "0,0,255,255,0.1,0.2,0.3,inf,0.5,0.5,0.05,0.06,0.07\n"),
        "line 5: rs_r is inf (must be finite)");
    expect_bad(
        write_grid("p3.csv", NULL, 4, "0,0,255,255,0.1,0.2,0.3,0.5,0.5,nan,0.05,0.06,0.07\n"),
        "line 5: rs_b is nan (must be finite)");
    expect_bad(
        write_grid("a1.csv", NULL, 16, "255,255,255,255,0.1,0.2,0.3,0.5,0.5,0.5,0,0.06,0.07\n"),
        "line 17: alpha_r = 0 (roughness must be > 0)");
    expect_bad(
        write_grid("a2.csv", NULL, 16, "255,255,255,255,0.1,0.2,0.3,0.5,0.5,0.5,0.05,-0.06,0.07\n"),
        "line 17: alpha_g = -0.06 (roughness must be > 0)");
    expect_bad(write_grid("e1.csv", "\n", 0, NULL), "line 2: the header must be the first line");
    /* a single level of one ink */
    const char *one = gpt_tmp("one.csv");
    FILE *fp = fopen(one, "w");
    GPT_REQUIRE(fp != NULL);
    fputs(header, fp);
    for (int i = 0; i < 8; i++)
        fprintf(fp, "%d,%d,%d,7,0.1,0.2,0.3,0.5,0.5,0.5,0.05,0.06,0.07\n", (i >> 2) & 1 ? 255 : 0,
                (i >> 1) & 1 ? 255 : 0, i & 1 ? 255 : 0);
    fclose(fp);
    expect_bad(one, "ink w has only 1 level");
    /* a few hundred rows spanning a grid of 71 million: the hole is named without allocating
     * the grid */
    const char *huge = gpt_tmp("huge.csv");
    fp = fopen(huge, "w");
    GPT_REQUIRE(fp != NULL);
    fputs(header, fp);
    for (int i = 0; i < 256; i++)
        fprintf(fp, "%d,%d,%d,%d,0.1,0.2,0.3,0.5,0.5,0.5,0.05,0.06,0.07\n", i, i, i % 33, i % 33);
    fclose(fp);
    expect_bad(huge, "hole in the grid: no row for r=0 g=0 b=0 w=1 (the 256 x 256 x 33 x 33");
    /* I/O errors are not bad input */
    gp_ctx *ctx = gpt_ctx();
    gp_gamut *g;
    GPT_CHECK(gp_gamut_load(ctx, gpt_tmp("missing.csv"), &g) == GP_ERR_IO);
    GPT_CHECK(strstr(gp_ctx_last_error(ctx), "missing.csv") != NULL);
    gpt_ctx_destroy(ctx);
}

GP_TEST(allocation_failures)
{
    const char *path = write_grid("alloc.csv", NULL, 0, NULL);
    for (long n = 1; n < 40; n++) {
        gp_ctx *ctx = gpt_ctx();
        gpt_fail_allocation(n);
        gp_gamut *g = NULL;
        gp_status st = gp_gamut_load(ctx, path, &g);
        gpt_fail_allocation(0);
        GPT_CHECK(st == GP_OK || st == GP_ERR_NOMEM);
        GPT_CHECK((st == GP_OK) == (g != NULL));
        gp_gamut_destroy(g);
        gpt_ctx_destroy(ctx);
        if (st == GP_OK)
            break;
    }
}

GP_TEST(save_failure_leaves_nothing)
{
    gp_ctx *ctx = gpt_ctx();
    const int count[4] = {2, 2, 2, 2};
    gp_gamut *g = make_gamut(ctx, count);
    GPT_CHECK(gp_gamut_save(ctx, g, gpt_tmp("no/such/dir/x.csv")) == GP_ERR_IO);
    gp_gamut_destroy(g);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(levels_and_index), GPT_CASE(blend), GPT_CASE(csv_round_trip),
             GPT_CASE(csv_any_order_and_shuffled), GPT_CASE(csv_defects),
             GPT_CASE(allocation_failures), GPT_CASE(save_failure_leaves_nothing))
