/* SPDX-License-Identifier: MIT */
/* A JSON string literal on a stream, for the commands that print JSON (info, gamut). */
#ifndef GP_CLI_JSON_STRING_H
#define GP_CLI_JSON_STRING_H

#include "cli.h"

/* Writes `s` as a JSON string literal, escaped. */
void cli_json_string(FILE *fp, const char *s);

#endif /* GP_CLI_JSON_STRING_H */
