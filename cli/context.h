/* SPDX-License-Identifier: MIT */
/* The context every subcommand runs in, and the end of a run that commits its outputs. */
#ifndef GP_CLI_CONTEXT_H
#define GP_CLI_CONTEXT_H

#include "cli.h"

/* A context whose messages go to stderr as "glossprint: ..." lines (warnings and notes unless
 * quiet) and whose progress shows a bar when stderr is a terminal. It holds its outputs until
 * cli_finish, tracks its temporaries for the signal handlers, refuses to overwrite its inputs
 * and runs on as many threads as could be started. NULL on failure (reported). */
gp_ctx *cli_ctx_create(const cli_common *common);

/* Ends a run: with rc CLI_OK, puts every held output in place (an error is printed and its
 * exit code returned); otherwise removes them and returns rc. */
int cli_finish(gp_ctx *ctx, int rc);

#endif /* GP_CLI_CONTEXT_H */
