/* SPDX-License-Identifier: MIT */
/*
 * Signals: the command's temporary files (reported by the library's temp callback) are removed
 * when SIGINT, SIGTERM or SIGHUP ends it, by the handler on the thread that runs the library, and a
 * closed pipe (SIGPIPE) becomes a write error that is reported and cleaned up like any other
 * instead of a silent death (and so does a file-size limit, SIGXFSZ).
 */
#include "cli.h"
#include "signals.h"

#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Enough for every frame of a held render (16 outputs x 256 frames) and a few more. */
#define MAX_TEMPS 8192

/* The temporaries that exist now. The handler reads them on the library thread, between two
 * temp events (the library defers the signals over each); each slot is still one lock-free
 * pointer, a path copied before it is published and unpublished before it is freed, so that no
 * interleaving shows it half an entry, and the handler only reads slots and calls unlink, which
 * is async-signal-safe. */
static _Atomic(char *) temps[MAX_TEMPS];

static const int fatal_signals[] = {SIGINT, SIGTERM, SIGHUP};

/* The thread that runs the library, and so makes and reports every temporary: the library
 * blocks the fatal signals there from a temporary's creation until it is reported (and from
 * its removal or rename until that is), so only there does the handler never fall between. */
static pthread_t library_thread;

static void
on_fatal_signal(int sig)
{
    /* The kernel gives a signal to any thread that does not block it, an OpenMP worker too,
     * where the handler would race the library thread's next temporary: hand it on, to wait
     * there until the library lets it in. (pthread_self and pthread_kill are async-signal-safe;
     * pthread_equal compares two values.) */
    if (!pthread_equal(pthread_self(), library_thread)) {
        pthread_kill(library_thread, sig);
        return;
    }
    for (size_t i = 0; i < MAX_TEMPS; i++) {
        char *path = atomic_load(&temps[i]);
        if (path)
            unlink(path);
    }
    /* Die of the signal itself, so that the parent sees how the command ended. */
    signal(sig, SIG_DFL);
    raise(sig);
}

void
cli_temp_event(void *user, const char *path, int created)
{
    (void)user;
    if (created) {
        size_t n = strlen(path) + 1;
        char *copy = malloc(n);
        if (!copy)
            return; /* untracked: it is still removed by every path but a signal */
        memcpy(copy, path, n);
        for (size_t i = 0; i < MAX_TEMPS; i++) {
            char *expected = NULL;
            if (atomic_compare_exchange_strong(&temps[i], &expected, copy))
                return;
        }
        free(copy);
        return;
    }
    for (size_t i = 0; i < MAX_TEMPS; i++) {
        char *p = atomic_load(&temps[i]);
        if (p && strcmp(p, path) == 0) {
            if (atomic_compare_exchange_strong(&temps[i], &p, NULL))
                free(p);
            return;
        }
    }
}

void
cli_signals_install(void)
{
    library_thread = pthread_self();
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++)
        sigaddset(&sa.sa_mask, fatal_signals[i]);
    for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++) {
        struct sigaction old;
        /* A signal the caller ignores (nohup) stays ignored. */
        if (sigaction(fatal_signals[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue;
        sigaction(fatal_signals[i], &sa, NULL);
    }
    signal(SIGPIPE, SIG_IGN);
    /* Past RLIMIT_FSIZE a write fails with EFBIG, reported as an I/O error like a full disk. */
    signal(SIGXFSZ, SIG_IGN);
}
