/* SPDX-License-Identifier: MIT */
/* glossprint eval (placeholder until its issue lands). */
#include "cli.h"

int
cmd_eval(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error(CLI_USAGE, "eval: not available yet");
}
