/* SPDX-License-Identifier: MIT */
/*
 * Our method's ink step (ink_step.c).
 */
#ifndef GP_OPTIMIZE_INK_STEP_H
#define GP_OPTIMIZE_INK_STEP_H

#include "internal.h"
#include "optimize/job.h"

/* Our method (ink_step.c): the sub-grid its seeds are searched in, built once; the ink step. */
gp_status gp__coarse_build(gp__job *job);
gp_status gp__ink_step(gp__job *job);

#endif /* GP_OPTIMIZE_INK_STEP_H */
