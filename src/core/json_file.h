/* SPDX-License-Identifier: MIT */
/* A JSON object read whole from a file or from memory, through json-c (json_file.c): the one
 * parse the chart layout, the fit's geometry file and report, and the print's report share. */
#ifndef GP_CORE_JSON_FILE_H
#define GP_CORE_JSON_FILE_H

#include "internal.h"

#include <json-c/json.h>

/* Parses `size` bytes of JSON text that must be one JSON object (with `any`, one JSON value of
 * any type); white space may follow it, nothing else. The failure names `path` and says it is
 * not `what` ("a chart layout", "a report JSON"): GP_ERR_LIMIT (more than INT32_MAX - 1 bytes,
 * json-c's limit), GP_ERR_NOMEM, GP_ERR_BAD_INPUT ("not WHAT (json-c's reason at byte N)",
 * "not WHAT (not a JSON object)", "text after the JSON value at byte N"). *out = NULL on
 * failure. Owned: json_object_put. */
gp_status gp__json_parse(gp_ctx *ctx, const char *path, const char *what, const uint8_t *data,
                         size_t size, bool any, json_object **out);
/* gp__json_parse on the whole file `path` (gp__file_read_all); also GP_ERR_IO. */
gp_status gp__json_read_file(gp_ctx *ctx, const char *path, const char *what, bool any,
                             json_object **out);

#endif /* GP_CORE_JSON_FILE_H */
