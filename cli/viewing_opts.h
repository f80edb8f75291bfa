/* SPDX-License-Identifier: MIT */
/* The viewing options that print, eval, render and gamut share (cli/viewing_opts.c). */
#ifndef GP_CLI_VIEWING_OPTS_H
#define GP_CLI_VIEWING_OPTS_H

#include "glossprint.h"

/* What cli_viewing_option made of an option. */
typedef enum cli_viewing_result {
    CLI_VIEWING_NOT_MINE = 0, /* not a viewing option: the caller handles it */
    CLI_VIEWING_HANDLED = 1,  /* stored in the config; the option took one value */
    CLI_VIEWING_ERROR = -1    /* a usage error, already printed for `cmd`: exit CLI_USAGE */
} cli_viewing_result;

/*
 * Parses one viewing option `name` (as typed, e.g. "--frames") with its `value` (NULL if the
 * command line ended) into `config`. Every viewing option takes one value. --probe's value is
 * borrowed: it must outlive the config (argv does). `cmd` names the subcommand in messages.
 */
cli_viewing_result cli_viewing_option(gp_viewing_config *config, const char *cmd, const char *name,
                                      const char *value);

/*
 * The same over argv: if argv[*i] is a viewing option ("--frames 20" or "--frames=20"), parses
 * it, moves *i past its value and returns HANDLED; NOT_MINE leaves *i alone.
 */
cli_viewing_result cli_viewing_parse(gp_viewing_config *config, const char *cmd, int argc,
                                     char **argv, int *i);

/* The options' help text, one line each, indented by two spaces. Borrowed (static). */
const char *cli_viewing_help(void);

/* `config` at the frames of `printed`, a print's viewing whose frames moved to where the print
 * shows them (its frames and their half angles, listed; the rest of config stays). */
void cli_viewing_where_shown(gp_viewing_config *config, const gp_viewing_config *printed);

#endif /* GP_CLI_VIEWING_OPTS_H */
