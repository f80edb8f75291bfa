/* SPDX-License-Identifier: MIT */
/* Image formats by name and extension, for the reader (image_reader.c) and the writer
 * (image_writer.c). */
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
