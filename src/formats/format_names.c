/* SPDX-License-Identifier: MIT */
/* Image formats by name and extension, and writing a whole image through the strip writer
 * (image_writer.c); reading is in image_reader.c. */
#include "internal.h"
#include "image/image.h"

#include <errno.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <math.h>

const char *
gp_format_name(gp_format format)
{
    switch (format) {
    case GP_FORMAT_OPENEXR:
        return "openexr";
    case GP_FORMAT_RGBE:
        return "radiance";
    case GP_FORMAT_PFM:
        return "pfm";
    case GP_FORMAT_PNG:
        return "png";
    case GP_FORMAT_TIFF:
        return "tiff";
    case GP_FORMAT_UNKNOWN:
        break;
    }
    return "unknown";
}

gp_format
gp_format_from_path(const char *path)
{
    const char *dot = path ? strrchr(path, '.') : NULL;
    if (!dot || strchr(dot, '/'))
        return GP_FORMAT_UNKNOWN;
    static const struct {
        const char *ext;
        gp_format format;
    } table[] = {{".exr", GP_FORMAT_OPENEXR}, {".hdr", GP_FORMAT_RGBE}, {".pic", GP_FORMAT_RGBE},
                 {".rgbe", GP_FORMAT_RGBE},   {".pfm", GP_FORMAT_PFM},  {".png", GP_FORMAT_PNG},
                 {".tif", GP_FORMAT_TIFF},    {".tiff", GP_FORMAT_TIFF}};
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcasecmp(dot, table[i].ext) == 0)
            return table[i].format;
    return GP_FORMAT_UNKNOWN;
}

gp_status
gp_image_write(gp_ctx *ctx, const gp_image *image, const char *path,
               const gp_write_options *options)
{
    if (!ctx || !image || !path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_image_write: bad arguments")
                   : GP_ERR_INVALID_ARG;
    /* One path for whole images and strips: the writer takes every row at once. */
    gp_image_writer *w;
    gp_status st = gp_image_writer_open(ctx, path, image->width, image->height, options, &w);
    if (st != GP_OK)
        return st;
    st = gp_image_writer_write(w, image->height, image->rgb);
    gp_status closed = gp_image_writer_close(w, st == GP_OK);
    return st != GP_OK ? st : closed;
}
