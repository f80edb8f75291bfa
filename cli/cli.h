/* SPDX-License-Identifier: MIT */
/* What every file of the glossprint command shares: the exit codes, the subcommands' entry
 * points and the options they all take. Each of the other files has its own header. */
#ifndef GP_CLI_H
#define GP_CLI_H

#include "glossprint.h"

#include <stdbool.h>
#include <stdio.h>

/* Exit codes (docs/design.md, "Interfaces"): 0 success, 1 usage error, 2 bad input, 3 I/O or
 * resource failure. */
enum { CLI_OK = 0, CLI_USAGE = 1, CLI_BAD_INPUT = 2, CLI_IO = 3 };

/* Each subcommand: argv[0] is the subcommand's name. Returns the exit code. */
int cmd_info(int argc, char **argv);
int cmd_convert(int argc, char **argv);
int cmd_gamut(int argc, char **argv);
int cmd_print(int argc, char **argv);
int cmd_eval(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_report(int argc, char **argv);
int cmd_separate(int argc, char **argv);
int cmd_chart(int argc, char **argv);
int cmd_fit(int argc, char **argv);

/* Options every subcommand shares. */
typedef struct cli_common {
    bool quiet;       /* --quiet: no warnings, notes or progress */
    int threads;      /* --threads N; 0: default */
    bool adapt_white; /* --adapt-white: Bradford from a file's white to D65 */
} cli_common;

#endif /* GP_CLI_H */
