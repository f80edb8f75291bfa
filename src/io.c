/* SPDX-License-Identifier: MIT */
/* Reading and writing images: whole-file input, sniffing by content, dispatch by format; a
 * whole image is written through the strip writer (image_writer.c). */
#include "internal.h"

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
gp_image_read_memory(gp_ctx *ctx, const char *name, const void *data, size_t size, gp_image **out)
{
    if (!out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, name, "gp_image_read: out is NULL")
                   : GP_ERR_INVALID_ARG;
    *out = NULL;
    if (!ctx || (!data && size))
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, name, "gp_image_read: data is NULL")
                   : GP_ERR_INVALID_ARG;
    const char *path = name ? name : "(memory)";
    const uint8_t *bytes = data;
    if (size == 0)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "file is empty");
    if (gp__exr_sniff(bytes, size))
        return gp__exr_decode(ctx, path, bytes, size, out);
    if (gp__pfm_sniff(bytes, size))
        return gp__pfm_decode(ctx, path, bytes, size, out);
    if (gp__rgbe_sniff(bytes, size))
        return gp__rgbe_decode(ctx, path, bytes, size, out);
    return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                    "unknown image format (supported: OpenEXR .exr, Radiance RGBE .hdr/.pic, "
                    "PFM .pfm)");
}

gp_status
gp_image_read(gp_ctx *ctx, const char *path, gp_image **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !path || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_image_read: bad arguments")
                   : GP_ERR_INVALID_ARG;
    uint8_t *data;
    size_t size;
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, path, saved);
    gp_status st = gp__input_read(ctx, path, gp__image_stream_bound, 0, &data, &size);
    if (st == GP_OK) {
        st = gp_image_read_memory(ctx, path, data, size, out);
        gp__free(ctx, data);
    }
    gp__subject_restore(ctx, saved);
    return st;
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
