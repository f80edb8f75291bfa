/* SPDX-License-Identifier: MIT */
/*
 * Our method's exposure step (exposure_step.c).
 */
#ifndef GP_OPTIMIZE_EXPOSURE_STEP_H
#define GP_OPTIMIZE_EXPOSURE_STEP_H

#include "internal.h"
#include "optimize/job.h"

/* Our exposure step (exposure_step.c). */
void gp__exposure_step(gp__job *job);

#endif /* GP_OPTIMIZE_EXPOSURE_STEP_H */
