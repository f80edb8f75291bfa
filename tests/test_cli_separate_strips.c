/* SPDX-License-Identifier: MIT */
/*
 * print --separate fed strip by strip: the command's cli_separate_begin/rows/end (built from
 * cli/ into this test) give the job cli_separate_inkmap gives, with its report, held by the
 * run's context; a failed strip is printed once and leaves nothing; a run that fails elsewhere
 * removes the job.
 */
#include "cli.h"
#include "septest.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#define PRESS GP_SEPARATE_DEFAULT_PRESS_PROFILE

static void
need_press(void)
{
    if (!gpt_file_exists(PRESS))
        gpt_skip(PRESS " is missing (apt-get install libgs-common; scripts/install-deps.sh)");
}

static gp_inkmap *
ramp_map(gp_ctx *ctx, int32_t w, int32_t h)
{
    gp_inkmap *m;
    GPT_OK(gp_inkmap_create(ctx, w, h, &m));
    uint8_t *d = gp_inkmap_data(m);
    for (size_t i = 0; i < (size_t)w * (size_t)h * 4; i++)
        d[i] = (uint8_t)(i * 7 % 251);
    return m;
}

/* What the command prints to stderr while a capture is on. */
typedef struct capture {
    int saved;
    char path[1024];
    char text[4096];
} capture;

