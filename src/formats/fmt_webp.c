/* SPDX-License-Identifier: MIT */
/*
 * Animated WebP output through libwebp's animation encoder (libwebpmux): linear frames become
 * sRGB, optionally swept forth and back, and the assembled file is written atomically.
 */
#include "internal.h"
#include "core/atomic.h"
#include "image/color.h"
#include "image/image.h"

#include <math.h>
#include <string.h>

#include <webp/encode.h>
#include <webp/mux.h>

/* The index of the source frame shown at step i of the animation. */
static int
source_frame(int i, int count, int sweep)
{
    if (!sweep || count <= 2 || i < count)
        return i;
    return 2 * count - 2 - i;
}

static const char *
picture_error(WebPEncodingError e)
{
    switch (e) {
    case VP8_ENC_ERROR_OUT_OF_MEMORY:
    case VP8_ENC_ERROR_BITSTREAM_OUT_OF_MEMORY:
        return "out of memory";
    case VP8_ENC_ERROR_BAD_DIMENSION:
        return "bad dimension";
    case VP8_ENC_ERROR_PARTITION0_OVERFLOW:
    case VP8_ENC_ERROR_PARTITION_OVERFLOW:
        return "partition overflow";
    default:
        return "encoder error";
    }
}

/* Checks the options and frames; fills *o with the options to use. */
static gp_status
check_animation(gp_ctx *ctx, const char *path, const gp_image *const *frames, int count,
                const gp_animation_options *options, gp_animation_options *o)
{
    gp_animation_options d = GP_ANIMATION_INIT;
    *o = d;
    if (options) {
        if (!gp__options_prefix(o, options, sizeof *o))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                            "gp_animation_write: options of size %zu, expected up to %zu",
                            options->size, sizeof *o);
    }
    if (o->frame_ms < 1 || o->frame_ms > 65535 || !(o->quality >= 0 && o->quality <= 100))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "animated WebP: frame time %d ms must be in 1..65535 and quality %g in "
                        "0..100",
                        o->frame_ms, (double)o->quality);
    if (!frames || count < 1 || count > 65536)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "animated WebP: needs 1..65536 frames, got %d", count);
    for (int i = 0; i < count; i++) {
        if (!frames[i] || frames[i]->width != frames[0]->width ||
            frames[i]->height != frames[0]->height)
            return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                            "animated WebP: frame %d is missing or of another size", i);
        if (o->exposure_stops &&
            (!isfinite(o->exposure_stops[i]) || fabs(o->exposure_stops[i]) > 100))
            return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                            "animated WebP: exposure %g of frame %d is not in [-100, 100]",
                            o->exposure_stops[i], i);
    }
    if (frames[0]->width > WEBP_MAX_DIMENSION || frames[0]->height > WEBP_MAX_DIMENSION)
        return gp__fail(ctx, GP_ERR_LIMIT, path,
                        "animated WebP: %d x %d exceeds WebP's limit of %d pixels a side",
                        frames[0]->width, frames[0]->height, WEBP_MAX_DIMENSION);
    return GP_OK;
}

