/* SPDX-License-Identifier: MIT */
/* glossprint convert (placeholder). */
#include "cli.h"
int
cmd_convert(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error(CLI_USAGE, "convert: not available yet");
}
