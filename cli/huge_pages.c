/* SPDX-License-Identifier: MIT */
/*
 * The command's memory in transparent huge pages. A print touches some 60 MiB once through,
 * much of it in allocations the library does not make (OpenEXR's DWA decoder, libtiff); in a
 * virtual machine each 4 KiB page's first touch is a costly fault (5,400 faults, a tenth of the
 * courtyard print's time, measured: bench/RESULTS.md). glibc's malloc asks the kernel for huge
 * pages when its tunable glibc.malloc.hugetlb is 1, which is read only as a process starts: so
 * the command starts itself once more with it set, unless the caller set GLIBC_TUNABLES
 * (theirs is kept) or GLOSSPRINT_SMALL_PAGES. Only for inputs of at most SMALL_FILE bytes: a
 * wall-sized print's memory is its strips, which 2 MiB pages would round up (measured: 200 MP
 * peaked at 62 MiB instead of 50, no faster). Where the kernel gives huge pages only on
 * request (madvise, Debian's default) this is that request; where it gives none, nothing
 * changes.
 */
#include "cli.h"

#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#define SMALL_FILE ((int64_t)64 << 20)

/* Whether every regular file the arguments name is at most SMALL_FILE bytes. */
static bool
inputs_small(char **argv)
{
    for (char **a = argv + 1; *a; a++) {
        struct stat st;
        if ((*a)[0] != '-' && stat(*a, &st) == 0 && S_ISREG(st.st_mode) &&
            (int64_t)st.st_size > SMALL_FILE)
            return false;
    }
    return true;
}

void
cli_huge_pages(char **argv)
{
#if defined(__linux__) && defined(__GLIBC__)
    /* GLOSSPRINT_STARTED_AGAIN: once only, even where the loader drops GLIBC_TUNABLES
     * (a set-user-ID start) */
    if (getenv("GLIBC_TUNABLES") || getenv("GLOSSPRINT_SMALL_PAGES") ||
        getenv("GLOSSPRINT_STARTED_AGAIN") || !inputs_small(argv))
        return;
    if (setenv("GLOSSPRINT_STARTED_AGAIN", "1", 1) != 0 ||
        setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 0) != 0)
        return;
    execv("/proc/self/exe", argv);
    /* no /proc, or the binary is gone: go on as we are, without the tunable */
    unsetenv("GLIBC_TUNABLES");
    unsetenv("GLOSSPRINT_STARTED_AGAIN");
#else
    (void)argv;
#endif
}
