/* SPDX-License-Identifier: MIT */
/* A JSON string literal on a stream, for the commands that print JSON (info, gamut). */
#include "json_string.h"

#include <stdio.h>

void
cli_json_string(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\')
            fprintf(fp, "\\%c", *c);
        else if (*c < 0x20)
            fprintf(fp, "\\u%04x", *c);
        else
            fputc(*c, fp);
    }
    fputc('"', fp);
}
