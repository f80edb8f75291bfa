/* SPDX-License-Identifier: MIT */
/* The press job's identifier: a version 4 UUID from the job's name, the time and the process,
 * which the PDF's trailer ID and its XMP metadata carry (sep_pdf.c). */
#include "press/job_id.h"

#include <stdio.h>
#include <time.h>
#include <unistd.h>

void
gp__sep_unique_id(const char *seed, uint8_t id[16])
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    uint64_t parts[4] = {(uint64_t)ts.tv_sec, (uint64_t)ts.tv_nsec, (uint64_t)getpid(),
                         (uint64_t)(uintptr_t)&ts};
    /* Two FNV-1a 64 hashes with different bases over the seed and the parts. */
    uint64_t hash[2] = {0xcbf29ce484222325ull, 0x84222325cbf29ce4ull};
    for (int k = 0; k < 2; k++) {
        for (const unsigned char *p = (const unsigned char *)seed; p && *p; p++)
            hash[k] = (hash[k] ^ *p) * 0x100000001b3ull;
        for (size_t i = 0; i < sizeof parts; i++)
            hash[k] = (hash[k] ^ ((const uint8_t *)parts)[i]) * 0x100000001b3ull;
    }
    for (int i = 0; i < 16; i++)
        id[i] = (uint8_t)(hash[i / 8] >> (8 * (i % 8)));
    id[6] = (uint8_t)((id[6] & 0x0f) | 0x40); /* an RFC 4122 version 4 (random) UUID */
    id[8] = (uint8_t)((id[8] & 0x3f) | 0x80);
}

void
gp__sep_uuid(const uint8_t id[16], char out[46])
{
    char *p = out + snprintf(out, 46, "uuid:");
    for (int i = 0; i < 16; i++) {
        p += snprintf(p, 3, "%02x", id[i]);
        if (i == 3 || i == 5 || i == 7 || i == 9)
            *p++ = '-';
    }
    *p = '\0';
}
