/* SPDX-License-Identifier: MIT */
/* Image formats by name and extension, and writing images (reading is in reader.c). */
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

static gp_status
write_display(gp_ctx *ctx, const gp_image *image, const char *path, gp__atomic *a, gp_format format,
              double scale, int bits)
{
    size_t n = (size_t)image->width * (size_t)image->height;
    void *pixels = gp__alloc_array(ctx, n, (size_t)(3 * (bits / 8)));
    if (!pixels)
        return ctx->last_status;
    gp__encode_srgb(image->rgb, n, scale, bits, pixels);
    gp_status st;
    if (format == GP_FORMAT_PNG) {
        st = gp__png_write(ctx, path, a->fp, image->width, image->height, 3, bits, pixels);
    } else {
        gp__tiff_layout layout = {image->width, image->height, 3, bits, 0};
        st = gp__tiff_write(ctx, path, a->tmp_path, &layout, pixels);
    }
    gp__free(ctx, pixels);
    return st;
}

gp_status
gp_image_write(gp_ctx *ctx, const gp_image *image, const char *path,
               const gp_write_options *options)
{
    if (!ctx || !image || !path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_image_write: bad arguments")
                   : GP_ERR_INVALID_ARG;
    gp_write_options o = GP_WRITE_OPTIONS_INIT;
    if (options) {
        if (!gp__options_prefix(&o, options, sizeof o))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_write_options: bad size %zu",
                            options->size);
    }
    gp_format format = o.format != GP_FORMAT_UNKNOWN ? o.format : gp_format_from_path(path);
    if (format == GP_FORMAT_UNKNOWN)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "cannot tell the output format from the name (use .exr, .hdr, .pfm, "
                        ".png or .tif)");
    int bits = o.bits == 0 ? 8 : o.bits;
    if ((format == GP_FORMAT_PNG || format == GP_FORMAT_TIFF) && bits != 8 && bits != 16)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "bits must be 8 or 16, not %d", bits);
    if (!isfinite(o.exposure_stops) || fabs(o.exposure_stops) > 200)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "exposure %g stops is out of range",
                        o.exposure_stops);
    if (o.exr_chromaticities && format == GP_FORMAT_OPENEXR) {
        double m[3][3];
        if (!gp__rec709_to_rgb_matrix(o.exr_chromaticities, m))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "degenerate output chromaticities");
    }
    double scale = exp2(o.exposure_stops);
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, path, saved);
    gp__atomic a;
    gp_status st = gp__atomic_begin(ctx, path, &a);
    if (st != GP_OK) {
        gp__subject_restore(ctx, saved);
        return st;
    }
    switch (format) {
    case GP_FORMAT_OPENEXR:
        /* The OpenEXR library writes by path, so the stream is closed first. */
        fclose(a.fp);
        a.fp = NULL;
        st = gp__exr_write(ctx, image, path, a.tmp_path, scale, o.exr_half, o.exr_chromaticities);
        break;
    case GP_FORMAT_RGBE:
        st = gp__rgbe_write(ctx, image, path, a.fp, scale);
        break;
    case GP_FORMAT_PFM:
        st = gp__pfm_write(ctx, image, path, a.fp, scale);
        break;
    case GP_FORMAT_TIFF:
        fclose(a.fp);
        a.fp = NULL;
        st = write_display(ctx, image, path, &a, format, scale, bits);
        break;
    case GP_FORMAT_PNG:
        st = write_display(ctx, image, path, &a, format, scale, bits);
        break;
    case GP_FORMAT_UNKNOWN:
        break;
    }
    if (st != GP_OK)
        gp__atomic_abort(ctx, &a);
    else
        st = gp__atomic_commit(ctx, &a);
    gp__subject_restore(ctx, saved);
    return st;
}
