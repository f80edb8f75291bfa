/* SPDX-License-Identifier: MIT */
/* The one argument loop of the commands, and what each command's loop ends with: --help, the
 * shared options, unknown options and positional arguments. */
#include "arg_loop.h"
#include "messages.h"
#include "options.h"
#include "render_setup.h"
#include "viewing_opts.h"

#include <stdio.h>
#include <string.h>

void
cli_help_print(const cli_help *help, FILE *fp)
{
    fputs(help->text, fp);
    if (help->viewing)
        fputs(cli_viewing_help(), fp);
}

int
cli_shared_arg(const char *cmd, int argc, char **argv, int *i, cli_common *common,
               const cli_help *help, const char **pos, int npos)
{
    const char *arg = argv[*i];
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
        cli_help_print(help, stdout);
        return CLI_OK;
    }
    int shared = cli_common_option(common, cmd, argc, argv, i);
    if (shared != 0)
        return shared < 0 ? CLI_USAGE : -1;
    if (arg[0] == '-' && arg[1] != '\0')
        return cli_usage_error(cmd, "unknown option '%s'", arg);
    for (int k = 0; k < npos; k++)
        if (!pos[k]) {
            pos[k] = arg;
            return -1;
        }
    return cli_usage_error(cmd, "unexpected argument '%s'", arg);
}

int
cli_parse_args(const cli_args *spec, int argc, char **argv, int first)
{
    for (int i = first; i < argc; i++) {
        int group = 0; /* 1: a shared option, handled; -1: a usage error, printed */
        if (spec->setup)
            group = cli_setup_parse(spec->setup, spec->cmd, argc, argv, &i);
        else if (spec->viewing)
            group = (int)cli_viewing_parse(spec->viewing, spec->cmd, argc, argv, &i);
        if (group < 0)
            return CLI_USAGE;
        if (group > 0)
            continue;
        int rc = spec->own(spec->own_args, argc, argv, &i);
        if (rc >= 0)
            return rc;
    }
    if (spec->setup && !spec->setup->inkmap)
        return cli_usage_error(spec->cmd, "needs an ink map");
    return -1;
}
