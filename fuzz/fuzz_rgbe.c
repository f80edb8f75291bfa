/* SPDX-License-Identifier: MIT */
/* libFuzzer target for the Radiance RGBE reader (fmt_rgbe.c). */
#include "fuzz_image.h"
#include "internal.h"
#include "formats/fmt_exr.h"
#include "formats/fmt_pfm.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* Inputs that another reader claims first are that reader's target's business. */
    if (!gp__exr_sniff(data, size) && !gp__pfm_sniff(data, size))
        fuzz_read_image(data, size, "fuzz.hdr");
    return 0;
}
