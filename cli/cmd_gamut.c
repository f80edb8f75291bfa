/* SPDX-License-Identifier: MIT */
/* glossprint gamut (placeholder until its issue lands). */
#include "cli.h"

int
cmd_gamut(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error(CLI_USAGE, "gamut: not available yet");
}
