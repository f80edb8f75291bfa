/* SPDX-License-Identifier: MIT */
/* Shared by the subcommands: the context with stderr reporting, exit codes, number parsing, and
 * what print and eval set up around the library's passes. */
#include "cli.h"
#include "render_setup.h"
#include "viewing_opts.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* What the message and progress callbacks of the command need. */
typedef struct cli_reporter {
    bool quiet;
    bool tty;
    bool bar_shown;
} cli_reporter;

/* The command is one process with one context at a time, so its reporter can be static. */
static cli_reporter reporter;

static void
clear_bar(void)
{
    if (reporter.bar_shown) {
        fputs("\r\033[K", stderr);
        reporter.bar_shown = false;
    }
}

/* Writes one line to stderr: the text with its control bytes (ESC, BEL, a newline, ..., DEL) as
 * \xHH, then a newline. A file name may hold any byte: raw, an ESC is a command to the
 * terminal and a newline breaks the one-line message. */
static void
put_line(const char *text)
{
    for (const unsigned char *c = (const unsigned char *)text; *c; c++)
        if (*c < 0x20 || *c == 0x7f)
            fprintf(stderr, "\\x%02x", *c);
        else
            fputc(*c, stderr);
    fputc('\n', stderr);
}

void
cli_line(const char *fmt, ...)
{
    char text[16384];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    put_line(text);
}

static void
on_message(void *user, gp_log_level level, gp_status status, const char *message)
{
    cli_reporter *r = user;
    (void)status;
    if (level != GP_LOG_ERROR && r->quiet)
        return;
    clear_bar();
    const char *prefix =
        level == GP_LOG_ERROR ? "" : (level == GP_LOG_WARNING ? "warning: " : "note: ");
    /* Errors are printed by the subcommand once it gives up, so that each is one line. */
    if (level != GP_LOG_ERROR)
        cli_line("glossprint: %s%s", prefix, message);
}

static int
on_progress(void *user, const char *stage, uint64_t done, uint64_t total)
{
    cli_reporter *r = user;
    if (r->quiet || !r->tty || total == 0)
        return 0;
    int width = 30, filled = (int)((double)done / (double)total * width);
    fprintf(stderr, "\r%-10s [%.*s%*s] %3d%%", stage, filled, "##############################",
            width - filled, "", (int)(100.0 * (double)done / (double)total));
    reporter.bar_shown = true;
    if (done >= total)
        clear_bar();
    return 0;
}

gp_ctx *
cli_ctx_create(const cli_common *common)
{
    reporter.quiet = common && common->quiet;
    reporter.tty = isatty(STDERR_FILENO) != 0;
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.message = on_message;
    config.message_user = &reporter;
    config.progress = on_progress;
    config.progress_user = &reporter;
    config.threads = cli_threads_start(common ? common->threads : 0, reporter.quiet);
    /* The temporaries are tracked so that a signal removes them (signals.c). */
    config.temp = cli_temp_event;
    /* No output of the command may replace one of its inputs, whichever option named it. */
    config.keep_inputs = 1;
    config.adaptation = common && common->adapt_white ? GP_ADAPT_BRADFORD : GP_ADAPT_NONE;
    gp_ctx *ctx = NULL;
    if (gp_ctx_create(&config, &ctx) != GP_OK) {
        fprintf(stderr, "glossprint: cannot create a context (out of memory)\n");
        return NULL;
    }
    /* A run's outputs appear together or not at all: cli_finish commits them. */
    gp_ctx_hold_outputs(ctx);
    return ctx;
}

int
cli_finish(gp_ctx *ctx, int rc)
{
    if (rc != CLI_OK) {
        gp_ctx_discard_outputs(ctx);
        return rc;
    }
    gp_status st = gp_ctx_commit_outputs(ctx);
    return st == GP_OK ? CLI_OK : cli_fail(ctx, st);
}

/* One line "glossprint: ..." on stderr, below any progress bar. */
static void
say(const char *fmt, va_list ap)
{
    clear_bar();
    char text[16384];
    vsnprintf(text, sizeof text, fmt, ap);
    cli_line("glossprint: %s", text);
}

void
cli_note(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    say(fmt, ap);
    va_end(ap);
}

int
cli_exit_code(gp_status status)
{
    switch (status) {
    case GP_OK:
        return CLI_OK;
    case GP_ERR_INVALID_ARG:
        return CLI_USAGE;
    case GP_ERR_BAD_INPUT:
    case GP_ERR_UNSUPPORTED:
    case GP_ERR_LIMIT:
        return CLI_BAD_INPUT;
    default:
        return CLI_IO;
    }
}

int
cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    clear_bar();
    char text[16384];
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    cli_line("glossprint %s: %s (see 'glossprint %s --help')", cmd, text, cmd);
    return CLI_USAGE;
}

int
cli_error(int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    say(fmt, ap);
    va_end(ap);
    return code;
}

bool
cli_parse_double(const char *s, double lo, double hi, double *out)
{
    if (!s || !*s)
        return false;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*end || errno || !isfinite(v) || v < lo || v > hi)
        return false;
    *out = v;
    return true;
}

