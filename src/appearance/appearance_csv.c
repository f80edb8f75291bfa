/* SPDX-License-Identifier: MIT */
/* The appearance table as CSV (gp_appearance_save_csv): one row per gamut sample and frame, for
 * a spreadsheet or a plot of how every ink looks over the sweep. */
#include "internal.h"
#include "core/atomic.h"

#include <errno.h>
#include <string.h>

/* The rows of the table; false on a write error. */
static bool
write_rows(FILE *fp, const gp_gamut *g, const gp_viewing *vw, const gp_appearance *app)
{
    fputs("r,g,b,w,frame,half_angle_deg,R,G,B\n", fp);
    const float *A = gp_appearance_table(app);
    const int T = gp_appearance_frames(app);
    size_t n = gp_appearance_samples(app);
    for (size_t k = 0; k < n && !ferror(fp); k++) {
        float ink[4];
        gp_gamut_sample_ink(g, k, ink);
        for (int t = 0; t < T; t++) {
            const float *x = A + (k * (size_t)T + (size_t)t) * 3;
            fprintf(fp, "%g,%g,%g,%g,%d,%.9g,%.9g,%.9g,%.9g\n", (double)ink[0], (double)ink[1],
                    (double)ink[2], (double)ink[3], t, gp_viewing_half_angle_deg(vw, t),
                    (double)x[0], (double)x[1], (double)x[2]);
        }
    }
    return !ferror(fp);
}

gp_status
gp_appearance_save_csv(gp_ctx *ctx, const gp_gamut *gamut, const gp_viewing *viewing,
                       const gp_appearance *appearance, const char *path)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!gamut || !viewing || !appearance || !path)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_appearance_save_csv: bad arguments");
    if (gp_appearance_samples(appearance) != gp_gamut_sample_count(gamut) ||
        gp_appearance_frames(appearance) != gp_viewing_frames(viewing))
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "the appearance table is not of this gamut and viewing");
    gp__atomic out;
    gp_status st = gp__atomic_begin(ctx, path, &out);
    if (st != GP_OK)
        return st;
    /* Millions of short rows: a large buffer, owned by the call (no static state). */
    char *buf = gp__alloc(ctx, (size_t)1 << 16);
    if (buf)
        setvbuf(out.fp, buf, _IOFBF, (size_t)1 << 16);
    if (!write_rows(out.fp, gamut, viewing, appearance)) {
        int err = errno;
        gp__atomic_abort(ctx, &out);
        st = gp__fail(ctx, GP_ERR_IO, path, "cannot write: %s", strerror(err));
    } else {
        st = gp__atomic_commit(ctx, &out);
    }
    gp__free(ctx, buf);
    return st;
}
