/* SPDX-License-Identifier: MIT */
/* A strip writer's output: path, atomic temporary, rows counted, commit or removal
 * (row_sink.h). */
#include "core/row_sink.h"
#include "core/atomic.h"

gp_status
gp__row_sink_init(gp_ctx *ctx, const char *path, gp__row_sink *s)
{
    s->ctx = ctx;
    s->path = gp__strdup(ctx, path);
    return s->path ? GP_OK : ctx->last_status;
}

gp_status
gp__row_sink_begin(gp__row_sink *s, int32_t height, bool by_path)
{
    s->height = height;
    gp_status st = gp__atomic_begin(s->ctx, s->path, &s->atomic);
    if (st == GP_OK && by_path) {
        fclose(s->atomic.fp);
        s->atomic.fp = NULL;
    }
    return st;
}

gp_status
gp__row_sink_check(gp__row_sink *s, const char *call, int32_t rows, const void *data)
{
    if (s->failed != GP_OK)
        return gp__fail(s->ctx, s->failed, s->path, "not written: an earlier write failed");
    if (rows < 0 || (rows > 0 && !data) || rows > s->height - s->rows_done)
        return gp__fail(s->ctx, GP_ERR_INVALID_ARG, s->path, "%s: %d rows given, %d of %d left",
                        call, (int)rows, (int)(s->height - s->rows_done), (int)s->height);
    return GP_OK;
}

gp_status
gp__row_sink_count(gp__row_sink *s, int32_t rows, gp_status st)
{
    if (st != GP_OK)
        s->failed = st;
    else
        s->rows_done += rows;
    return st;
}

gp_status
gp__row_sink_complete(gp__row_sink *s)
{
    if (s->failed != GP_OK)
        return s->failed;
    if (s->rows_done < s->height)
        return gp__fail(s->ctx, GP_ERR_INVALID_ARG, s->path,
                        "closed after %d of %d rows: nothing written", (int)s->rows_done,
                        (int)s->height);
    return GP_OK;
}

gp_status
gp__row_sink_close(gp__row_sink *s, int commit, gp_status st)
{
    if (commit && st == GP_OK)
        st = gp__atomic_commit(s->ctx, &s->atomic);
    else
        gp__atomic_abort(s->ctx, &s->atomic);
    gp__free(s->ctx, s->path);
    s->path = NULL;
    return st;
}
