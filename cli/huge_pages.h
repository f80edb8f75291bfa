/* SPDX-License-Identifier: MIT */
/* Starting the command again with glibc's malloc asking for transparent huge pages. */
#ifndef GP_CLI_HUGE_PAGES_H
#define GP_CLI_HUGE_PAGES_H

#include "cli.h"

/* Starts the command again with glibc's malloc asking for transparent huge pages (huge_pages.c),
 * once; returns where that cannot or should not be done. */
void cli_huge_pages(char **argv);

#endif /* GP_CLI_HUGE_PAGES_H */
