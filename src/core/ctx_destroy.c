/* SPDX-License-Identifier: MIT */
/* The end of a context: the outputs it still holds are removed, then what the modules left
 * with it (the light probe read once, the inputs it remembers) is freed. Apart from ctx.c, so
 * that the context's own services call no module above them. */
#include "internal.h"

void
gp_ctx_destroy(gp_ctx *ctx)
{
    if (!ctx)
        return;
    gp_ctx_discard_outputs(ctx);
    if (ctx->probe_image)
        ctx->probe_image_free(ctx->probe_image);
    gp__free(ctx, ctx->probe_path);
    for (size_t i = 0; i < ctx->input_count; i++)
        gp__free(ctx, ctx->inputs[i].path);
    gp__free(ctx, ctx->inputs);
    ctx->config.free(ctx->config.alloc_user, ctx);
}
