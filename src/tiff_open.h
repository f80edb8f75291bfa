/* SPDX-License-Identifier: MIT */
/* Opening a TIFF through libtiff with per-handle message handlers, so that libtiff never prints
 * (libtiff >= 4.5): the ink map's reader and writer and the separated TIFF share it. */
#ifndef GP_TIFF_OPEN_H
#define GP_TIFF_OPEN_H

#include <tiffio.h>

/* libtiff's first error message for one open file; its warnings (unknown tags and the like)
 * are not worth a message. */
typedef struct gp__tiff_messages {
    char reason[512];
} gp__tiff_messages;

/* TIFFOpenExt of `file` in `mode` with its messages going to `msg` (cleared first); NULL on
 * failure, also when libtiff is out of memory. */
TIFF *gp__tiff_open(gp__tiff_messages *msg, const char *file, const char *mode);
/* The first error message, or "unknown error". */
const char *gp__tiff_reason(const gp__tiff_messages *msg);

#endif /* GP_TIFF_OPEN_H */
