/* SPDX-License-Identifier: MIT */
/* libFuzzer target for the OpenEXR reader: any bytes through gp_image_read_memory, with small
 * limits so that a header may not make one input take seconds or gigabytes. */
#include "glossprint.h"

#include <stddef.h>
#include <stdint.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.max_pixels = (uint64_t)1 << 22;
    config.max_width = 1 << 14;
    config.max_height = 1 << 14;
    config.max_alloc_bytes = (uint64_t)1 << 28;
    config.threads = 1;
    gp_ctx *ctx;
    if (gp_ctx_create(&config, &ctx) != GP_OK)
        return 0;
    gp_image *img = NULL;
    gp_status st = gp_image_read_memory(ctx, "fuzz.exr", data, size, &img);
    if (st == GP_OK) {
        /* Touch every pixel, so that uninitialized or out-of-range values show. */
        const float *p = gp_image_pixels_const(img);
        size_t n = (size_t)gp_image_width(img) * (size_t)gp_image_height(img) * 3;
        volatile float sum = 0;
        for (size_t i = 0; i < n; i++)
            sum += p[i];
        (void)sum;
    } else if (strchr(gp_ctx_last_error(ctx), '\n') || gp_ctx_last_error(ctx)[0] == '\0') {
        __builtin_trap(); /* every failure must leave a one-line message */
    }
    gp_image_destroy(img);
    gp_ctx_destroy(ctx);
    return 0;
}
