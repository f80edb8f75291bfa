/* SPDX-License-Identifier: MIT */
/* libFuzzer target for the Radiance RGBE reader (fmt_rgbe.c), through gp_image_read_memory with
 * small limits so that a lying header cannot make a run slow by allocating a huge picture. */
#include "internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* Inputs that another reader claims first are that reader's target's business. */
    if (gp__exr_sniff(data, size) || gp__pfm_sniff(data, size))
        return 0;
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.max_pixels = UINT64_C(1) << 22;
    config.threads = 1;
    gp_ctx *ctx;
    if (gp_ctx_create(&config, &ctx) != GP_OK)
        return 0;
    gp_image *img = NULL;
    if (gp_image_read_memory(ctx, "fuzz.hdr", data, size, &img) == GP_OK) {
        gp_image_stats stats;
        gp_image_compute_stats(img, &stats);
        gp_image_destroy(img);
    }
    gp_ctx_destroy(ctx);
    return 0;
}
