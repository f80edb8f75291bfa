/* SPDX-License-Identifier: MIT */
/* OpenEXR output through the library's C core: RGB, half or float, ZIP, in Rec.709 or any
 * other primaries (CIE XYZ, ACES AP0) with their chromaticities, written by path to the atomic
 * writer's temporary file. */
#include "internal.h"
#include "exr_source.h"

#include <openexr.h>

/* Encodes the scaled image as scanline chunks (single-threaded: the library writes chunks in
 * order unless given a yield function). */
static gp_status
write_chunks(gp_ctx *ctx, const char *path, exr_context_t e, gp__exr_source *s, int part,
             const float *rgb, int32_t width, int32_t height)
{
    int32_t lpc = 1;
    exr_result_t rv = exr_get_scanlines_per_chunk(e, part, &lpc);
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int ready = 0;
    const size_t row = (size_t)width * 3 * sizeof(float);
    for (int32_t y = 0; rv == EXR_ERR_SUCCESS && y < height; y += lpc) {
        exr_chunk_info_t ci;
        rv = exr_write_scanline_chunk_info(e, part, y, &ci);
        if (rv != EXR_ERR_SUCCESS)
            break;
        rv = ready ? exr_encoding_update(e, part, &ci, &enc)
                   : exr_encoding_initialize(e, part, &ci, &enc);
        if (rv != EXR_ERR_SUCCESS)
            break;
        ready = 1;
        for (int c = 0; c < enc.channel_count; c++) {
            exr_coding_channel_info_t *ch = &enc.channels[c];
            /* Channels are stored sorted by name: B, G, R. */
            int k = ch->channel_name[0] == 'R' ? 0 : ch->channel_name[0] == 'G' ? 1 : 2;
            ch->user_bytes_per_element = 4;
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_pixel_stride = 3 * (int32_t)sizeof(float);
            ch->user_line_stride = (int32_t)row;
            ch->encode_from_ptr =
                (const uint8_t *)(rgb + (size_t)y * (size_t)width * 3 + (size_t)k);
        }
        rv = exr_encoding_choose_default_routines(e, part, &enc);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_encoding_run(e, part, &enc);
    }
    if (ready)
        exr_encoding_destroy(e, &enc);
    if (rv != EXR_ERR_SUCCESS)
        return gp__exr_fail(ctx, path, s, rv, "cannot write pixels");
    return GP_OK;
}

gp_status
gp__exr_write(gp_ctx *ctx, const gp_image *image, const char *path, const char *tmp_path,
              double scale, int half, const float *chromaticities)
{
    static const float rec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    const float *chroma = chromaticities ? chromaticities : rec709;
    double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    if (chromaticities && !gp__rec709_to_rgb_matrix(chromaticities, m))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "degenerate output chromaticities");
    const size_t n = (size_t)image->width * (size_t)image->height * 3;
    const float *rgb = image->rgb;
    float *scaled = NULL;
    if (scale != 1.0 || chromaticities) {
        scaled = gp__alloc_array(ctx, n, sizeof(float));
        if (!scaled)
            return ctx->last_status;
        for (size_t i = 0; i < n; i += 3) {
            const float *p = image->rgb + i;
            for (int k = 0; k < 3; k++)
                scaled[i + (size_t)k] =
                    (float)(scale * (m[k][0] * p[0] + m[k][1] * p[1] + m[k][2] * p[2]));
        }
        rgb = scaled;
    }
    gp__exr_source s = {NULL, 0, 0, ""};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = gp__exr_on_error;
    init.user_data = &s;
    exr_context_t e = NULL;
    int part = 0;
    exr_result_t rv = exr_start_write(&e, tmp_path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_add_part(e, NULL, EXR_STORAGE_SCANLINE, &part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(e, part, image->width, image->height,
                                                 EXR_COMPRESSION_ZIP);
    exr_pixel_type_t type = half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT;
    static const char *const names[3] = {"B", "G", "R"};
    for (int c = 0; c < 3 && rv == EXR_ERR_SUCCESS; c++)
        rv = exr_add_channel(e, part, names[c], type, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
    if (rv == EXR_ERR_SUCCESS) {
        /* The pixels' primaries and white; saying so lets readers convert correctly. */
        exr_attr_chromaticities_t c = {chroma[0], chroma[1], chroma[2], chroma[3],
                                       chroma[4], chroma[5], chroma[6], chroma[7]};
        rv = exr_attr_set_chromaticities(e, part, "chromaticities", &c);
    }
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_write_header(e);
    gp_status st = GP_OK;
    if (rv != EXR_ERR_SUCCESS)
        st = gp__exr_fail(ctx, path, &s, rv, "cannot start the OpenEXR file");
    else
        st = write_chunks(ctx, path, e, &s, part, rgb, image->width, image->height);
    if (e) {
        rv = exr_finish(&e);
        if (st == GP_OK && rv != EXR_ERR_SUCCESS)
            st = gp__exr_fail(ctx, path, &s, rv, "cannot finish the OpenEXR file");
    }
    gp__free(ctx, scaled);
    return st;
}
