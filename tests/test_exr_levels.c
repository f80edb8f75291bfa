/* SPDX-License-Identifier: MIT */
/* Multi-resolution OpenEXR files read at their top level: mip- and rip-mapped copies of a real
 * photograph, made by OpenEXR's own exrmaketiled, give the scanline original's pixels. */
#include "gptest.h"
#include "image/image.h"

#include <stdlib.h>
#include <string.h>

static void
check_levels(const char *mode, const char *note)
{
    if (system("command -v exrmaketiled >/dev/null 2>&1") != 0)
        gpt_skip("exrmaketiled is missing (apt-get install openexr)");
    const char *original = gpt_data("openexr-images/ScanLines/Desk.exr");
    char src[1024], cmd[3200];
    snprintf(src, sizeof src, "%s", original);
    const char *tiled = gpt_tmp("levels.exr");
    snprintf(cmd, sizeof cmd, "exrmaketiled %s -t 64 32 '%s' '%s' >/dev/null 2>&1", mode, src,
             tiled);
    GPT_REQUIRE(system(cmd) == 0);
    gp_ctx *ctx = gpt_ctx();
    gp_image *a, *b;
    GPT_OK(gp_image_read(ctx, src, &a));
    GPT_OK(gp_image_read(ctx, tiled, &b));
    GPT_REQUIRE(gp_image_width(a) == gp_image_width(b) && gp_image_height(a) == gp_image_height(b));
    size_t n = (size_t)gp_image_width(a) * (size_t)gp_image_height(a) * 3;
    GPT_CHECK(memcmp(gp_image_pixels_const(a), gp_image_pixels_const(b), n * sizeof(float)) == 0);
    GPT_CHECK_MSG(strstr(gp_image_get_info(b)->note, note) != NULL, "note: %s",
                  gp_image_get_info(b)->note);
    gp_image_destroy(a);
    gp_image_destroy(b);
    gpt_ctx_destroy(ctx);
}

GP_TEST(mipmap_top_level)
{
    check_levels("-m", "mip-map");
}

GP_TEST(ripmap_top_level)
{
    check_levels("-r", "rip-map");
}

GP_TEST_MAIN(GPT_CASE(mipmap_top_level), GPT_CASE(ripmap_top_level))
