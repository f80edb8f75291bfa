/* SPDX-License-Identifier: MIT */
/*
 * A JSON object read whole (json_file.h): the bytes of a file or of memory through json-c's
 * tokener, refused with one line naming the file when they are not one JSON object (or value).
 */
#include "core/json_file.h"
#include "core/input.h"

#include <string.h>

gp_status
gp__json_parse(gp_ctx *ctx, const char *path, const char *what, const uint8_t *data, size_t size,
               bool any, json_object **out)
{
    *out = NULL;
    if (size > INT32_MAX - 1)
        return gp__fail(ctx, GP_ERR_LIMIT, path, "%zu bytes is too large for %s", size, what);
    json_tokener *tok = json_tokener_new();
    if (!tok)
        return gp__fail(ctx, GP_ERR_NOMEM, path, "cannot create a JSON parser");
    json_object *root = json_tokener_parse_ex(tok, (const char *)data, (int)size);
    enum json_tokener_error err = json_tokener_get_error(tok);
    size_t end = json_tokener_get_parse_end(tok);
    json_tokener_free(tok);
    if (err != json_tokener_success) {
        json_object_put(root);
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "not %s (%s at byte %zu)", what,
                        json_tokener_error_desc(err), end);
    }
    if (!any && !json_object_is_type(root, json_type_object)) {
        json_object_put(root);
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "not %s (not a JSON object)", what);
    }
    /* json-c stops at the value's end: what follows it is not read, so it is refused (a file
     * of two objects, or one cut and pasted twice, would otherwise pass for its first). */
    while (end < size && data[end] && strchr(" \t\r\n", data[end]))
        end++;
    if (end < size) {
        json_object_put(root);
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "text after the JSON value at byte %zu", end);
    }
    *out = root;
    return GP_OK;
}

gp_status
gp__json_read_file(gp_ctx *ctx, const char *path, const char *what, bool any, json_object **out)
{
    *out = NULL;
    uint8_t *data;
    size_t size;
    gp_status st = gp__file_read_all(ctx, path, &data, &size);
    if (st != GP_OK)
        return st;
    st = gp__json_parse(ctx, path, what, data, size, any, out);
    gp__free(ctx, data);
    return st;
}
