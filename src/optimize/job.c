/* SPDX-License-Identifier: MIT */
/* Eq. 1 on the job's colour table, which the driver and both exposure steps judge by: in
 * blocks whose sums are added in order, so it is the same bit for bit whatever the threads. */
#include "optimize/job.h"
#include "optimize/srgb_table.h"
#include "optimize/targets.h"
#include "image/colors.h"

#include <math.h>

/* Below this many colours a parallel region costs more than it saves (each colour is 3T
 * targets and errors, a few microseconds as displayed). */
#define PARALLEL_MIN 1024
/* Colours per block of job_objective: the blocks' sums are added in order, so the objective is
 * the same bit for bit whatever the threads. */
#define OBJECTIVE_BLOCK 1024

/* Eq. 1, or with `displayed` the same sum of squares as displayed (sRGB-encoded): what the
 * sweep's inks minimize, so what its iterations keep and stop on. */
static double
job_objective(const gp__job *job, const double *s, bool displayed)
{
    const gp__colors *col = &job->colors;
    int frames = job->frames, dims = job->dims;
    double u[GP__MAX_FRAMES], block[256], total = 0;
    for (int t = 0; t < frames; t++)
        u[t] = exp2(s[t]);
    gp__srgb_table tab;
    if (displayed)
        gp__srgb_table_init(&tab);
    size_t count = col->count;
    for (size_t base = 0; base < count; base += 256 * (size_t)OBJECTIVE_BLOCK) {
        size_t left = count - base;
        int64_t blocks = (int64_t)((left + OBJECTIVE_BLOCK - 1) / OBJECTIVE_BLOCK);
        if (blocks > 256)
            blocks = 256;
#pragma omp parallel for schedule(dynamic, 1)                                                      \
    num_threads(gp__threads(job->ctx)) if (count > PARALLEL_MIN)
        for (int64_t b = 0; b < blocks; b++) {
            size_t c0 = base + (size_t)b * OBJECTIVE_BLOCK;
            size_t c1 = c0 + OBJECTIVE_BLOCK < count ? c0 + OBJECTIVE_BLOCK : count;
            double sum = 0;
            for (size_t c = c0; c < c1; c++) {
                float y[3 * GP__MAX_FRAMES];
                gp__targets(col->h + c * 3, u, frames, y);
                const float *a = job->real + c * (size_t)dims;
                if (displayed)
                    for (int d = 0; d < dims; d++)
                        y[d] = gp__srgb_fast(&tab, y[d]);
                sum += col->weight[c] *
                       (displayed ? gp__display_error(&tab, a, y, dims) : gp__sq_error(a, y, dims));
            }
            block[b] = sum;
        }
        for (int64_t b = 0; b < blocks; b++)
            total += block[b];
    }
    return total;
}

double
gp__job_objective(const gp__job *job, const double *s)
{
    return job_objective(job, s, false);
}

double
gp__job_objective_displayed(const gp__job *job, const double *s)
{
    return job_objective(job, s, true);
}
