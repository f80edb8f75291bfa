/* SPDX-License-Identifier: MIT */
/*
 * The paper's method as written (optimize_paper.c): its ink and exposure steps.
 */
#ifndef GP_OPTIMIZE_OPTIMIZE_PAPER_H
#define GP_OPTIMIZE_OPTIMIZE_PAPER_H

#include "internal.h"
#include "optimize/job.h"

/* The paper's ink step and its exposure step (Eq. 7). */
gp_status gp__paper_ink_step(gp__job *job);
void gp__paper_exposure_step(gp__job *job);

#endif /* GP_OPTIMIZE_OPTIMIZE_PAPER_H */
