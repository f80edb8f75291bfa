/* SPDX-License-Identifier: MIT */
/* What every file that calls OpenEXR's C core shares: the callbacks through which it reads our
 * source and reports its errors into our context, and the message of a failed call. */
#include "formats/exr_source.h"
#include "formats/source.h"

#include <stdio.h>

/* ---- library callbacks ---- */

void
gp__exr_on_error(exr_const_context_t e, exr_result_t code, const char *msg)
{
    void *user = NULL;
    if (!e || exr_get_user_data(e, &user) != EXR_ERR_SUCCESS || !user)
        return;
    gp__exr_source *s = user;
    /* Chunks are decoded on several threads, and any of them may report. */
#pragma omp critical(gp_exr_error)
    {
        if (!s->has_error) {
            snprintf(s->error, sizeof s->error, "%s",
                     msg ? msg : exr_get_default_error_message(code));
            /* The library quotes names from the file; a damaged one holds any bytes. */
            for (char *c = s->error; *c; c++)
                if ((unsigned char)*c < 0x20 || (unsigned char)*c >= 0x7f)
                    *c = '?';
            s->has_error = 1;
        }
    }
}

/* The library's read and size callbacks over the stream's source (any thread). */
static int64_t
on_read(exr_const_context_t e, void *user, void *buffer, uint64_t sz, uint64_t offset,
        exr_stream_error_func_ptr_t error_cb)
{
    (void)e;
    (void)error_cb;
    const gp__exr_source *s = user;
    size_t got;
    if (sz > SIZE_MAX || !gp__source_pread(s->src, offset, buffer, (size_t)sz, &got))
        return -1;
    return (int64_t)got;
}

static int64_t
on_size(exr_const_context_t e, void *user)
{
    (void)e;
    return (int64_t)((const gp__exr_source *)user)->size;
}

exr_context_initializer_t
gp__exr_read_initializer(gp_ctx *ctx, gp__exr_source *s)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = gp__exr_on_error;
    init.user_data = s;
    init.read_fn = on_read;
    init.size_fn = on_size;
    init.max_image_width = ctx->config.max_width;
    init.max_image_height = ctx->config.max_height;
    init.max_tile_width = GP__EXR_MAX_TILE_SIDE;
    init.max_tile_height = GP__EXR_MAX_TILE_SIDE;
    return init;
}

/* ---- messages ---- */

static gp_status
map_result(exr_result_t rv)
{
    switch (rv) {
    case EXR_ERR_OUT_OF_MEMORY:
        return GP_ERR_NOMEM;
    case EXR_ERR_FEATURE_NOT_IMPLEMENTED:
        return GP_ERR_UNSUPPORTED;
    /* Writing (a full disk, a missing folder): the file system failed, not the input. A short
     * read is a truncated file and stays BAD_INPUT. */
    case EXR_ERR_FILE_ACCESS:
    case EXR_ERR_WRITE_IO:
        return GP_ERR_IO;
    default:
        return GP_ERR_BAD_INPUT;
    }
}

gp_status
gp__exr_fail(gp_ctx *ctx, const char *path, gp__exr_source *s, exr_result_t rv, const char *doing)
{
    const char *why = s->has_error ? s->error : exr_get_default_error_message(rv);
    return gp__fail(ctx, map_result(rv), path, "%s: %s (%s)", doing, why,
                    exr_get_error_code_as_string(rv));
}
