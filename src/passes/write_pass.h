/* SPDX-License-Identifier: MIT */
/*
 * Pass 2 (write_pass.c): the rows again, each pixel's ink sent to the caller and measured.
 */
#ifndef GP_PASSES_WRITE_PASS_H
#define GP_PASSES_WRITE_PASS_H

#include "internal.h"
#include "measure/measure.h"
#include "passes/gather.h"
#include "passes/groups.h"

/* Reads every row again, finds each pixel's group (by ink if inks.read), sends the print's
 * inks q[group] on to write (q NULL: an evaluation, nothing written) and measures the rows;
 * write_s gets the seconds spent finding groups and writing. */
gp_status gp__write_pass(gp_ctx *ctx, const gp__row_source *rows, const gp__ink_source *inks,
                         const gp__groups *groups, const uint8_t *q, gp_write_inks_fn write,
                         void *user, const gp__measure_setup *setup, gp_metrics *out,
                         double *write_s);

#endif /* GP_PASSES_WRITE_PASS_H */
