/* SPDX-License-Identifier: MIT */
/* glossprint print (placeholder until its issue lands). */
#include "cli.h"

int
cmd_print(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error(CLI_USAGE, "print: not available yet");
}
