/* SPDX-License-Identifier: MIT */
/*
 * Atomic output: write beside the target under a temporary name, rename on success. Only a
 * regular file (or nothing) is ever replaced by a rename: standard output, a character device
 * and a FIFO get the finished bytes copied into them, and anything else is refused. While the
 * context holds outputs, a finished file waits under its temporary name for the others.
 */
#include "internal.h"
#include "checked.h"
#include "core/atomic.h"
#include "core/input.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* How long a FIFO output may have no reader. */
#define FIFO_READER_WAIT_MS 10000
/* How long a stream's reader may take nothing while a held SIGINT, SIGTERM or SIGHUP waits for
 * the copy to end: past it the copy is given up, so that a reader that stopped reading cannot
 * make the command deaf to everything but SIGKILL. */
#define STALLED_READER_MS 1000
/* The most a stream is given at once: a pipe that polls writable takes PIPE_BUF bytes (Linux's
 * pipe_poll: a free page) without blocking, so the copy is never stuck in one write. */
#define STREAM_CHUNK 4096
/* The longest file name a temporary may have: NAME_MAX of Linux's file systems (ext4, xfs,
 * btrfs, tmpfs). */
#define TEMP_NAME_MAX 255

static bool
is_stdout(const char *path)
{
    return strcmp(path, "-") == 0;
}

/* The process's umask, read without changing it where Linux reports it in /proc: umask(2) can
 * only be read by setting it, which would race with other threads of a host program that create
 * files. Without a readable /proc that is still better than ignoring the umask (an output came
 * out 0644 under umask 077), so it is read by setting it back at once. */
static mode_t
current_umask(void)
{
    FILE *fp = fopen("/proc/self/status", "r");
    unsigned int mask = 0;
    bool found = false;
    char line[256];
    while (fp && !found && fgets(line, sizeof line, fp))
        found = sscanf(line, "Umask: %o", &mask) == 1;
    if (fp)
        fclose(fp);
    if (found)
        return (mode_t)(mask & 0777);
    mode_t old = umask(077);
    umask(old);
    return old;
}

/* mkstemp makes the file 0600; give it the mode a plainly created file would have, or the
 * permissions of the file it replaces, without its set-user-ID, set-group-ID and sticky bits
 * (as cp and install drop them: a replaced program's privileges must not pass to our output). */
static void
set_final_mode(int fd, const char *final_path)
{
    struct stat sb;
    mode_t mode = (mode_t)(0666 & ~current_umask());
    if (final_path && stat(final_path, &sb) == 0)
        mode = sb.st_mode & 0777;
    (void)fchmod(fd, mode);
}

/* Where `path` really writes: a symbolic link is followed to the file it names, so that the
 * rename replaces that file and leaves the link. Owned (gp__free); NULL on failure (reported). */
static char *
resolve_target(gp_ctx *ctx, const char *path)
{
    struct stat lsb;
    if (lstat(path, &lsb) == 0 && S_ISLNK(lsb.st_mode)) {
        char *real = realpath(path, NULL);
        if (real) {
            char *copy = gp__strdup(ctx, real);
            free(real);
            return copy;
        }
        /* A link to nothing or a loop of links: the rename would replace the link itself with
         * a regular file, and only regular files are ever replaced. */
        int e = errno;
        const char *why = e == ELOOP    ? "that loops"
                          : e == ENOENT ? "to a missing file"
                                        : "that cannot be followed";
        gp__fail(ctx, GP_ERR_IO, path,
                 "is a symbolic link %s (%s): refusing to replace the link with a file (write to "
                 "the file it should name, or remove the link)",
                 why, strerror(e));
        return NULL;
    }
    return gp__strdup(ctx, path);
}

/* Whether an existing target may be written, and how: false (reported) if not. */
static gp_status
check_target(gp_ctx *ctx, const char *path, bool *stream)
{
    *stream = false;
    struct stat sb;
    if (stat(path, &sb) != 0)
        return GP_OK; /* nothing there yet (or unreachable: creating the temporary will say) */
    if (S_ISDIR(sb.st_mode))
        return gp__fail(ctx, GP_ERR_IO, path, "is a directory");
    if (S_ISCHR(sb.st_mode) || S_ISFIFO(sb.st_mode)) {
        *stream = true;
        return GP_OK;
    }
    if (!S_ISREG(sb.st_mode))
        return gp__fail(ctx, GP_ERR_IO, path,
                        "not a regular file, character device or FIFO: refusing to write it");
    return GP_OK;
}

