/* SPDX-License-Identifier: MIT */
/* libtiff opened with per-handle message handlers (tiff_open.h). */
#include "tiff_open.h"

#include <stdio.h>

static int
on_tiff_error(TIFF *tif, void *user, const char *module, const char *fmt, va_list ap)
{
    (void)tif;
    (void)module;
    gp__tiff_messages *msg = user;
    if (!msg->reason[0])
        vsnprintf(msg->reason, sizeof msg->reason, fmt, ap);
    return 1;
}

static int
on_tiff_warning(TIFF *tif, void *user, const char *module, const char *fmt, va_list ap)
{
    (void)tif;
    (void)user;
    (void)module;
    (void)fmt;
    (void)ap;
    return 1;
}

TIFF *
gp__tiff_open(gp__tiff_messages *msg, const char *file, const char *mode)
{
    msg->reason[0] = '\0';
    TIFFOpenOptions *opts = TIFFOpenOptionsAlloc();
    if (!opts)
        return NULL;
    TIFFOpenOptionsSetErrorHandlerExtR(opts, on_tiff_error, msg);
    TIFFOpenOptionsSetWarningHandlerExtR(opts, on_tiff_warning, msg);
    TIFF *tif = TIFFOpenExt(file, mode, opts);
    TIFFOpenOptionsFree(opts);
    return tif;
}

const char *
gp__tiff_reason(const gp__tiff_messages *msg)
{
    return msg->reason[0] ? msg->reason : "unknown error";
}
