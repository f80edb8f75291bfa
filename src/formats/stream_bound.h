/* SPDX-License-Identifier: MIT */
/*
 * How much of a stream an image may take (stream_bound.c).
 */
#ifndef GP_FORMATS_STREAM_BOUND_H
#define GP_FORMATS_STREAM_BOUND_H

#include "internal.h"
#include "core/input.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* The bound of gp__input_read for an image: its format's header says how large it can be. */
gp__bound gp__image_stream_bound(const uint8_t *data, size_t len, bool eof, uint64_t *total,
                                 int64_t dims[2]);

#endif /* GP_FORMATS_STREAM_BOUND_H */