bool
cli_parse_int(const char *s, long lo, long hi, long *out)
{
    if (!s || !*s)
        return false;
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (*end || errno || v < lo || v > hi)
        return false;
    *out = v;
    return true;
}

bool
cli_same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (strcmp(a, "-") == 0 || strcmp(b, "-") == 0)
        return false;
    if (stat(a, &sa) != 0 || stat(b, &sb) != 0)
        return false;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

void
cli_json_string(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\')
            fprintf(fp, "\\%c", *c);
        else if (*c < 0x20)
            fprintf(fp, "\\u%04x", *c);
        else
            fputc(*c, fp);
    }
    fputc('"', fp);
}

int
cli_common_option(cli_common *common, const char *cmd, int argc, char **argv, int *i)
{
    const char *arg = argv[*i];
    if (strcmp(arg, "--quiet") == 0 || strcmp(arg, "-q") == 0) {
        common->quiet = true;
        return 1;
    }
    if (strcmp(arg, "--adapt-white") == 0) {
        common->adapt_white = true;
        return 1;
    }
    if (strcmp(arg, "--threads") != 0)
        return 0;
    long n;
    if (*i + 1 >= argc || !cli_parse_int(argv[*i + 1], 1, 1024, &n)) {
        cli_usage_error(cmd, "--threads needs a number from 1 to 1024");
        return -1;
    }
    common->threads = (int)n;
    (*i)++;
    return 1;
}

void
cli_help_print(const cli_help *help, FILE *fp)
{
    fputs(help->text, fp);
    if (help->viewing)
        fputs(cli_viewing_help(), fp);
}

int
cli_shared_arg(const char *cmd, int argc, char **argv, int *i, cli_common *common,
               const cli_help *help, const char **pos, int npos)
{
    const char *arg = argv[*i];
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
        cli_help_print(help, stdout);
        return CLI_OK;
    }
    int shared = cli_common_option(common, cmd, argc, argv, i);
    if (shared != 0)
        return shared < 0 ? CLI_USAGE : -1;
    if (arg[0] == '-' && arg[1] != '\0')
        return cli_usage_error(cmd, "unknown option '%s'", arg);
    for (int k = 0; k < npos; k++)
        if (!pos[k]) {
            pos[k] = arg;
            return -1;
        }
    return cli_usage_error(cmd, "unexpected argument '%s'", arg);
}

int
cli_option_value(const char *cmd, int argc, char **argv, int *i, const char *what, const char **out)
{
    const char *val = *i + 1 < argc ? argv[*i + 1] : NULL;
    if (!val || !*val)
        return cli_usage_error(cmd, "%s needs %s", argv[*i], what);
    *out = val;
    (*i)++;
    return -1;
}

int
cli_parse_args(const cli_args *spec, int argc, char **argv, int first)
{
    for (int i = first; i < argc; i++) {
        int group = 0; /* 1: a shared option, handled; -1: a usage error, printed */
        if (spec->setup)
            group = cli_setup_parse(spec->setup, spec->cmd, argc, argv, &i);
        else if (spec->viewing)
            group = (int)cli_viewing_parse(spec->viewing, spec->cmd, argc, argv, &i);
        if (group < 0)
            return CLI_USAGE;
        if (group > 0)
            continue;
        int rc = spec->own(spec->own_args, argc, argv, &i);
        if (rc >= 0)
            return rc;
    }
    if (spec->setup && !spec->setup->inkmap)
        return cli_usage_error(spec->cmd, "needs an ink map");
    return -1;
}

int
cli_fail(gp_ctx *ctx, gp_status status)
{
    return cli_error(cli_exit_code(status), "%s", gp_ctx_last_error(ctx));
}

const char *
cli_overwritten_input(const char *output, const char *const *inputs, int n)
{
    if (strcmp(output, "-") == 0) /* standard output replaces no file */
        return NULL;
    for (int k = 0; k < n; k++)
        if (inputs[k] && (strcmp(inputs[k], output) == 0 || cli_same_file(inputs[k], output)))
            return inputs[k];
    return NULL;
}

char *
cli_absolute(const char *path)
{
    if (strcmp(path, "-") == 0)
        return NULL;
    char *real = realpath(path, NULL);
    if (real)
        return real;
    size_t n = strlen(path) + 1;
    char *copy = malloc(n);
    if (copy)
        memcpy(copy, path, n);
    return copy;
}

/* The report beside an output: INKS.tif -> INKS.json, JOB.pdf -> JOB.json. NULL for standard
 * output, a device or a FIFO, which have no folder of their own to put it in (/dev/null.json). */
char *
cli_report_beside(const char *output)
{
    struct stat sb;
    if (strcmp(output, "-") == 0 || (stat(output, &sb) == 0 && !S_ISREG(sb.st_mode)))
        return NULL;
    size_t len = strlen(output);
    const char *dot = strrchr(output, '.'), *slash = strrchr(output, '/');
    if (dot && (!slash || dot > slash) && dot != output)
        len = (size_t)(dot - output);
    char *p = malloc(len + sizeof ".json");
    if (!p)
        return NULL;
    memcpy(p, output, len);
    memcpy(p + len, ".json", sizeof ".json");
    return p;
}

