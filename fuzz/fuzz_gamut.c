/* SPDX-License-Identifier: MIT */
/* libFuzzer target for the gamut CSV parser (gamut_csv.c), through gp__gamut_parse: every
 * input must give a gamut or a clear error, never a crash, a leak or a huge allocation. */
#include "internal.h"
#include "appearance/gamut_csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    /* A few rows can name a grid of 2^32 samples; the parser must refuse it, not try. */
    config.max_alloc_bytes = UINT64_C(1) << 28;
    config.threads = 1;
    gp_ctx *ctx;
    if (gp_ctx_create(&config, &ctx) != GP_OK)
        return 0;
    gp_gamut *g = NULL;
    if (gp__gamut_parse(ctx, "fuzz.csv", data, size, &g) == GP_OK) {
        float ink[4] = {17.5f, 100, 255, 0};
        gp_blend b;
        gp_gamut_blend(g, ink, &b);
        gp_gamut_destroy(g);
    }
    gp_ctx_destroy(ctx);
    return 0;
}
