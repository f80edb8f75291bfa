/* SPDX-License-Identifier: MIT */
/*
 * The order passes after the last iteration (optimize_order.c).
 */
#ifndef GP_OPTIMIZE_OPTIMIZE_ORDER_H
#define GP_OPTIMIZE_OPTIMIZE_ORDER_H

#include "internal.h"
#include "optimize/job.h"
#include "passes/pairs.h"

/* optimize_order.c: after the last iteration, colours take a just-darker colour's ink when it
 * costs them little (q: the colours' 8-bit inks, s: the exposures)... */
gp_status gp__share_inks(gp__job *job, uint8_t *q, const double *s);

/* ...then a local search keeps the HDR luminance order of image-neighbour colours. */
gp_status gp__repair_order(gp__job *job, const gp__pairs *pairs, uint8_t *q, const double *s);

#endif /* GP_OPTIMIZE_OPTIMIZE_ORDER_H */
