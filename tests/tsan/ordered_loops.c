/* SPDX-License-Identifier: MIT */
/*
 * The twin of racy_loop.c without a race: one parallel loop writes an array, the next reads it
 * through a different partition, so each thread reads what other threads wrote. Only the
 * OpenMP barrier between the loops orders those accesses. TSan cannot see a barrier inside an
 * uninstrumented runtime, so this passes only when the runtime tells TSan about it (LLVM's
 * libomp with Archer): without that it reports races that are not there.
 */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>

int
main(void)
{
    enum { N = 100000 };
    double *a = malloc(N * sizeof *a);
    if (!a) {
        fprintf(stderr, "ordered_loops: out of memory\n");
        return 1;
    }
    int team = 0;
    double sum = 0;
    for (int round = 0; round < 8; round++) {
#pragma omp parallel num_threads(4)
        {
#pragma omp single
            team = omp_get_num_threads();
#pragma omp for schedule(static)
            for (int i = 0; i < N; i++)
                a[i] = (double)(i + round);
#pragma omp for schedule(static) reduction(+ : sum)
            for (int i = 0; i < N; i++)
                sum += a[N - 1 - i];
        }
#pragma omp parallel for schedule(dynamic, 1000) num_threads(4)
        for (int i = 0; i < N; i++)
            a[i] *= 0.5;
    }
    free(a);
    /* sum over rounds r of (N(N-1)/2 + N r) */
    double want = 8.0 * N * (N - 1) / 2.0 + (double)N * 28.0;
    if (team < 2 || sum != want) {
        fprintf(stderr, "ordered_loops: %d threads, sum %.0f, expected %.0f\n", team, sum, want);
        return 1;
    }
    printf("ordered_loops: %d threads, sum %.0f\n", team, sum);
    return 0;
}
