/* SPDX-License-Identifier: MIT */
/* Paths: whether an output would overwrite an input, absolute paths, and where a report goes
 * beside its output. */
#ifndef GP_CLI_PATHS_H
#define GP_CLI_PATHS_H

#include "cli.h"

/* Where `path`'s extension starts: its file name's last dot, unless the name starts with it (a
 * hidden file's name has no extension); else the end of `path`. */
const char *cli_path_extension(const char *path);

/* `path` with `insert` before its extension and the extension replaced by `ext` (NULL: kept):
 * CHART.tif, "-p2" -> CHART-p2.tif. Owned: free; NULL when out of memory. */
char *cli_path_renamed(const char *path, const char *insert, const char *ext);

/* The report JSON beside an output (INKS.tif -> INKS.json); NULL for standard output, a device
 * or a FIFO, or when out of memory. Owned: free. */
char *cli_report_beside(const char *output);

/* Where a report JSON goes: `given` (--report), else beside `output` (cli_report_beside), which
 * *owned then holds (free; NULL otherwise). NULL if neither. */
const char *cli_report_path(const char *given, const char *output, char **owned);

/* The first of n inputs (NULL entries skipped) that writing `output` would overwrite: the same
 * existing file, or the same path; NULL if none or if `output` is "-". */
const char *cli_overwritten_input(const char *output, const char *const *inputs, int n);

/* The absolute path of an existing file (its copy if it cannot be resolved); NULL for "-" or
 * out of memory. Owned: free. */
char *cli_absolute(const char *path);

/* True if a and b name the same existing file (so an output would overwrite an input). */
bool cli_same_file(const char *a, const char *b);

#endif /* GP_CLI_PATHS_H */