static bool
held_already(const gp_ctx *ctx, const char *final_path)
{
    struct stat a, b;
    bool exists = stat(final_path, &a) == 0;
    for (size_t i = 0; i < ctx->held_count; i++) {
        const char *other = ctx->held[i].final_path;
        if (!other)
            continue;
        if (strcmp(other, final_path) == 0)
            return true;
        if (exists && stat(other, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino)
            return true;
    }
    return false;
}

gp_status
gp__atomic_begin(gp_ctx *ctx, const char *path, gp__atomic *out)
{
    memset(out, 0, sizeof *out);
    if (!path[0])
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "an output file name is empty");
    const bool to_stdout = is_stdout(path);
    bool stream = to_stdout;
    gp_status st = to_stdout ? GP_OK : check_target(ctx, path, &stream);
    if (st != GP_OK)
        return st;
    const char *replaced = to_stdout ? NULL : gp__input_replaced_by(ctx, path);
    if (replaced)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path,
                        "would overwrite the input %s: choose another output", replaced);
    if (!to_stdout) {
        out->final_path = stream ? gp__strdup(ctx, path) : resolve_target(ctx, path);
        if (!out->final_path)
            return ctx->last_status;
        if (held_already(ctx, out->final_path)) {
            gp__atomic_abort(ctx, out);
            return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "is written twice by one run");
        }
    }
    /* A stream has no folder of its own to hold the temporary (it may be /dev). */
    char base[PATH_MAX + 32];
    if (stream)
        snprintf(base, sizeof base, "%s/glossprint-out", gp__temp_dir());
    const char *name = stream ? base : out->final_path;
    size_t len = strlen(name), n;
    if (!gp__size_add(len, sizeof ".tmp-XXXXXX", &n) || n > PATH_MAX) {
        gp__atomic_abort(ctx, out);
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "path too long (%zu bytes, at most %d)", len,
                        PATH_MAX - (int)sizeof ".tmp-XXXXXX");
    }
    /* The temporary's name keeps within a file name's 255 bytes (NAME_MAX on Linux's file
     * systems): a legal name of 245 bytes and more is cut before its suffix. */
    const char *slash = strrchr(name, '/');
    size_t dir_len = slash ? (size_t)(slash - name) + 1 : 0;
    size_t keep = len - dir_len;
    if (keep + sizeof ".tmp-XXXXXX" - 1 > TEMP_NAME_MAX)
        keep = TEMP_NAME_MAX - (sizeof ".tmp-XXXXXX" - 1);
    out->tmp_path = gp__alloc(ctx, n);
    if (!out->tmp_path) {
        gp__atomic_abort(ctx, out);
        return ctx->last_status;
    }
    snprintf(out->tmp_path, n, "%.*s%.*s.tmp-XXXXXX", (int)dir_len, name, (int)keep,
             name + dir_len);
    int fd = gp__temp_create(ctx, out->tmp_path);
    if (fd < 0) {
        int e = errno;
        gp__free(ctx, out->tmp_path);
        out->tmp_path = NULL;
        gp__atomic_abort(ctx, out);
        return gp__fail(ctx, GP_ERR_IO, path, "cannot create a temporary file %s: %s",
                        stream ? "in the temporary folder" : "beside it", strerror(e));
    }
    out->stream = stream;
    set_final_mode(fd, stream ? NULL : out->final_path);
    out->fp = fdopen(fd, "wb");
    if (!out->fp) {
        int e = errno;
        close(fd);
        gp__atomic_abort(ctx, out);
        return gp__fail(ctx, GP_ERR_IO, path, "cannot open temporary file: %s", strerror(e));
    }
    return GP_OK;
}

