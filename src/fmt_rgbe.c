/* SPDX-License-Identifier: MIT */
/* Radiance RGBE (placeholder until the reader lands). */
#include "internal.h"

bool
gp__rgbe_sniff(const uint8_t *data, size_t size)
{
    return size >= 2 && data[0] == '#' && data[1] == '?';
}

gp_status
gp__rgbe_decode(gp_ctx *ctx, const char *path, const uint8_t *data, size_t size, gp_image **out)
{
    (void)data;
    (void)size;
    *out = NULL;
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "Radiance reading is not built yet");
}

gp_status
gp__rgbe_write(gp_ctx *ctx, const gp_image *image, const char *path, FILE *fp, double scale)
{
    (void)image;
    (void)fp;
    (void)scale;
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "Radiance writing is not built yet");
}
