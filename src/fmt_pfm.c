/* SPDX-License-Identifier: MIT */
/* PFM (placeholder until the reader lands). */
#include "internal.h"

bool
gp__pfm_sniff(const uint8_t *data, size_t size)
{
    return size >= 2 && data[0] == 'P' && (data[1] == 'F' || data[1] == 'f');
}

gp_status
gp__pfm_decode(gp_ctx *ctx, const char *path, const uint8_t *data, size_t size, gp_image **out)
{
    (void)data;
    (void)size;
    *out = NULL;
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "PFM reading is not built yet");
}

gp_status
gp__pfm_write(gp_ctx *ctx, const gp_image *image, const char *path, FILE *fp, double scale)
{
    (void)image;
    (void)fp;
    (void)scale;
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "PFM writing is not built yet");
}
