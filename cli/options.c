/* SPDX-License-Identifier: MIT */
/* The shared options (--quiet, --threads, --adapt-white) and an option's value. */
#include "options.h"
#include "messages.h"
#include "numbers.h"

#include <string.h>

int
cli_common_option(cli_common *common, const char *cmd, int argc, char **argv, int *i)
{
    const char *arg = argv[*i];
    if (strcmp(arg, "--quiet") == 0 || strcmp(arg, "-q") == 0) {
        common->quiet = true;
        return 1;
    }
    if (strcmp(arg, "--adapt-white") == 0) {
        common->adapt_white = true;
        return 1;
    }
    if (strcmp(arg, "--threads") != 0)
        return 0;
    long n;
    if (*i + 1 >= argc || !cli_parse_int(argv[*i + 1], 1, 1024, &n)) {
        cli_usage_error(cmd, "--threads needs a number from 1 to 1024");
        return -1;
    }
    common->threads = (int)n;
    (*i)++;
    return 1;
}

int
cli_option_value(const char *cmd, int argc, char **argv, int *i, const char *what, const char **out)
{
    const char *val = *i + 1 < argc ? argv[*i + 1] : NULL;
    if (!val || !*val)
        return cli_usage_error(cmd, "%s needs %s", argv[*i], what);
    *out = val;
    (*i)++;
    return -1;
}
