/* SPDX-License-Identifier: MIT */
/* libFuzzer target for the OpenEXR reader (fmt_exr.c). */
#include "fuzz_image.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_read_image(data, size, "fuzz.exr");
    return 0;
}
