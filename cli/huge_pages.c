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
 *
 * The restart must run this program and nothing else. /proc/self/exe is the file the kernel
 * started, which is not this program when a loader (`ld.so glossprint ...`, where it would run
 * the loader with our arguments, and so whatever they name) or an emulator such as valgrind
 * started it. So the file is opened, and run through that descriptor (fexecve) only if it is
 * the very file (device and inode) that this code is mapped from, as /proc/self/maps says;
 * under valgrind (its preload is in LD_PRELOAD), where the restart would leave the tool, never.
 */
#include "cli.h"
#include "huge_pages.h"

#include <fcntl.h>
#include <inttypes.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

extern char **environ;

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

#if defined(__linux__) && defined(__GLIBC__)
/* Whether the open file `fd` is the one this function's code is mapped from. */
static bool
is_this_program(int fd)
{
    struct stat sb;
    if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode))
        return false;
    FILE *maps = fopen("/proc/self/maps", "r");
    if (!maps)
        return false;
    const uintptr_t here = (uintptr_t)&is_this_program;
    bool same = false, found = false;
    char line[4352];
    while (!found && fgets(line, sizeof line, maps)) {
        uintptr_t lo, hi;
        unsigned int major_no, minor_no;
        unsigned long long inode;
        if (sscanf(line, "%" SCNxPTR "-%" SCNxPTR " %*4s %*x %x:%x %llu", &lo, &hi, &major_no,
                   &minor_no, &inode) != 5 ||
            here < lo || here >= hi)
            continue;
        found = true;
        same = inode != 0 && inode == (unsigned long long)sb.st_ino &&
               major_no == major(sb.st_dev) && minor_no == minor(sb.st_dev);
    }
    fclose(maps);
    return same;
}
#endif

void
cli_huge_pages(char **argv)
{
#if defined(__linux__) && defined(__GLIBC__)
    /* GLOSSPRINT_STARTED_AGAIN: once only, even where the loader drops GLIBC_TUNABLES
     * (a set-user-ID start) */
    const char *preload = getenv("LD_PRELOAD");
    if (getenv("GLIBC_TUNABLES") || getenv("GLOSSPRINT_SMALL_PAGES") ||
        getenv("GLOSSPRINT_STARTED_AGAIN") || (preload && strstr(preload, "vgpreload")) ||
        !inputs_small(argv))
        return;
    int self = open("/proc/self/exe", O_RDONLY | O_CLOEXEC);
    if (self < 0)
        return; /* no /proc: go on as we are */
    if (!is_this_program(self) || setenv("GLOSSPRINT_STARTED_AGAIN", "1", 1) != 0 ||
        setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 0) != 0) {
        close(self);
        return;
    }
    fexecve(self, argv, environ);
    /* the binary could not be run again: go on as we are, without the tunable */
    close(self);
    unsetenv("GLIBC_TUNABLES");
    unsetenv("GLOSSPRINT_STARTED_AGAIN");
#else
    (void)argv;
#endif
}
