/* SPDX-License-Identifier: MIT */
/* libFuzzer target for the fit's geometry file (fit_report.c), through gp__fit_geometry_parse:
 * every input must give two photos their directions or a clear error, never a crash or a leak. */
#include "calibration/fit_internal.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    gp_ctx_config config = GP_CTX_CONFIG_INIT;
    config.threads = 1;
    gp_ctx *ctx;
    if (gp_ctx_create(&config, &ctx) != GP_OK)
        return 0;
    const char *paths[2] = {"shots/a.exr", "b.exr"};
    gp_fit_photo photos[2];
    if (gp__fit_geometry_parse(ctx, "fuzz.json", data, size, paths, 2, photos) == GP_OK) {
        /* Every direction read is above the print. */
        for (int i = 0; i < 2; i++)
            if (!(photos[i].light[2] > 0) || !(photos[i].view[2] > 0) ||
                !isfinite(photos[i].light[0]) || !isfinite(photos[i].view[0]))
                __builtin_trap();
    }
    gp_ctx_destroy(ctx);
    return 0;
}
