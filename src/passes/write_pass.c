/* SPDX-License-Identifier: MIT */
/*
 * Pass 2 of a print or an evaluation: the rows again, each pixel's group found from its colour
 * (and ink), the print's inks sent on to the caller strip by strip, and the measures taken.
 */
#include "measure/measure.h"
#include "passes/gather.h"
#include "passes/groups.h"
#include "passes/write_pass.h"
#include "image/image.h"

#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

gp_status
gp__write_pass(gp_ctx *ctx, const gp__row_source *rows, const gp__ink_source *inks,
               const gp__groups *groups, const uint8_t *q, gp_write_inks_fn write, void *user,
               const gp__measure_setup *setup, gp_metrics *out, double *write_s)
{
    const int32_t width = rows->width, height = rows->height;
    const int32_t per = gp__strip_rows(width, height, setup->frames);
    const bool by_ink = inks && inks->read;
    const size_t strip = (size_t)per * (size_t)width;
    float *rgb = gp__alloc_array(ctx, strip, 3 * sizeof(float));
    uint8_t *ink = gp__alloc_array(ctx, strip, 4);
    const int threads = gp__threads(ctx);
    /* a row of keys per thread: the keys of a whole strip would be the pass's largest buffer */
    gp__group_key *keys =
        gp__alloc_array(ctx, (size_t)threads * (size_t)width, sizeof(gp__group_key));
    uint32_t *ids = gp__alloc_array(ctx, strip, sizeof(uint32_t));
    gp__measure *m = NULL;
    gp_status st = rgb && ink && keys && ids ? gp__measure_begin(ctx, setup, &m) : ctx->last_status;
    double spent = 0;
    for (int32_t y0 = 0; st == GP_OK && y0 < height; y0 += per) {
        int32_t n_rows = height - y0 < per ? height - y0 : per;
        st = rows->read(rows->user, y0, n_rows, rgb);
        if (st == GP_OK && by_ink)
            st = inks->read(inks->user, y0, n_rows, ink);
        if (st != GP_OK)
            break;
        double t0 = gp_clock_seconds();
        int missing = 0;
#pragma omp parallel for schedule(static) reduction(+ : missing) num_threads(threads)
        for (int32_t r = 0; r < n_rows; r++) {
            size_t o = (size_t)r * (size_t)width;
#ifdef _OPENMP
            gp__group_key *row = keys + (size_t)omp_get_thread_num() * (size_t)width;
#else
            gp__group_key *row = keys;
#endif
            gp__groups_keys(groups, rgb + o * 3, by_ink ? ink + o * 4 : NULL, (size_t)width, row);
            if (!gp__groups_lookup(groups, row, (size_t)width, ids + o)) {
                missing++;
                continue;
            }
            if (q)
                for (int32_t x = 0; x < width; x++)
                    memcpy(ink + (o + (size_t)x) * 4, q + (size_t)ids[o + (size_t)x] * 4, 4);
        }
        if (missing) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, NULL,
                          "rows %d to %d differ from the first reading: the input changed "
                          "while it was being printed",
                          (int)y0, (int)(y0 + n_rows - 1));
            break;
        }
        if (write)
            st = write(user, y0, n_rows, ink);
        spent += gp_clock_seconds() - t0;
        if (st == GP_OK)
            st = gp__measure_rows(m, n_rows, rgb, ids);
        if (st == GP_OK)
            st = gp__progress(ctx, "write", (uint64_t)(y0 + n_rows), (uint64_t)height);
    }
    if (st == GP_OK) {
        st = gp__measure_end(m, out);
        m = NULL;
    }
    gp__measure_abort(m);
    gp__free(ctx, rgb);
    gp__free(ctx, ink);
    gp__free(ctx, keys);
    gp__free(ctx, ids);
    if (write_s)
        *write_s = spent;
    return st;
}
