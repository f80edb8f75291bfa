/* SPDX-License-Identifier: MIT */
/* Starting the threads OpenMP will use, as many as the system allows. */
#ifndef GP_CLI_THREADS_H
#define GP_CLI_THREADS_H

#include "cli.h"

/* Starts `requested` threads (0: OpenMP's default) as far as the system allows, warns unless
 * quiet when fewer could be started, and returns how many to use (threads.c). */
int cli_threads_start(int requested, bool quiet);

#endif /* GP_CLI_THREADS_H */
