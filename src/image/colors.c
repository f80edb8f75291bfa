/* SPDX-License-Identifier: MIT */
/* The colour table the optimizer and the measures work on: each group's mean colour over the
 * image's key and its pixel count (groups.c fills it). */
#include "image/colors.h"

#include "core/index_table.h"

#include <string.h>

void
gp__colors_free(gp_ctx *ctx, gp__colors *colors)
{
    gp__free(ctx, colors->h);
    gp__free(ctx, colors->weight);
    gp__free(ctx, colors->mean);
    memset(colors, 0, sizeof *colors);
}

gp_status
gp__colors_order(gp_ctx *ctx, const gp__colors *colors, uint32_t **order, size_t *n)
{
    *order = NULL;
    *n = 0;
    size_t total = colors->count * 3, m = 0;
    uint32_t *idx = gp__alloc_array(ctx, total, sizeof(uint32_t));
    uint32_t *tmp = gp__alloc_array(ctx, total, sizeof(uint32_t));
    if (!idx || !tmp) {
        gp__free(ctx, idx);
        gp__free(ctx, tmp);
        return ctx->last_status;
    }
    for (size_t i = 0; i < total; i++)
        if (colors->h[i] > 0)
            idx[m++] = (uint32_t)i;
    /* stable: equal values keep increasing indices */
    gp__sort_indices(idx, tmp, m, colors->h, true);
    gp__free(ctx, tmp);
    *order = idx;
    *n = m;
    return GP_OK;
}