/* A FIFO without a reader is waited for, not hung on. */
int
gp__stream_open(gp_ctx *ctx, const char *final_path)
{
    if (!final_path)
        return STDOUT_FILENO;
    struct timespec pause = {0, 20000000};
    for (int waited = 0;; waited += 20) {
        int fd = open(final_path, O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
        if (fd >= 0) {
            int flags = fcntl(fd, F_GETFL);
            if (flags >= 0)
                (void)fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
            return fd;
        }
        if (errno != ENXIO || waited >= FIFO_READER_WAIT_MS) {
            int e = errno;
            gp__fail(ctx, GP_ERR_IO, final_path, "cannot open for writing: %s",
                     e == ENXIO ? "a FIFO with no reader" : strerror(e));
            return -1;
        }
        nanosleep(&pause, NULL);
    }
}

/* Whether SIGINT, SIGTERM or SIGHUP waits, held, for this thread. */
static bool
stop_pending(void)
{
    sigset_t pending;
    if (sigpending(&pending) != 0)
        return false;
    return sigismember(&pending, SIGINT) == 1 || sigismember(&pending, SIGTERM) == 1 ||
           sigismember(&pending, SIGHUP) == 1;
}

/* Writes `n` bytes into a stream. A commit holds the signals over its copies, as over its
 * renames; each write waits (poll) until the stream can take a chunk, and a reader that takes
 * nothing for STALLED_READER_MS while a signal is held ends the copy with GP_ERR_CANCELLED. */
static gp_status
stream_write(gp_ctx *ctx, const char *shown, int out, const uint8_t *buf, size_t n)
{
    int idle_ms = 0;
    for (size_t done = 0; done < n;) {
        struct pollfd p = {out, POLLOUT, 0};
        int ready = poll(&p, 1, 100);
        if (ready < 0 && errno != EINTR)
            return gp__fail(ctx, GP_ERR_IO, shown, "cannot write: %s", strerror(errno));
        if (ready <= 0) {
            idle_ms += ready == 0 ? 100 : 0;
            if (idle_ms >= STALLED_READER_MS && stop_pending())
                return gp__fail(ctx, GP_ERR_CANCELLED, shown,
                                "its reader took nothing for %d ms while a signal asked to stop: "
                                "the copy was ended at %zu of %zu bytes",
                                idle_ms, done, n);
            continue;
        }
        size_t len = n - done < STREAM_CHUNK ? n - done : STREAM_CHUNK;
        ssize_t w = write(out, buf + done, len);
        if (w < 0 && (errno == EINTR || errno == EAGAIN))
            continue;
        if (w <= 0)
            return gp__fail(ctx, GP_ERR_IO, shown, "cannot write: %s",
                            w < 0 ? strerror(errno) : "nothing written");
        done += (size_t)w;
        idle_ms = 0;
    }
    return GP_OK;
}

gp_status
gp__stream_fill(gp_ctx *ctx, const char *tmp_path, const char *final_path, int out)
{
    const char *shown = final_path ? final_path : "-";
    int in = open(tmp_path, O_RDONLY | O_CLOEXEC);
    gp_status st = GP_OK;
    if (in < 0)
        st = gp__fail(ctx, GP_ERR_IO, shown, "cannot reopen temporary file: %s", strerror(errno));
    uint8_t buf[65536];
    while (st == GP_OK) {
        ssize_t got = read(in, buf, sizeof buf);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0)
            st = gp__fail(ctx, GP_ERR_IO, shown, "cannot read temporary file: %s", strerror(errno));
        if (got <= 0)
            break;
        st = stream_write(ctx, shown, out, buf, (size_t)got);
    }
    if (in >= 0)
        close(in);
    if (final_path && close(out) != 0 && st == GP_OK)
        st = gp__fail(ctx, GP_ERR_IO, shown, "cannot write: %s", strerror(errno));
    gp__temp_remove(ctx, tmp_path, true);
    return st;
}

gp_status
gp__output_rename(gp_ctx *ctx, const char *tmp_path, const char *final_path)
{
    if (gp__temp_rename(ctx, tmp_path, final_path) == 0)
        return GP_OK;
    gp_status st =
        gp__fail(ctx, GP_ERR_IO, final_path, "cannot rename into place: %s", strerror(errno));
    gp__temp_remove(ctx, tmp_path, true);
    return st;
}

/* Keeps a finished output for gp_ctx_commit_outputs; takes the strings on every path. */
static gp_status
hold(gp_ctx *ctx, gp__atomic *a)
{
    if (ctx->held_count == ctx->held_cap) {
        size_t cap = ctx->held_cap ? 2 * ctx->held_cap : 8;
        gp__held *grown = gp__alloc_array(ctx, cap, sizeof *grown);
        if (!grown) {
            gp__temp_remove(ctx, a->tmp_path, true);
            return ctx->last_status;
        }
        if (ctx->held_count)
            memcpy(grown, ctx->held, ctx->held_count * sizeof *grown);
        gp__free(ctx, ctx->held);
        ctx->held = grown;
        ctx->held_cap = cap;
    }
    ctx->held[ctx->held_count++] = (gp__held){a->tmp_path, a->final_path, a->stream, -1};
    a->tmp_path = a->final_path = NULL;
    return GP_OK;
}

