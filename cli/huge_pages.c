/* SPDX-License-Identifier: MIT */
/*
 * The command's memory in transparent huge pages. A print touches some 60 MiB once through,
 * much of it in allocations the library does not make (OpenEXR's DWA decoder, libtiff); in a
 * virtual machine each 4 KiB page's first touch is a costly fault (5,400 faults, a tenth of the
 * courtyard print's time, measured: bench/RESULTS.md). glibc's malloc asks the kernel for huge
 * pages when its tunable glibc.malloc.hugetlb is 1, which is read only as a process starts: so
 * the command starts itself once more with it set, unless the caller set GLIBC_TUNABLES
 * (theirs is kept) or GLOSSPRINT_SMALL_PAGES. Where the kernel gives huge pages only on
 * request (madvise, Debian's default) this is that request; where it gives none, nothing
 * changes.
 */
#include "cli.h"

#include <stdlib.h>
#include <unistd.h>

void
cli_huge_pages(char **argv)
{
#if defined(__linux__) && defined(__GLIBC__)
    if (getenv("GLIBC_TUNABLES") || getenv("GLOSSPRINT_SMALL_PAGES"))
        return;
    if (setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 0) != 0)
        return;
    execv("/proc/self/exe", argv);
    /* no /proc, or the binary is gone: go on as we are, without the tunable */
    unsetenv("GLIBC_TUNABLES");
#else
    (void)argv;
#endif
}