/* Encodes every step into `enc`; `rgb` holds one frame of 8-bit sRGB. */
static gp_status
add_frames(gp_ctx *ctx, const char *path, WebPAnimEncoder *enc, const gp_image *const *frames,
           int count, const gp_animation_options *o, uint8_t *rgb)
{
    const int32_t w = frames[0]->width, h = frames[0]->height;
    const size_t pixels = (size_t)w * (size_t)h;
    int steps = o->sweep && count > 2 ? 2 * count - 2 : count;
    WebPConfig config;
    if (!WebPConfigInit(&config))
        return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "animated WebP: libwebp version mismatch");
    config.lossless = o->lossless ? 1 : 0;
    config.quality = o->lossless ? 75.0f : o->quality;
    config.method = 4;
    int timestamp = 0;
    for (int i = 0; i < steps; i++) {
        int f = source_frame(i, count, o->sweep);
        double stops = o->exposure_stops ? o->exposure_stops[f] : 0;
        gp__encode_srgb(frames[f]->rgb, pixels, exp2(stops), 8, rgb);
        WebPPicture pic;
        if (!WebPPictureInit(&pic))
            return gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                            "animated WebP: libwebp version mismatch");
        pic.width = w;
        pic.height = h;
        pic.use_argb = 1;
        if (!WebPPictureImportRGB(&pic, rgb, w * 3)) {
            WebPPictureFree(&pic);
            return gp__fail(ctx, GP_ERR_NOMEM, path, "animated WebP: cannot import frame %d", i);
        }
        int ok = WebPAnimEncoderAdd(enc, &pic, timestamp, &config);
        WebPEncodingError err = pic.error_code;
        WebPPictureFree(&pic);
        if (!ok)
            return gp__fail(ctx, err == VP8_ENC_ERROR_OUT_OF_MEMORY ? GP_ERR_NOMEM : GP_ERR_IO,
                            path, "animated WebP: frame %d: %s (%s)", i, picture_error(err),
                            WebPAnimEncoderGetError(enc));
        if (timestamp > INT32_MAX - o->frame_ms)
            return gp__fail(ctx, GP_ERR_LIMIT, path, "animated WebP: animation too long");
        timestamp += o->frame_ms;
    }
    /* The final NULL frame sets the last frame's duration. */
    if (!WebPAnimEncoderAdd(enc, NULL, timestamp, NULL))
        return gp__fail(ctx, GP_ERR_IO, path, "animated WebP: %s", WebPAnimEncoderGetError(enc));
    return GP_OK;
}

gp_status
gp_animation_write(gp_ctx *ctx, const gp_image *const *frames, int count, const char *path,
                   const gp_animation_options *options)
{
    if (!ctx || !path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp_animation_write: no path")
                   : GP_ERR_INVALID_ARG;
    gp_animation_options o;
    gp_status st = check_animation(ctx, path, frames, count, options, &o);
    if (st != GP_OK)
        return st;
    const int32_t w = frames[0]->width, h = frames[0]->height;
    uint8_t *rgb = gp__alloc_array(ctx, (size_t)w * (size_t)h, 3);
    if (!rgb)
        return ctx->last_status;
    WebPAnimEncoderOptions eo;
    if (!WebPAnimEncoderOptionsInit(&eo)) {
        gp__free(ctx, rgb);
        return gp__fail(ctx, GP_ERR_UNSUPPORTED, path, "animated WebP: libwebp version mismatch");
    }
    eo.anim_params.loop_count = 0; /* forever */
    eo.anim_params.bgcolor = 0xff000000u;
    eo.verbose = 0; /* the library never prints */
    WebPAnimEncoder *enc = WebPAnimEncoderNew(w, h, &eo);
    if (!enc) {
        gp__free(ctx, rgb);
        return gp__fail(ctx, GP_ERR_NOMEM, path, "animated WebP: cannot create the encoder");
    }
    st = add_frames(ctx, path, enc, frames, count, &o, rgb);
    gp__free(ctx, rgb);
    WebPData data;
    WebPDataInit(&data);
    if (st == GP_OK && !WebPAnimEncoderAssemble(enc, &data))
        st = gp__fail(ctx, GP_ERR_IO, path, "animated WebP: cannot assemble: %s",
                      WebPAnimEncoderGetError(enc));
    WebPAnimEncoderDelete(enc);
    if (st == GP_OK) {
        gp__atomic a;
        st = gp__atomic_begin(ctx, path, &a);
        if (st == GP_OK) {
            if (fwrite(data.bytes, 1, data.size, a.fp) != data.size) {
                gp__atomic_abort(ctx, &a);
                st = gp__fail(ctx, GP_ERR_IO, path, "cannot write the animated WebP");
            } else {
                st = gp__atomic_commit(ctx, &a);
            }
        }
    }
    WebPDataClear(&data);
    return st;
}
