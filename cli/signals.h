/* SPDX-License-Identifier: MIT */
/* The signal handlers that remove the temporaries, and the library's temp callback that tells
 * them which exist. */
#ifndef GP_CLI_SIGNALS_H
#define GP_CLI_SIGNALS_H

#include "cli.h"

/* The library's temp callback: records the temporaries that exist (signals.c). */
void cli_temp_event(void *user, const char *path, int created);

/* Installs the handlers that remove the temporaries on SIGINT, SIGTERM and SIGHUP, and makes a
 * closed pipe a write error (EPIPE) instead of a silent death by SIGPIPE. Called first, on the
 * thread that will run the library: a fatal signal is handled there. */
void cli_signals_install(void);

#endif /* GP_CLI_SIGNALS_H */
