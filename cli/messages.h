/* SPDX-License-Identifier: MIT */
/* The command's messages on stderr: one line each, control bytes escaped, below the progress
 * bar; the library's message and progress callbacks; the exit codes of the library's statuses. */
#ifndef GP_CLI_MESSAGES_H
#define GP_CLI_MESSAGES_H

#include "cli.h"

/* Sends the library's messages (warnings and notes unless quiet; errors are printed by the
 * command once it gives up) and its progress (a bar when stderr is a terminal) of a context made
 * from `config` to stderr. */
void cli_messages_attach(gp_ctx_config *config, bool quiet);

/* Prints "glossprint: message" (a warning or note outside the library). */
void cli_note(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* One line on stderr, formatted, its control bytes written as \xHH (a file name may hold an
 * ESC or a newline), and a newline. */
void cli_line(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* The exit code for a library status (the one place the mapping lives). */
int cli_exit_code(gp_status status);

/* Prints the context's last error as one line and returns the status's exit code. */
int cli_fail(gp_ctx *ctx, gp_status status);

/* Prints "glossprint CMD: message" and a hint to use --help; returns CLI_USAGE. */
int cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Prints "glossprint: message" for an error outside the library and returns `code`. */
int cli_error(int code, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#endif /* GP_CLI_MESSAGES_H */
