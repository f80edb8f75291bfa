/* SPDX-License-Identifier: MIT */
/* OpenEXR output through the library's C core: RGB, half or float, ZIP, in Rec.709 or any
 * other primaries (CIE XYZ, ACES AP0) with their chromaticities, written by path to the atomic
 * writer's temporary file one scanline chunk at a time (ZIP: 16 rows), as rows arrive. */
#include "internal.h"
#include "formats/exr_source.h"
#include "formats/fmt_exr.h"
#include "image/color.h"

#include <openexr.h>
#include <string.h>

/* An OpenEXR file being written: the header is out, rows wait in `chunk` until a whole
 * chunk of `lpc` rows (or the last, shorter one) can be encoded. */
struct gp__exr_out {
    gp_ctx *ctx;
    const char *path; /* borrowed */
    gp__exr_source s;
    exr_context_t e;
    int part;
    int32_t width, height, lpc;
    int32_t chunk_y;    /* the first row of the chunk being filled */
    int32_t chunk_rows; /* rows in it so far */
    double scale;
    bool convert; /* scale or primaries other than Rec.709: each sample through m */
    double m[3][3];
    float *chunk; /* lpc * width * 3 */
    exr_encode_pipeline_t enc;
    bool enc_ready;
};

/* Encodes the rows held in the chunk (single-threaded: the library writes chunks in order unless
 * given a yield function). */
static gp_status
encode_chunk(gp__exr_out *x)
{
    exr_chunk_info_t ci;
    exr_result_t rv = exr_write_scanline_chunk_info(x->e, x->part, x->chunk_y, &ci);
    if (rv == EXR_ERR_SUCCESS)
        rv = x->enc_ready ? exr_encoding_update(x->e, x->part, &ci, &x->enc)
                          : exr_encoding_initialize(x->e, x->part, &ci, &x->enc);
    if (rv == EXR_ERR_SUCCESS) {
        x->enc_ready = true;
        const size_t row = (size_t)x->width * 3 * sizeof(float);
        for (int c = 0; c < x->enc.channel_count; c++) {
            exr_coding_channel_info_t *ch = &x->enc.channels[c];
            /* Channels are stored sorted by name: B, G, R. */
            int k = ch->channel_name[0] == 'R' ? 0 : ch->channel_name[0] == 'G' ? 1 : 2;
            ch->user_bytes_per_element = 4;
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_pixel_stride = 3 * (int32_t)sizeof(float);
            ch->user_line_stride = (int32_t)row;
            ch->encode_from_ptr = (const uint8_t *)(x->chunk + k);
        }
        rv = exr_encoding_choose_default_routines(x->e, x->part, &x->enc);
    }
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_encoding_run(x->e, x->part, &x->enc);
    if (rv != EXR_ERR_SUCCESS)
        return gp__exr_fail(x->ctx, x->path, &x->s, rv, "cannot write pixels");
    x->chunk_y += x->chunk_rows;
    x->chunk_rows = 0;
    return GP_OK;
}

void
gp__exr_out_destroy(gp__exr_out *x)
{
    if (!x)
        return;
    if (x->enc_ready)
        exr_encoding_destroy(x->e, &x->enc);
    if (x->e)
        exr_finish(&x->e);
    gp__free(x->ctx, x->chunk);
    gp__free(x->ctx, x);
}

gp_status
gp__exr_out_begin(gp_ctx *ctx, const char *path, const char *tmp_path, int32_t width,
                  int32_t height, double scale, int half, const float *chromaticities,
                  gp__exr_out **out)
{
    static const float rec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    *out = NULL;
    const float *chroma = chromaticities ? chromaticities : rec709;
    gp__exr_out *x = gp__alloc(ctx, sizeof *x);
    if (!x)
        return ctx->last_status;
    memset(x, 0, sizeof *x);
    x->ctx = ctx;
    x->path = path;
    x->width = width;
    x->height = height;
    x->scale = scale;
    x->convert = scale != 1.0 || chromaticities;
    x->enc = (exr_encode_pipeline_t)EXR_ENCODE_PIPELINE_INITIALIZER;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            x->m[i][j] = i == j;
    if (chromaticities && !gp__rec709_to_rgb_matrix(chromaticities, x->m)) {
        gp__exr_out_destroy(x);
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "degenerate output chromaticities");
    }
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = gp__exr_on_error;
    init.user_data = &x->s;
    exr_result_t rv = exr_start_write(&x->e, tmp_path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_add_part(x->e, NULL, EXR_STORAGE_SCANLINE, &x->part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(x->e, x->part, width, height, EXR_COMPRESSION_ZIP);
    exr_pixel_type_t type = half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT;
    static const char *const names[3] = {"B", "G", "R"};
    for (int c = 0; c < 3 && rv == EXR_ERR_SUCCESS; c++)
        rv = exr_add_channel(x->e, x->part, names[c], type, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
    if (rv == EXR_ERR_SUCCESS) {
        /* The pixels' primaries and white; saying so lets readers convert correctly. */
        exr_attr_chromaticities_t c = {chroma[0], chroma[1], chroma[2], chroma[3],
                                       chroma[4], chroma[5], chroma[6], chroma[7]};
        rv = exr_attr_set_chromaticities(x->e, x->part, "chromaticities", &c);
    }
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_write_header(x->e);
    x->lpc = 1;
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_scanlines_per_chunk(x->e, x->part, &x->lpc);
    if (rv != EXR_ERR_SUCCESS || x->lpc < 1) {
        gp_status st = gp__exr_fail(ctx, path, &x->s, rv, "cannot start the OpenEXR file");
        gp__exr_out_destroy(x);
        return st;
    }
    x->chunk = gp__alloc_array(ctx, (size_t)x->lpc * (size_t)width, 3 * sizeof(float));
    if (!x->chunk) {
        gp__exr_out_destroy(x);
        return ctx->last_status;
    }
    *out = x;
    return GP_OK;
}

gp_status
gp__exr_out_rows(gp__exr_out *x, int32_t rows, const float *rgb)
{
    const size_t row_floats = (size_t)x->width * 3;
    for (int32_t r = 0; r < rows; r++) {
        const float *src = rgb + (size_t)r * row_floats;
        float *dst = x->chunk + (size_t)x->chunk_rows * row_floats;
        if (!x->convert) {
            memcpy(dst, src, row_floats * sizeof(float));
        } else {
            for (size_t i = 0; i < row_floats; i += 3) {
                const float *p = src + i;
                for (int k = 0; k < 3; k++)
                    dst[i + (size_t)k] = (float)(x->scale * (x->m[k][0] * p[0] + x->m[k][1] * p[1] +
                                                             x->m[k][2] * p[2]));
            }
        }
        x->chunk_rows++;
        if (x->chunk_rows == x->lpc || x->chunk_y + x->chunk_rows == x->height) {
            gp_status st = encode_chunk(x);
            if (st != GP_OK)
                return st;
        }
    }
    return GP_OK;
}

gp_status
gp__exr_out_finish(gp__exr_out *x)
{
    if (x->enc_ready) {
        exr_encoding_destroy(x->e, &x->enc);
        x->enc_ready = false;
    }
    exr_result_t rv = exr_finish(&x->e);
    gp_status st = GP_OK;
    if (rv != EXR_ERR_SUCCESS)
        st = gp__exr_fail(x->ctx, x->path, &x->s, rv, "cannot finish the OpenEXR file");
    gp__exr_out_destroy(x);
    return st;
}
