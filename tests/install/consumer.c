/* SPDX-License-Identifier: MIT */
/* A program built against the installed library: the header and library versions agree, and
 * a context works. */
#include <glossprint.h>

#include <stdio.h>
#include <string.h>

int
main(void)
{
    gp_ctx *ctx = NULL;
    if (gp_version() != GP_VERSION_NUMBER || gp_ctx_create(NULL, &ctx) != GP_OK)
        return 1;
    gp_image *img = NULL;
    gp_status st = gp_image_create(ctx, 4, 4, &img);
    gp_image_destroy(img);
    gp_ctx_destroy(ctx);
    printf("glossprint %s: %s\n", gp_version_string(), gp_status_name(st));
    return st == GP_OK && strcmp(gp_version_string(), GP_VERSION_STRING) == 0 ? 0 : 1;
}
