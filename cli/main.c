/* SPDX-License-Identifier: MIT */
/* The glossprint command: finds the subcommand and runs it. */
#include "cli.h"
#include "huge_pages.h"
#include "messages.h"
#include "signals.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static const struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} commands[] = {
    {"info", cmd_info, "describe HDR images (format, size, luminance, dynamic range)"},
    {"convert", cmd_convert, "convert an image between EXR, HDR, PFM, PNG and TIFF"},
    {"gamut", cmd_gamut, "make, inspect, plot and tabulate ink gamuts"},
    {"print", cmd_print, "optimize an ink map that prints an HDR image"},
    {"eval", cmd_eval, "score an ink map against an HDR image"},
    {"render", cmd_render, "simulate how a print looks under moving light"},
    {"report", cmd_report, "write a self-contained HTML report with a live viewer"},
    {"separate", cmd_separate, "write CMYK + spot white as PDF/X-4 or TIFF for a print shop"},
    {"chart", cmd_chart, "write the calibration chart that measures a press's inks"},
    {"fit", cmd_fit, "fit a gamut to photographs of a printed chart"},
};

static void
usage(FILE *fp)
{
    fprintf(fp, "usage: glossprint [--version] [--help] COMMAND [ARGS]\n\n"
                "Prints high-dynamic-range images with glossy inks on a metallic substrate, so\n"
                "that turning the print sweeps through the image's exposures.\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(fp, "  %-8s  %s\n", commands[i].name, commands[i].summary);
    fprintf(fp, "\n'glossprint COMMAND --help' describes each command.\n"
                "Exit codes: 0 success, 1 usage error, 2 bad input, 3 I/O or resource failure.\n");
}

/* Started with standard input, output or error closed, the first file the command opens would get
 * that descriptor, and a warning meant for stderr would be written into an output (a PDF that
 * qpdf then calls damaged). Each closed one is opened on /dev/null, in order, so that it takes
 * that number; where even that fails, the command stops before it writes anything. */
static bool
standard_streams_open(void)
{
    for (int fd = 0; fd <= 2; fd++) {
        if (fcntl(fd, F_GETFD) != -1 || errno != EBADF)
            continue;
        int got = open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
        if (got != fd) {
            if (got >= 0)
                close(got);
            return false;
        }
    }
    return true;
}

int
main(int argc, char **argv)
{
    if (!standard_streams_open())
        return CLI_IO;
    cli_huge_pages(argv);
    cli_signals_install();
    if (argc < 2) {
        usage(stderr);
        return CLI_USAGE;
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "-V") == 0) {
        printf("glossprint %s\n", gp_version_string());
        return CLI_OK;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return CLI_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(argv[1], commands[i].name) == 0)
            return commands[i].run(argc - 1, argv + 1);
    cli_line("glossprint: unknown command '%s' (see 'glossprint --help')", argv[1]);
    return CLI_USAGE;
}
