/* SPDX-License-Identifier: MIT */
/*
 * The measures of docs/design.md ("Measures") of an ink map against an HDR image in memory:
 * those of an evaluation at the given exposures (the passes of passes.h).
 */
#include "internal.h"
#include "image/image.h"

gp_status
gp_metrics_compute(gp_ctx *ctx, const gp_image *image, const gp_gamut *gamut,
                   const gp_appearance *appearance, const gp_inkmap *inkmap,
                   const double *exposures, gp_metrics *out)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!image || !inkmap || !exposures || !out || !gp__output_size_ok(out->size, sizeof *out))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL,
                        "gp_metrics_compute: bad arguments (initialize the metrics with "
                        "GP_METRICS_INIT)");
    /* one definition of the measures: those of an evaluation at the given exposures */
    gp_solution *sol = NULL;
    gp_status st = gp_evaluate(ctx, image, gamut, appearance, inkmap, exposures, &sol);
    if (st != GP_OK)
        return st;
    gp__output_copy(out, gp_solution_metrics(sol));
    gp_solution_destroy(sol);
    return GP_OK;
}
