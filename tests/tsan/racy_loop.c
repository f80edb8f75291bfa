/* SPDX-License-Identifier: MIT */
/*
 * A loop with a data race on purpose: every thread adds into one shared sum with no reduction,
 * atomic or critical section. Built only with GP_TSAN; its ctest passes only when
 * ThreadSanitizer reports the race, which shows that the TSan build does catch races in
 * OpenMP code (a build that silently lost the instrumentation would fail it).
 */
#include <omp.h>
#include <stdio.h>

int
main(void)
{
    double sum = 0;
    int team = 0;
#pragma omp parallel num_threads(4)
    {
#pragma omp single
        team = omp_get_num_threads();
#pragma omp for schedule(static)
        for (int i = 0; i < 100000; i++)
            sum += (double)i; /* the race */
    }
    if (team < 2) {
        /* One thread cannot race: say so, so that the missing report is not mistaken. */
        fprintf(stderr, "racy_loop: the team has %d thread, no race is possible\n", team);
        return 1;
    }
    printf("racy_loop: %d threads, sum %.0f\n", team, sum);
    return 0;
}
