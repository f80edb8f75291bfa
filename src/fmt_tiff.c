/* SPDX-License-Identifier: MIT */
/* TIFF (placeholder). */
#include "internal.h"

gp_status
gp__tiff_write(gp_ctx *ctx, const char *path, const char *tmp_path, const gp__tiff_layout *layout,
               const void *pixels)
{
    (void)tmp_path;
    (void)layout;
    (void)pixels;
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "TIFF writing is not built yet");
}

gp_status
gp__tiff_read(gp_ctx *ctx, const char *path, gp__tiff_layout *layout, uint16_t **pixels)
{
    (void)layout;
    *pixels = NULL;
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "TIFF reading is not built yet");
}
