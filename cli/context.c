/* SPDX-License-Identifier: MIT */
/* The context every subcommand runs in, and the end of a run that commits its outputs. */
#include "context.h"
#include "messages.h"
#include "signals.h"
#include "threads.h"

#include <stdio.h>

gp_ctx *
cli_ctx_create(const cli_common *common)
{
    const bool quiet = common && common->quiet;
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    cli_messages_attach(&config, quiet);
    config.threads = cli_threads_start(common ? common->threads : 0, quiet);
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
