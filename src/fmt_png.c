/* SPDX-License-Identifier: MIT */
/* PNG (placeholder). */
#include "internal.h"

gp_status
gp__png_write(gp_ctx *ctx, const char *path, FILE *fp, int32_t width, int32_t height, int samples,
              int bits, const void *pixels)
{
    (void)fp;
    (void)width;
    (void)height;
    (void)samples;
    (void)bits;
    (void)pixels;
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "PNG writing is not built yet");
}
