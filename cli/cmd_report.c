/* SPDX-License-Identifier: MIT */
/* glossprint report (placeholder until its issue lands). */
#include "cli.h"

int
cmd_report(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error(CLI_USAGE, "report: not available yet");
}
