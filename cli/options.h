/* SPDX-License-Identifier: MIT */
/* The shared options (--quiet, --threads, --adapt-white) and an option's value. */
#ifndef GP_CLI_OPTIONS_H
#define GP_CLI_OPTIONS_H

#include "cli.h"

/* Parses a shared option at argv[*i] (--quiet/-q, --threads N, --adapt-white) into `common`: 1 if
 * it was one
 * (*i moved past its value), 0 if not, -1 on a usage error already printed for `cmd`. */
int cli_common_option(cli_common *common, const char *cmd, int argc, char **argv, int *i);

/* The value of the option at argv[*i] into *out, *i moved past it; -1 to go on, or CLI_USAGE
 * after "OPTION needs a `what`" when the value is missing or empty. */
int cli_option_value(const char *cmd, int argc, char **argv, int *i, const char *what,
                     const char **out);

#endif /* GP_CLI_OPTIONS_H */