const char *
cli_report_path(const char *given, const char *output, char **owned)
{
    *owned = given ? NULL : cli_report_beside(output);
    return given ? given : *owned;
}

gp_status
cli_reader_rows(void *reader, int32_t y0, int32_t rows, float *rgb)
{
    return gp_image_reader_read(reader, y0, rows, rgb);
}

gp_status
cli_image_rows(void *image, int32_t y0, int32_t rows, float *rgb)
{
    size_t row = (size_t)gp_image_width(image) * 3;
    memcpy(rgb, gp_image_pixels_const(image) + (size_t)y0 * row, (size_t)rows * row * sizeof *rgb);
    return GP_OK;
}

gp_status
cli_ink_rows(void *reader, int32_t y0, int32_t rows, uint8_t *inks)
{
    return gp_inkmap_reader_read(reader, y0, rows, inks);
}

void
cli_press_paths(cli_press *press, const char *gamut_path, gp_viewing_config *viewing)
{
    memset(press, 0, sizeof *press);
    press->probe_abs = viewing->probe_path ? cli_absolute(viewing->probe_path) : NULL;
    press->gamut_abs = gamut_path ? cli_absolute(gamut_path) : NULL;
    if (press->probe_abs)
        viewing->probe_path = press->probe_abs;
}

gp_status
cli_press_open(gp_ctx *ctx, cli_press *press, const char *gamut_path, gp_viewing_config *viewing)
{
    gp_status st = gamut_path ? gp_gamut_load(ctx, gamut_path, &press->gamut)
                              : gp_gamut_virtual(ctx, NULL, 16, &press->gamut);
    if (st == GP_OK)
        st = gp_viewing_fit_gamut(ctx, viewing, press->gamut);
    if (st == GP_OK)
        st = gp_viewing_create(ctx, viewing, &press->viewing);
    return st;
}

gp_status
cli_press_report(gp_ctx *ctx, const cli_press *press, const char *path, const char *input,
                 const char *gamut_path, const char *inkmap_path, double read_s,
                 double appearance_s, const gp_solution *sol)
{
    char *input_abs = cli_absolute(input);
    gp_report_source src = GP_REPORT_SOURCE_INIT;
    src.input_path = input_abs ? input_abs : input;
    src.gamut_path = press->gamut_abs ? press->gamut_abs : gamut_path;
    src.gamut = press->gamut;
    src.viewing = press->viewing;
    src.inkmap_path = inkmap_path;
    /* The digest of the map as this run leaves it (held, not yet committed); a map read from a
     * stream has none, and its report then records only the path. */
    char sha[GP_SHA256_HEX_SIZE];
    if (inkmap_path && gp_file_sha256(ctx, inkmap_path, sha) == GP_OK)
        src.inkmap_sha256 = sha;
    else
        gp_ctx_clear_error(ctx);
    src.read_s = read_s;
    src.appearance_s = appearance_s;
    gp_status st = gp_report_write(ctx, path, &src, sol);
    free(input_abs);
    return st;
}

void
cli_press_close(cli_press *press)
{
    gp_appearance_destroy(press->appearance);
    gp_viewing_destroy(press->viewing);
    gp_gamut_destroy(press->gamut);
    free(press->probe_abs);
    free(press->gamut_abs);
    memset(press, 0, sizeof *press);
}

int
cli_check_pair(gp_ctx *ctx, const char *inkmap, const char *json, const gp_report_info *info,
               bool beside)
{
    if (!info->inkmap_sha256[0] || strcmp(inkmap, "-") == 0)
        return CLI_OK; /* a report from before digests, or a map that cannot be read twice */
    if (!beside && !(info->inkmap_path && cli_same_file(info->inkmap_path, inkmap)))
        return CLI_OK; /* the report of another map, named on purpose */
    char sha[GP_SHA256_HEX_SIZE];
    if (gp_file_sha256(ctx, inkmap, sha) != GP_OK) {
        gp_ctx_clear_error(ctx);
        return CLI_OK; /* a FIFO or device: read once, by the command */
    }
    if (strcmp(sha, info->inkmap_sha256) == 0)
        return CLI_OK;
    return cli_error(CLI_BAD_INPUT,
                     "%s: describes another ink map than %s (its sha256 %.12s..., the map's "
                     "%.12s...): the two were not written by one run (print again, or name the "
                     "map's own report)",
                     json, inkmap, info->inkmap_sha256, sha);
}

int
cli_check_report_beside(gp_ctx *ctx, const char *inkmap)
{
    char *json = cli_report_beside(inkmap);
    struct stat sb;
    int rc = CLI_OK;
    if (json && stat(json, &sb) == 0 && S_ISREG(sb.st_mode)) {
        gp_report_info info = GP_REPORT_INFO_INIT;
        /* a file there that is no report of a print is not this command's business */
        if (gp_report_read(ctx, json, &info) == GP_OK)
            rc = cli_check_pair(ctx, inkmap, json, &info, true);
        else
            gp_ctx_clear_error(ctx);
        gp_report_info_clear(ctx, &info);
    }
    free(json);
    return rc;
}