static void
capture_begin(capture *c)
{
    snprintf(c->path, sizeof c->path, "%s.stderr-capture", gpt_tmpdir());
    fflush(stderr);
    c->saved = dup(STDERR_FILENO);
    int fd = open(c->path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    GPT_REQUIRE(c->saved >= 0 && fd >= 0);
    dup2(fd, STDERR_FILENO);
    close(fd);
}

static const char *
capture_end(capture *c)
{
    fflush(stderr);
    dup2(c->saved, STDERR_FILENO);
    close(c->saved);
    size_t n = 0;
    uint8_t *text = sep_slurp(c->path, &n);
    GPT_REQUIRE(text != NULL);
    snprintf(c->text, sizeof c->text, "%s", (const char *)text);
    free(text);
    remove(c->path);
    return c->text;
}

static int
count_lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

GP_TEST(strips_give_the_job_of_the_whole_map)
{
    need_press();
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = ramp_map(ctx, 97, 150);
    char inks[1024], whole_dir[1024], whole[1100], job[1024], report[1024];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("inks.tif"));
    snprintf(whole_dir, sizeof whole_dir, "%s", gpt_tmp("whole"));
    GPT_REQUIRE(mkdir(whole_dir, 0700) == 0);
    snprintf(whole, sizeof whole, "%s/job.tif", whole_dir);
    snprintf(job, sizeof job, "%s", gpt_tmp("job.tif"));
    snprintf(report, sizeof report, "%s", gpt_tmp("job-tif.json"));
    gp_ctx_hold_outputs(ctx);
    GPT_CHECK(cli_separate_inkmap(ctx, m, inks, whole, 0, true) == CLI_OK);

    cli_separation *s = NULL;
    GPT_CHECK(cli_separate_begin(ctx, inks, job, NULL, 97, 150, 0, false, &s) == CLI_OK && s);
    const int32_t heights[] = {5, 1, 70, 33, 41};
    const uint8_t *data = gp_inkmap_data_const(m);
    for (int32_t y = 0, k = 0; y < 150; y += heights[k++])
        GPT_CHECK(cli_separate_rows(s, heights[k], data + (size_t)y * 97 * 4) == CLI_OK);
    capture c;
    capture_begin(&c);
    char done[CLI_DONE_LINE];
    int rc = cli_separate_end(s, true, done);
    const char *said = capture_end(&c);
    GPT_CHECK(rc == CLI_OK);
    /* the line on the job is the caller's to print once the outputs are in place */
    GPT_CHECK_MSG(said[0] == '\0', "%s", said);
    GPT_CHECK_MSG(strstr(done, "job.tif: TIFF 97x150") != NULL && !strchr(done, '\n'), "%s", done);
    /* held with the run's other outputs until the run commits */
    GPT_CHECK(!gpt_file_exists(job) && !gpt_file_exists(report));
    GPT_OK(gp_ctx_commit_outputs(ctx));
    size_t na = 0, nb = 0, nr = 0;
    uint8_t *a = sep_slurp(whole, &na), *b = sep_slurp(job, &nb), *r = sep_slurp(report, &nr);
    GPT_REQUIRE(a && b && r);
    GPT_CHECK(na == nb && na > 1000 && memcmp(a, b, na) == 0);
    GPT_CHECK(strstr((const char *)r, "\"pixels\": 14550") != NULL);
    GPT_CHECK(strstr((const char *)r, "inks.tif") != NULL); /* the report's source */
    free(a);
    free(b);
    free(r);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST(a_failed_strip_is_printed_once_and_leaves_nothing)
{
    need_press();
    gp_ctx *ctx = gpt_ctx();
    gp_inkmap *m = ramp_map(ctx, 20, 30);
    const uint8_t *data = gp_inkmap_data_const(m);
    char inks[1024], job[1024];
    snprintf(inks, sizeof inks, "%s", gpt_tmp("inks.tif"));
    snprintf(job, sizeof job, "%s", gpt_tmp("job.pdf"));
    gp_ctx_hold_outputs(ctx);
    cli_separation *s = NULL;
    GPT_CHECK(cli_separate_begin(ctx, inks, job, NULL, 20, 30, 0, true, &s) == CLI_OK);
    GPT_CHECK(cli_separate_rows(s, 20, data) == CLI_OK);
    capture c;
    capture_begin(&c);
    int first = cli_separate_rows(s, 11, data); /* one row too many */
    int again = cli_separate_rows(s, 10, data);
    char done[CLI_DONE_LINE];
    int ended = cli_separate_end(s, true, done);
    const char *said = capture_end(&c);
    GPT_CHECK(first == CLI_USAGE && again == CLI_USAGE && ended == CLI_USAGE);
    GPT_CHECK_MSG(count_lines(said) == 1 && strstr(said, "job.pdf: ") &&
                      strstr(said, "more rows than it has"),
                  "%s", said);
    GPT_OK(gp_ctx_commit_outputs(ctx));
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 0);

    /* the run failed elsewhere: the job goes, quietly */
    gp_ctx_hold_outputs(ctx);
    GPT_CHECK(cli_separate_begin(ctx, inks, job, NULL, 20, 30, 0, false, &s) == CLI_OK);
    GPT_CHECK(cli_separate_rows(s, 7, data) == CLI_OK);
    capture_begin(&c);
    ended = cli_separate_end(s, false, done);
    said = capture_end(&c);
    GPT_CHECK(ended == CLI_OK && said[0] == '\0' && done[0] == '\0');
    GPT_CHECK(cli_separate_end(NULL, true, done) == CLI_OK);
    GPT_OK(gp_ctx_commit_outputs(ctx));
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 0);

    /* the job may not replace the ink map, nor its report the ink map */
    capture_begin(&c);
    int same = cli_separate_begin(ctx, inks, inks, NULL, 20, 30, 0, false, &s);
    GPT_CHECK(s == NULL);
    int report = cli_separate_begin(ctx, gpt_tmp("job-pdf.json"), job, NULL, 20, 30, 0, false, &s);
    said = capture_end(&c);
    GPT_CHECK(same == CLI_USAGE && report == CLI_USAGE && s == NULL);
    GPT_CHECK_MSG(strstr(said, "would overwrite the ink map") &&
                      strstr(said, "report would overwrite"),
                  "%s", said);
    GPT_CHECK(gpt_dir_count(gpt_tmpdir()) == 0);
    gp_inkmap_destroy(m);
    gpt_ctx_destroy(ctx);
}

GP_TEST_MAIN(GPT_CASE(strips_give_the_job_of_the_whole_map),
             GPT_CASE(a_failed_strip_is_printed_once_and_leaves_nothing))
