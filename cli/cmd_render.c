/* SPDX-License-Identifier: MIT */
/* glossprint render (placeholder until its issue lands). */
#include "cli.h"

int
cmd_render(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error(CLI_USAGE, "render: not available yet");
}
