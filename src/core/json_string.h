/* SPDX-License-Identifier: MIT */
/* A JSON string on a stream (json_string.c). */
#ifndef GP_CORE_JSON_STRING_H
#define GP_CORE_JSON_STRING_H

#include "internal.h"

/* Writes `s` (NULL: "") as a JSON string, quoted and escaped; bytes that are not well-formed
 * UTF-8 become U+FFFD. */
void gp__json_string(FILE *fp, const char *s);

#endif /* GP_CORE_JSON_STRING_H */
