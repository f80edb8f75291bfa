/* SPDX-License-Identifier: MIT */
/*
 * The paper's method as written (Dong 2012, Sec. 3.3), so that it can be measured: the ink
 * step (the M nearest gamut samples by appearance over the 3T values, least-squares weights,
 * the weighted ink clamped into the gamut, Eq. 5) and the exposure step (Eq. 7). The ink is
 * then rounded to the 8 bits that are printed, and every error is that of the printed ink.
 */
#include "optimize/linalg.h"
#include "optimize/job.h"
#include "optimize/model.h"
#include "optimize/nearest.h"
#include "optimize/optimize_paper.h"
#include "optimize/targets.h"
#include "image/colors.h"

#include <math.h>
#include <string.h>

/* The ink values of gamut sample k (k = ((ir nG + ig) nB + ib) nW + iw). */
static void
sample_ink(const gp__model *m, size_t k, double ink[4])
{
    for (int c = 0; c < 4; c++)
        ink[c] = m->level[c][(k / m->stride[c]) % (size_t)m->count[c]];
}

gp_status
gp__paper_ink_step(gp__job *job)
{
    const gp__model *m = &job->model;
    int dims = m->dims, M = job->neighbours;
    int64_t count = (int64_t)job->colors.count;
    double u[GP__MAX_FRAMES];
    for (int t = 0; t < job->frames; t++)
        u[t] = exp2(job->s[t]);
#pragma omp parallel for schedule(dynamic, 64) num_threads(gp__threads(job->ctx))
    for (int64_t ci = 0; ci < count; ci++) {
        size_t c = (size_t)ci;
        float y[3 * GP__MAX_FRAMES];
        double yd[3 * GP__MAX_FRAMES], B[GP__MAX_NEIGHBOURS * 3 * GP__MAX_FRAMES];
        double w[GP__MAX_NEIGHBOURS];
        uint32_t idx[GP__MAX_NEIGHBOURS];
        gp__targets(job->colors.h + c * 3, u, job->frames, y);
        int found = gp__nn_query(job->nn, y, M, idx, NULL);
        for (int d = 0; d < dims; d++)
            yd[d] = y[d];
        for (int k = 0; k < found; k++) {
            const float *row = m->table + (size_t)idx[k] * (size_t)dims;
            for (int d = 0; d < dims; d++)
                B[(size_t)k * (size_t)dims + (size_t)d] = row[d];
        }
        /* Eq. 5: unconstrained least-squares weights of the M samples' appearances */
        gp__lstsq(found, dims, B, yd, w);
        double ink[4] = {0, 0, 0, 0}, ik[4];
        for (int k = 0; k < found; k++) {
            sample_ink(m, idx[k], ik);
            for (int i = 0; i < 4; i++)
                ink[i] += w[k] * ik[i];
        }
        uint8_t *q = job->q + c * 4;
        for (int i = 0; i < 4; i++) {
            /* "the closest ink combination in the gamut": the box of the grid, then the
             * nearest 8-bit value that is printed */
            double v = ink[i] < m->lo[i] ? m->lo[i] : (ink[i] > m->hi[i] ? m->hi[i] : ink[i]);
            if (!isfinite(ink[i]))
                v = m->lo[i];
            double r = floor(v + 0.5);
            r = r < m->qlo[i] ? m->qlo[i] : (r > m->qhi[i] ? m->qhi[i] : r);
            q[i] = (uint8_t)r;
            job->ink[c * 4 + (size_t)i] = (float)r;
        }
        gp__model_eval_u8(m, q, job->real + c * (size_t)dims);
    }
    return GP_OK;
}

void
gp__paper_exposure_step(gp__job *job)
{
    const gp__colors *col = &job->colors;
    int dims = job->model.dims;
    for (int t = 0; t < job->frames; t++) {
        /* Eq. 7 as the paper solves it: s'(t) = (1/N) sum_x I_r Iw / I_h over the samples
         * with I_h > 0 (I_h = 0 has no ratio), s = log2 s'. */
        double num = 0, den = 0;
        for (size_t c = 0; c < col->count; c++) {
            const float *a = job->real + c * (size_t)dims + (size_t)t * 3;
            for (int ch = 0; ch < 3; ch++) {
                double h = col->h[c * 3 + (size_t)ch];
                if (h > 0) {
                    num += col->weight[c] * (double)a[ch] / h;
                    den += col->weight[c];
                }
            }
        }
        double sp = den > 0 ? num / den : 0;
        /* a print that is black in this frame has no exposure: keep the one it had */
        if (sp > 0 && isfinite(sp)) {
            double s = log2(sp);
            job->s[t] = s > GP__EXPOSURE_LIMIT
                            ? GP__EXPOSURE_LIMIT
                            : (s < -GP__EXPOSURE_LIMIT ? -GP__EXPOSURE_LIMIT : s);
        }
    }
}
