/* SPDX-License-Identifier: MIT */
/* The press job's identifier (job_id.c). */
#ifndef GP_PRESS_JOB_ID_H
#define GP_PRESS_JOB_ID_H

#include "internal.h"

/* 16 bytes that name this job: a hash of the clock, the process and `seed`. Not secret. */
void gp__sep_unique_id(const char *seed, uint8_t id[16]);

/* Writes "uuid:xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx" (46 bytes with the terminator). */
void gp__sep_uuid(const uint8_t id[16], char out[46]);

#endif /* GP_PRESS_JOB_ID_H */
