/* SPDX-License-Identifier: MIT */
/*
 * Atomic output (atomic.c): a temporary file beside the target, renamed on success, and the held
 * outputs' commit.
 */
#ifndef GP_CORE_ATOMIC_H
#define GP_CORE_ATOMIC_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* A file being written under a temporary name beside its final path. */
typedef struct gp__atomic {
    char *final_path; /* NULL for standard output */
    char *tmp_path;   /* the temporary file, in the final path's directory (or the temporary
                         folder for standard output, a device or a FIFO) */
    FILE *fp;         /* open for writing on tmp_path */
    bool stream;      /* final_path is a character device or FIFO: copied into, never renamed */
} gp__atomic;

/* Creates the temporary file for `path` ("-": standard output). Refuses an empty path, a
 * directory, a socket, a block device, an input this context read, and an output it already
 * holds. A symbolic link is followed, so the file it names is replaced and the link kept. */
gp_status gp__atomic_begin(gp_ctx *ctx, const char *path, gp__atomic *out);

/* Closes the temporary file and renames it into place (or copies it to standard output, a
 * device or a FIFO), or, while the context holds outputs, keeps it for gp_ctx_commit_outputs.
 * On failure the temporary file is removed and the final path is untouched. Always releases. */
gp_status gp__atomic_commit(gp_ctx *ctx, gp__atomic *a);

/* Opens a device or FIFO output for writing (NULL: standard output), waiting a while for a
 * FIFO's reader; -1 (reported) on failure. */
int gp__stream_open(gp_ctx *ctx, const char *final_path);

/* Copies a finished temporary file into `fd` (from gp__stream_open), closes it unless it is
 * standard output, and removes the temporary file. A reader that takes nothing for a second
 * while SIGINT, SIGTERM or SIGHUP is held ends the copy (GP_ERR_CANCELLED). */
gp_status gp__stream_fill(gp_ctx *ctx, const char *tmp_path, const char *final_path, int fd);

/* Renames a finished temporary file onto its target; removes it if that fails. */
gp_status gp__output_rename(gp_ctx *ctx, const char *tmp_path, const char *final_path);

/* Closes and removes the temporary file. Safe on a zeroed or released gp__atomic. */
void gp__atomic_abort(gp_ctx *ctx, gp__atomic *a);

/* The temporary of the output this context holds for `path` ("-": standard output), or NULL
 * if it holds none. Borrowed. */
const char *gp__held_temp(const gp_ctx *ctx, const char *path);

/* The folders the renames of a commit write into, each locked (flock) for the commit. */
typedef struct gp__commit_locks {
    int fd[16];
    size_t count;
} gp__commit_locks;

/* Locks the folder of every held output that is renamed into place, in one order (device,
 * inode) for every process, so that two runs writing the same outputs commit one after the
 * other, never interleaved. Best effort: a folder that cannot be opened or locked (a file
 * system without flock) is left unlocked, the latter with a warning, and past 16 folders the
 * rest are. */
void gp__commit_lock(gp_ctx *ctx, gp__commit_locks *locks);
void gp__commit_unlock(gp__commit_locks *locks);

#endif /* GP_CORE_ATOMIC_H */
