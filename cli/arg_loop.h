/* SPDX-License-Identifier: MIT */
/* The one argument loop of the commands, and what each command's loop ends with: --help, the
 * shared options, unknown options and positional arguments. */
#ifndef GP_CLI_ARG_LOOP_H
#define GP_CLI_ARG_LOOP_H

#include "cli.h"
#include "render_setup.h"

/* A command's --help: its own text, then the viewing options' (viewing_opts.h) when it takes
 * them. */
typedef struct cli_help {
    const char *text;
    bool viewing;
} cli_help;

/* Prints a command's help to fp. */
void cli_help_print(const cli_help *help, FILE *fp);

/*
 * Every command parses its arguments the same way: one loop over argv (cli_parse_args; info's
 * and convert's, which share no option groups, are their own), each argument tried against the
 * shared options (viewing_opts.h, render_setup.h), then against the command's own, and last
 * against what all commands share, cli_shared_arg: --help/-h (prints `help`, returns CLI_OK),
 * --quiet/--threads/--adapt-white (cli_common_option), an unknown option (a usage error), and a
 * positional argument, which goes into the first empty one of pos[0..npos) ("unexpected
 * argument" once all are full). Returns -1 to go on, else the exit code.
 */
int cli_shared_arg(const char *cmd, int argc, char **argv, int *i, cli_common *common,
                   const cli_help *help, const char **pos, int npos);

/* How a command's arguments are parsed, for cli_parse_args. */
typedef struct cli_args {
    const char *cmd;
    /* The shared options tried first: render and report's (render_setup.h, which records the
     * viewing options; the ink map is then required), else the viewing options into `viewing`;
     * NULL: none. */
    struct cli_setup_args *setup;
    gp_viewing_config *viewing;
    /* The rest of argv[*i]: the command's own options, then cli_shared_arg. Returns -1 to go on
     * (*i moved past a value) or the exit code. */
    int (*own)(void *own_args, int argc, char **argv, int *i);
    void *own_args;
} cli_args;

/* The one argument loop of the commands, over argv[first..argc). Returns -1 to go on, else
 * the exit code. */
int cli_parse_args(const cli_args *spec, int argc, char **argv, int first);

#endif /* GP_CLI_ARG_LOOP_H */
