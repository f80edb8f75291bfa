/* SPDX-License-Identifier: MIT */
/* The table of colour pairs adjacent in the image that pass 1 fills for the order repair. */
#include "passes/pairs.h"
#include "core/index_table.h"

gp_status
gp__pairs_create(gp_ctx *ctx, gp__pairs **out)
{
    *out = NULL;
    gp__pairs *t = gp__alloc(ctx, sizeof *t);
    if (!t)
        return ctx->last_status;
    t->ctx = ctx;
    gp_status st = gp__map_init(ctx, &t->map, (size_t)1 << 11);
    if (st != GP_OK) {
        gp__free(ctx, t);
        return st;
    }
    *out = t;
    return GP_OK;
}

void
gp__pairs_destroy(gp__pairs *t)
{
    if (!t)
        return;
    gp__map_free(t->ctx, &t->map);
    gp__free(t->ctx, t);
}

gp_status
gp__pairs_add(gp__pairs *t, uint32_t darker, uint32_t brighter)
{
    uint32_t *n = gp__map_upsert(t->ctx, &t->map, (uint64_t)darker << 32 | brighter, 0, NULL);
    if (!n)
        return t->ctx->last_status;
    (*n)++;
    return GP_OK;
}
