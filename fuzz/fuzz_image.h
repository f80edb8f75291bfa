/* SPDX-License-Identifier: MIT */
/* What the image readers' fuzz targets share: any bytes through gp_image_read_memory under
 * small limits (a lying header may not make one input take seconds or gigabytes), every pixel
 * of a decoded image touched (uninitialized or out-of-range values show under the sanitizers),
 * and every failure required to leave a one-line message. */
#ifndef GP_FUZZ_IMAGE_H
#define GP_FUZZ_IMAGE_H

#include "glossprint.h"
#include "image/image.h"

#include <stddef.h>
#include <stdint.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static inline void
fuzz_read_image(const uint8_t *data, size_t size, const char *name)
{
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.max_pixels = (uint64_t)1 << 22;
    config.max_width = 1 << 14;
    config.max_height = 1 << 14;
    config.max_alloc_bytes = (uint64_t)1 << 28;
    config.threads = 1;
    gp_ctx *ctx;
    if (gp_ctx_create(&config, &ctx) != GP_OK)
        return;
    gp_image *img = NULL;
    if (gp_image_read_memory(ctx, name, data, size, &img) == GP_OK) {
        const float *p = gp_image_pixels_const(img);
        size_t n = (size_t)gp_image_width(img) * (size_t)gp_image_height(img) * 3;
        volatile float sum = 0;
        for (size_t i = 0; i < n; i++)
            sum += p[i];
        (void)sum;
        gp_image_stats stats;
        gp_image_compute_stats(img, &stats);
    } else if (strchr(gp_ctx_last_error(ctx), '\n') || gp_ctx_last_error(ctx)[0] == '\0') {
        __builtin_trap();
    }
    gp_image_destroy(img);
    gp_ctx_destroy(ctx);
}

#endif /* GP_FUZZ_IMAGE_H */
