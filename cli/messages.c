/* SPDX-License-Identifier: MIT */
/* The command's messages on stderr: one line each, control bytes escaped, below the progress
 * bar; the library's message and progress callbacks; the exit codes of the library's statuses. */
#include "messages.h"

#include <stdarg.h>
#include <stdio.h>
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

void
cli_messages_attach(gp_ctx_config *config, bool quiet)
{
    reporter.quiet = quiet;
    reporter.tty = isatty(STDERR_FILENO) != 0;
    config->message = on_message;
    config->message_user = &reporter;
    config->progress = on_progress;
    config->progress_user = &reporter;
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

int
cli_fail(gp_ctx *ctx, gp_status status)
{
    return cli_error(cli_exit_code(status), "%s", gp_ctx_last_error(ctx));
}
