/* SPDX-License-Identifier: MIT */
#include "measure/shown_targets.h"
#include "measure/seen.h"
#include "measure/ssim.h"

#include <math.h>
#include <string.h>

/* The luminances, a loop that vectorizes, then their encoding. */
GP__WIDE_VECTORS void
gp__shown_display_scaled(const gp__encode_table *tab, const float *restrict rgb, size_t n, float u,
                         float *restrict out)
{
    for (size_t i = 0; i < n; i++) {
        float c[3];
        for (int k = 0; k < 3; k++) {
            const float v = u * rgb[i * 3 + (size_t)k];
            c[k] = v < 0 ? 0 : (v > 1 ? 1 : v);
        }
        out[i] = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
    }
    gp__encode_run(tab, out, n);
}

/* Candidate k's target (the image at its exposure, clipped at white) into display luminances;
 * whether it is informative (enough of its pixels neither black nor white). The pixels in the
 * middle counted in an integer: a double's count made each addition wait for the one before. */
GP__WIDE_VECTORS static bool
target_display(const gp__shown_targets *tg, double e, float *restrict display)
{
    const size_t n = (size_t)tg->sw * (size_t)tg->sh;
    gp__shown_display_scaled(tg->tab, tg->image, n, (float)(exp2(e) / tg->key), display);
    uint32_t middle = 0;
    for (size_t i = 0; i < n; i++)
        middle += display[i] > GP__INFORMATIVE_DARK && display[i] < GP__INFORMATIVE_LIGHT;
    return (double)middle >= GP__INFORMATIVE_SHARE * (double)n;
}

void
gp__shown_target_ready(gp__shown_targets *tg, int k, float *work)
{
    if (__atomic_load_n(&tg->ready[k], __ATOMIC_ACQUIRE))
        return;
#ifdef _OPENMP
    omp_set_lock(&tg->locks[k]);
#endif
    if (!tg->ready[k]) {
        const size_t n = (size_t)tg->sw * (size_t)tg->sh;
        tg->slot[k] = __atomic_fetch_add(&tg->slots_taken, 1, __ATOMIC_RELAXED);
        float *display = tg->store + (size_t)tg->slot[k] * tg->per_slot;
        tg->informative[k] = target_display(tg, gp__shown_targets_exposure(tg, k), display);
        if (tg->informative[k])
            gp__ssim_reference(display, tg->sw, tg->sh, work, display + n);
        __atomic_store_n(&tg->ready[k], 1, __ATOMIC_RELEASE);
    }
#ifdef _OPENMP
    omp_unset_lock(&tg->locks[k]);
#endif
}

void
gp__shown_targets_destroy(gp__shown_targets *tg)
{
    if (!tg)
        return;
#ifdef _OPENMP
    for (int k = 0; tg->locks && k < tg->count; k++)
        omp_destroy_lock(&tg->locks[k]);
    gp__free(tg->ctx, tg->locks);
#endif
    void *owned[] = {tg->image, tg->tab, tg->informative, tg->store, tg->slot, tg->ready, tg};
    gp__free_each(tg->ctx, owned, sizeof owned / sizeof owned[0]);
}

void
gp__shown_grid(const double *exposures, int frames, double reach, double *first, int *count)
{
    double lo = exposures[0], hi = exposures[0];
    for (int t = 1; t < frames; t++) {
        lo = exposures[t] < lo ? exposures[t] : lo;
        hi = exposures[t] > hi ? exposures[t] : hi;
    }
    *first = floor((lo - reach) / GP__SHOWN_STEP) * GP__SHOWN_STEP;
    *count = (int)ceil((hi + reach - *first) / GP__SHOWN_STEP) + 1;
}

gp_status
gp__shown_targets_make(gp_ctx *ctx, const float *image, int32_t sw, int32_t sh,
                       const double *exposures, int frames, double reach, double key,
                       gp__shown_targets **out)
{
    *out = NULL;
    if (frames < 1 || sw < 1 || sh < 1)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "gp__shown_targets_make: bad arguments");
    gp__shown_targets *tg = gp__calloc_array(ctx, 1, sizeof *tg);
    if (!tg)
        return ctx->last_status;
    tg->ctx = ctx;
    tg->key = key;
    tg->sw = sw;
    tg->sh = sh;
    gp__shown_grid(exposures, frames, reach, &tg->first, &tg->count);
    const size_t n = (size_t)sw * (size_t)sh, count = (size_t)tg->count;
    tg->image = gp__alloc_array(ctx, n, 3 * sizeof(float));
    tg->tab = gp__alloc_array(ctx, 1, sizeof *tg->tab);
    tg->informative = gp__alloc_array(ctx, count, sizeof(bool));
    tg->per_slot = n + gp__ssim_reference_floats(sw, sh);
    tg->store = gp__alloc_array(ctx, count, tg->per_slot * sizeof(float));
    tg->slot = gp__alloc_array(ctx, count, sizeof(int));
    tg->ready = gp__calloc_array(ctx, count, sizeof(int));
#ifdef _OPENMP
    omp_lock_t *locks = gp__alloc_array(ctx, count, sizeof(omp_lock_t));
    for (size_t k = 0; locks && k < count; k++)
        omp_init_lock(&locks[k]);
    tg->locks = locks;
    const bool locked = locks != NULL;
#else
    const bool locked = true;
#endif
    if (!tg->image || !tg->tab || !tg->informative || !tg->store || !tg->slot || !tg->ready ||
        !locked) {
        gp__shown_targets_destroy(tg);
        return ctx->last_status;
    }
    memcpy(tg->image, image, n * 3 * sizeof(float));
    gp__encode_table_init(tg->tab);
    *out = tg;
    return GP_OK;
}

bool
gp__shown_targets_serve(const gp__shown_targets *tg, const float *image, int32_t sw, int32_t sh,
                        double first, int count, double key, int *offset)
{
    if (!tg || tg->sw != sw || tg->sh != sh || tg->key != key)
        return false;
    const double steps = (first - tg->first) / GP__SHOWN_STEP;
    *offset = (int)lround(steps);
    if ((double)*offset != steps || *offset < 0 || *offset + count > tg->count)
        return false;
    return memcmp(tg->image, image, (size_t)sw * (size_t)sh * 3 * sizeof(float)) == 0;
}
