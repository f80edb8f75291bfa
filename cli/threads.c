/* SPDX-License-Identifier: MIT */
/*
 * Threads: libgomp prints "Thread creation failed" and exits the process when it cannot start
 * its pool (e.g. under `ulimit -v`), which would break the exit-code contract. So the command
 * first starts the threads itself, uses as many as could be started, and has OpenMP make its
 * pool at once, under the same conditions, so that later parallel regions reuse it.
 */
#include "cli.h"
#include "messages.h"
#include "threads.h"

#include <errno.h>
#include <omp.h>
#include <pthread.h>
#include <string.h>

/* What the probing threads wait on: they must all exist at once, as libgomp's pool does. */
typedef struct gate {
    pthread_mutex_t lock;
    pthread_cond_t open;
    bool opened;
} gate;

static void *
wait_at_gate(void *arg)
{
    gate *g = arg;
    pthread_mutex_lock(&g->lock);
    while (!g->opened)
        pthread_cond_wait(&g->open, &g->lock);
    pthread_mutex_unlock(&g->lock);
    return NULL;
}

/* How many of `want` extra threads can exist at once; *err is the first failure's errno. */
static int
probe(int want, int *err)
{
    gate g = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, false};
    pthread_t ids[1024];
    int made = 0;
    *err = 0;
    while (made < want && made < (int)(sizeof ids / sizeof ids[0])) {
        int e = pthread_create(&ids[made], NULL, wait_at_gate, &g);
        if (e != 0) {
            *err = e;
            break;
        }
        made++;
    }
    pthread_mutex_lock(&g.lock);
    g.opened = true;
    pthread_cond_broadcast(&g.open);
    pthread_mutex_unlock(&g.lock);
    for (int i = 0; i < made; i++)
        pthread_join(ids[i], NULL);
    return made;
}

int
cli_threads_start(int requested, bool quiet)
{
    int n = requested > 0 ? requested : omp_get_max_threads();
    if (n < 1)
        n = 1;
    int err;
    int extra = probe(n - 1, &err);
    if (extra < n - 1) {
        /* A quarter of what fitted: the stacks that exhausted the address space would leave
         * the run itself no memory, and libgomp starts threads again later in the run (it
         * ended some and started others mid-print, traced with strace) and ends the process
         * when it cannot. Under `ulimit -v 150000`, a print of sunset on --threads 64 so
         * failed in 6 of 80 runs with half of what fitted, and in none of 50 with a quarter. */
        int use = (extra + 1) / 4 > 1 ? (extra + 1) / 4 : 1;
        if (!quiet)
            cli_note("warning: only %d of %d threads could be started (%s): using %d", extra + 1, n,
                     strerror(err), use);
        n = use;
    }
    omp_set_num_threads(n);
    int seen = 0;
#pragma omp parallel num_threads(n)
    {
#pragma omp atomic
        seen++;
    }
    (void)seen;
    return n;
}
