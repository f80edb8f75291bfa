/* SPDX-License-Identifier: MIT */
/* Numbers from arguments: a whole string, finite and in range, or a usage error. */
#ifndef GP_CLI_NUMBERS_H
#define GP_CLI_NUMBERS_H

#include "cli.h"

/* Parses a whole string as a finite number in [lo, hi]; false if it is not one. */
bool cli_parse_double(const char *s, double lo, double hi, double *out);

/* Parses a whole string as an integer in [lo, hi]; false if it is not one. */
bool cli_parse_int(const char *s, long lo, long hi, long *out);

#endif /* GP_CLI_NUMBERS_H */
