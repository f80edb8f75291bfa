/* SPDX-License-Identifier: MIT */
/* Paths: whether an output would overwrite an input, absolute paths, and where a report goes
 * beside its output. */
#include "paths.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

bool
cli_same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (strcmp(a, "-") == 0 || strcmp(b, "-") == 0)
        return false;
    if (stat(a, &sa) != 0 || stat(b, &sb) != 0)
        return false;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

const char *
cli_overwritten_input(const char *output, const char *const *inputs, int n)
{
    if (strcmp(output, "-") == 0) /* standard output replaces no file */
        return NULL;
    for (int k = 0; k < n; k++)
        if (inputs[k] && (strcmp(inputs[k], output) == 0 || cli_same_file(inputs[k], output)))
            return inputs[k];
    return NULL;
}

char *
cli_absolute(const char *path)
{
    if (strcmp(path, "-") == 0)
        return NULL;
    char *real = realpath(path, NULL);
    if (real)
        return real;
    size_t n = strlen(path) + 1;
    char *copy = malloc(n);
    if (copy)
        memcpy(copy, path, n);
    return copy;
}

const char *
cli_path_extension(const char *path)
{
    const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
    const char *name = slash ? slash + 1 : path;
    return dot && dot > name ? dot : path + strlen(path);
}

char *
cli_path_renamed(const char *path, const char *insert, const char *ext)
{
    const char *dot = cli_path_extension(path);
    const char *tail = ext ? ext : dot;
    size_t len = (size_t)(dot - path) + strlen(insert) + strlen(tail) + 1;
    char *s = malloc(len);
    if (s)
        snprintf(s, len, "%.*s%s%s", (int)(dot - path), path, insert, tail);
    return s;
}

/* The report beside an output: INKS.tif -> INKS.json, JOB.pdf -> JOB.json. NULL for standard
 * output, a device or a FIFO, which have no folder of their own to put it in (/dev/null.json). */
char *
cli_report_beside(const char *output)
{
    struct stat sb;
    if (strcmp(output, "-") == 0 || (stat(output, &sb) == 0 && !S_ISREG(sb.st_mode)))
        return NULL;
    return cli_path_renamed(output, "", ".json");
}

const char *
cli_report_path(const char *given, const char *output, char **owned)
{
    *owned = given ? NULL : cli_report_beside(output);
    return given ? given : *owned;
}
