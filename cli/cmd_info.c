/* SPDX-License-Identifier: MIT */
/* glossprint info (placeholder). */
#include "cli.h"
int
cmd_info(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error(CLI_USAGE, "info: not available yet");
}