gp_status
gp__atomic_commit(gp_ctx *ctx, gp__atomic *a)
{
    const char *shown = a->final_path ? a->final_path : "-";
    gp_status st = GP_OK;
    if (a->fp) {
        bool bad = ferror(a->fp) != 0;
        errno = 0;
        if (fclose(a->fp) != 0 || bad)
            st = gp__fail(ctx, GP_ERR_IO, shown, "cannot write: %s",
                          errno ? strerror(errno) : "write error");
        a->fp = NULL;
    }
    /* Writers open side by side (strip writers) all began before either was held. */
    if (st == GP_OK && ctx->holding && a->final_path && held_already(ctx, a->final_path)) {
        st = gp__fail(ctx, GP_ERR_INVALID_ARG, a->final_path, "is written twice by one run");
        gp__temp_remove(ctx, a->tmp_path, true);
    } else if (st == GP_OK && ctx->holding)
        st = hold(ctx, a);
    else if (st == GP_OK && a->final_path && !a->stream)
        st = gp__output_rename(ctx, a->tmp_path, a->final_path);
    else if (st == GP_OK) {
        int fd = gp__stream_open(ctx, a->final_path);
        if (fd < 0) {
            st = ctx->last_status;
            gp__temp_remove(ctx, a->tmp_path, true);
        } else {
            st = gp__stream_fill(ctx, a->tmp_path, a->final_path, fd);
        }
    } else
        gp__temp_remove(ctx, a->tmp_path, true);
    gp__free(ctx, a->tmp_path);
    gp__free(ctx, a->final_path);
    memset(a, 0, sizeof *a);
    return st;
}

void
gp__atomic_abort(gp_ctx *ctx, gp__atomic *a)
{
    if (a->fp)
        fclose(a->fp);
    if (a->tmp_path)
        gp__temp_remove(ctx, a->tmp_path, true);
    gp__free(ctx, a->tmp_path);
    gp__free(ctx, a->final_path);
    memset(a, 0, sizeof *a);
}

const char *
gp__held_temp(const gp_ctx *ctx, const char *path)
{
    char real[PATH_MAX];
    struct stat lsb;
    const char *target = path;
    if (!is_stdout(path) && lstat(path, &lsb) == 0 && S_ISLNK(lsb.st_mode) && realpath(path, real))
        target = real;
    for (size_t i = 0; i < ctx->held_count; i++) {
        const gp__held *h = &ctx->held[i];
        if (!h->tmp_path)
            continue;
        if (h->final_path ? strcmp(h->final_path, target) == 0 : is_stdout(path))
            return h->tmp_path;
    }
    return NULL;
}

/* The folder part of `path` into `dir` (size PATH_MAX): "." for a bare name. */
static void
folder_of(const char *path, char *dir)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, PATH_MAX, ".");
    else if (slash == path)
        snprintf(dir, PATH_MAX, "/");
    else
        snprintf(dir, PATH_MAX, "%.*s", (int)(slash - path), path);
}

void
gp__commit_lock(gp_ctx *ctx, gp__commit_locks *locks)
{
    struct {
        int fd;
        dev_t dev;
        ino_t ino;
        const char *output; /* the first held output in the folder, to name it */
    } found[sizeof locks->fd / sizeof locks->fd[0]];
    size_t n = 0;
    const size_t cap = sizeof found / sizeof found[0];
    char dir[PATH_MAX];
    for (size_t i = 0; i < ctx->held_count && n < cap; i++) {
        const gp__held *h = &ctx->held[i];
        if (h->stream || !h->final_path)
            continue;
        folder_of(h->final_path, dir);
        int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        struct stat sb;
        if (fd < 0)
            continue; /* the rename into it will fail and say why */
        bool seen = fstat(fd, &sb) != 0;
        for (size_t k = 0; !seen && k < n; k++)
            seen = found[k].dev == sb.st_dev && found[k].ino == sb.st_ino;
        if (seen) {
            close(fd);
            continue;
        }
        /* insertion in (device, inode) order: every process locks two folders in one order */
        size_t at = n++;
        while (at > 0 && (found[at - 1].dev > sb.st_dev ||
                          (found[at - 1].dev == sb.st_dev && found[at - 1].ino > sb.st_ino))) {
            found[at] = found[at - 1];
            at--;
        }
        found[at].fd = fd;
        found[at].dev = sb.st_dev;
        found[at].ino = sb.st_ino;
        found[at].output = h->final_path;
    }
    locks->count = 0;
    for (size_t k = 0; k < n; k++) {
        int rc;
        do
            rc = flock(found[k].fd, LOCK_EX);
        while (rc != 0 && errno == EINTR);
        /* A file system without flock (some FUSE and network ones: ENOLCK, EOPNOTSUPP, ENOSYS)
         * leaves the folder unlocked: the commit goes on, as it did before locks, and says so,
         * since two runs committing there at once may then leave a pair of two runs (which the
         * readers still refuse by its digest). */
        if (rc != 0)
            gp__warn(ctx, found[k].output,
                     "its folder cannot be locked (flock: %s): runs that commit into it at the "
                     "same time are not kept apart",
                     strerror(errno));
        locks->fd[locks->count++] = found[k].fd;
    }
}

