/* SPDX-License-Identifier: MIT */
/* OpenEXR (placeholder until the reader lands). */
#include "internal.h"

#include <string.h>

bool
gp__exr_sniff(const uint8_t *data, size_t size)
{
    return size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01;
}

gp_status
gp__exr_decode(gp_ctx *ctx, const char *path, const uint8_t *data, size_t size, gp_image **out)
{
    (void)data;
    (void)size;
    *out = NULL;
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "OpenEXR reading is not built yet");
}

gp_status
gp__exr_write(gp_ctx *ctx, const gp_image *image, const char *path, const char *tmp_path,
              double scale, int half)
{
    (void)image;
    (void)tmp_path;
    (void)scale;
    (void)half;
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "OpenEXR writing is not built yet");
}
