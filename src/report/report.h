/* SPDX-License-Identifier: MIT */
/*
 * The report JSON's writer (report.c): the JSON string escaper the separation's report shares.
 */
#ifndef GP_REPORT_REPORT_H
#define GP_REPORT_REPORT_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* Writes `s` (NULL: "") as a JSON string, quoted and escaped. */
void gp__json_string(FILE *fp, const char *s);

#endif /* GP_REPORT_REPORT_H */