void
gp__commit_unlock(gp__commit_locks *locks)
{
    /* closing the descriptor releases its lock */
    for (size_t k = locks->count; k > 0; k--)
        close(locks->fd[k - 1]);
    locks->count = 0;
}

void
gp_ctx_hold_outputs(gp_ctx *ctx)
{
    if (ctx)
        ctx->holding = true;
}

static void
release_held(gp_ctx *ctx)
{
    for (size_t i = 0; i < ctx->held_count; i++) {
        gp__held *h = &ctx->held[i];
        if (h->tmp_path)
            gp__temp_remove(ctx, h->tmp_path, true);
        if (h->fd > 2)
            close(h->fd);
        gp__free(ctx, h->tmp_path);
        gp__free(ctx, h->final_path);
    }
    gp__free(ctx, ctx->held);
    ctx->held = NULL;
    ctx->held_count = ctx->held_cap = 0;
    ctx->holding = false;
}

/* First every device or FIFO is opened (a FIFO may wait for its reader), so that nothing is
 * in place before all can be; then the renames, the commit itself; then the copies, still under
 * the held signals (a signal in a copy would otherwise end it half written, after the renames). */
gp_status
gp_ctx_commit_outputs(gp_ctx *ctx)
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    gp_status st = GP_OK;
    for (size_t i = 0; st == GP_OK && i < ctx->held_count; i++) {
        gp__held *h = &ctx->held[i];
        if (h->stream || !h->final_path) {
            h->fd = gp__stream_open(ctx, h->final_path);
            if (h->fd < 0)
                st = ctx->last_status;
        }
    }
    /* The renames are one step: another run committing the same outputs waits for the folders'
     * locks, and a SIGINT, SIGTERM or SIGHUP that comes meanwhile is held until the last rename
     * is done (the command's handler would otherwise end it between two, the new ink map beside
     * the old report). Only SIGKILL or a crash can still stop it between two renames, which the
     * report's record of the ink map's digest lets a reader see. */
    gp__commit_locks locks = {{0}, 0};
    sigset_t saved;
    sigemptyset(&saved);
    bool signals_held = false;
    if (st == GP_OK) {
        gp__commit_lock(ctx, &locks);
        signals_held = gp__signals_hold(ctx, &saved);
    }
    for (size_t i = 0; st == GP_OK && i < ctx->held_count; i++) {
        gp__held *h = &ctx->held[i];
        if (h->stream || !h->final_path)
            continue;
        st = gp__output_rename(ctx, h->tmp_path, h->final_path);
        gp__free(ctx, h->tmp_path);
        h->tmp_path = NULL;
    }
    gp__commit_unlock(&locks);
    /* The copies come after the renames and the folders' locks (a FIFO's reader may be slow),
     * but before the signals are let in: a reader that takes nothing for a second while one
     * waits ends the copy (gp__stream_fill), so the command still stops. */
    for (size_t i = 0; st == GP_OK && i < ctx->held_count; i++) {
        gp__held *h = &ctx->held[i];
        if (!h->stream && h->final_path)
            continue;
        st = gp__stream_fill(ctx, h->tmp_path, h->final_path, h->fd);
        h->fd = -1;
        gp__free(ctx, h->tmp_path);
        h->tmp_path = NULL;
    }
    release_held(ctx);
    gp__signals_deliver(signals_held, &saved);
    return st;
}

void
gp_ctx_discard_outputs(gp_ctx *ctx)
{
    if (ctx)
        release_held(ctx);
}
