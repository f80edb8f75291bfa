/* SPDX-License-Identifier: MIT */
/*
 * Inputs: opening a file without hanging on a FIFO, reading a stream no further than its
 * format allows, remembering what was read so that no output replaces it; and the temporary
 * files every output and some decoders make, reported to the host.
 */
#include "internal.h"
#include "checked.h"
#include "core/input.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* The first read of a stream: enough for any header we sniff, small enough to cost nothing. */
#define FIRST_READ (64u << 10)
/* The most a stream's header may take before its format's bound is known. */
#define MAX_HEADER (16u << 20)

/* A FIFO opened without blocking reads as empty until a writer comes: wait for one to have
 * something to say (or to close), up to the context's limit. */
static gp_status
wait_for_writer(gp_ctx *ctx, const char *path, int fd)
{
    const int limit = ctx->config.fifo_wait_ms;
    const double end = 1e3 * gp_clock_seconds() + limit;
    for (;;) {
        struct pollfd p = {fd, POLLIN, 0};
        double left = end - 1e3 * gp_clock_seconds();
        if (left <= 0)
            return gp__fail(ctx, GP_ERR_IO, path,
                            "a FIFO with nothing to read after %d ms (no writer?)", limit);
        int r = poll(&p, 1, left < 50 ? (int)left + 1 : 50);
        if (r < 0 && errno != EINTR)
            return gp__fail(ctx, GP_ERR_IO, path, "cannot wait for the FIFO: %s", strerror(errno));
        /* POLLHUP alone is a FIFO whose writer has not come yet, or has gone: keep waiting. */
        if (r > 0 && (p.revents & POLLIN))
            return GP_OK;
        if (r > 0 && !(p.revents & POLLHUP))
            return GP_OK;
        if (r > 0)
            nanosleep(&(struct timespec){0, 20000000}, NULL);
    }
}

static gp_status
remember_input(gp_ctx *ctx, const char *path, const struct stat *sb)
{
    for (size_t i = 0; i < ctx->input_count; i++)
        if (ctx->inputs[i].dev == (uint64_t)sb->st_dev &&
            ctx->inputs[i].ino == (uint64_t)sb->st_ino)
            return GP_OK;
    if (ctx->input_count == ctx->input_cap) {
        size_t cap = ctx->input_cap ? 2 * ctx->input_cap : 8;
        gp__input_id *grown = gp__alloc_array(ctx, cap, sizeof *grown);
        if (!grown)
            return ctx->last_status;
        if (ctx->input_count)
            memcpy(grown, ctx->inputs, ctx->input_count * sizeof *grown);
        gp__free(ctx, ctx->inputs);
        ctx->inputs = grown;
        ctx->input_cap = cap;
    }
    char *copy = gp__strdup(ctx, path);
    if (!copy)
        return ctx->last_status;
    ctx->inputs[ctx->input_count++] =
        (gp__input_id){(uint64_t)sb->st_dev, (uint64_t)sb->st_ino, copy};
    return GP_OK;
}

gp_status
gp__input_open(gp_ctx *ctx, const char *path, bool need_seek, int *fd, bool *regular,
               uint64_t *size)
{
    *fd = -1;
    *regular = false;
    *size = 0;
    if (!path[0])
        return gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "an input file name is empty");
    bool from_stdin = strcmp(path, "-") == 0;
    /* O_NONBLOCK: opening a FIFO with no writer would otherwise wait for ever. */
    int f = from_stdin ? dup(STDIN_FILENO) : open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (f < 0)
        return gp__fail(ctx, GP_ERR_IO, path, "cannot open: %s", strerror(errno));
    struct stat sb;
    if (fstat(f, &sb) != 0) {
        int e = errno;
        close(f);
        return gp__fail(ctx, GP_ERR_IO, path, "cannot stat: %s", strerror(e));
    }
    gp_status st = GP_OK;
    if (S_ISDIR(sb.st_mode))
        st = gp__fail(ctx, GP_ERR_IO, path, "is a directory");
    else if (S_ISSOCK(sb.st_mode))
        st = gp__fail(ctx, GP_ERR_IO, path, "is a socket");
    else if (need_seek && !S_ISREG(sb.st_mode))
        st = gp__fail(ctx, GP_ERR_UNSUPPORTED, path,
                      "is %s, not a regular file: this format is read by seeking",
                      S_ISFIFO(sb.st_mode)  ? (from_stdin ? "a pipe" : "a FIFO")
                      : S_ISCHR(sb.st_mode) ? "a character device"
                      : S_ISBLK(sb.st_mode) ? "a block device"
                                            : "another kind of file");
    else if (S_ISFIFO(sb.st_mode) && !from_stdin)
        st = wait_for_writer(ctx, path, f);
    if (st == GP_OK && !from_stdin) {
        int flags = fcntl(f, F_GETFL);
        if (flags < 0 || fcntl(f, F_SETFL, flags & ~O_NONBLOCK) != 0)
            st = gp__fail(ctx, GP_ERR_IO, path, "cannot read: %s", strerror(errno));
    }
    if (st == GP_OK && S_ISREG(sb.st_mode) && ctx->config.keep_inputs)
        st = remember_input(ctx, path, &sb);
    if (st != GP_OK) {
        close(f);
        return st;
    }
    *fd = f;
    *regular = S_ISREG(sb.st_mode);
    *size = sb.st_size > 0 ? (uint64_t)sb.st_size : 0;
    return GP_OK;
}

/* Reads into buf[len..want) until it is full or the stream ends; false on a read error. */
static bool
fill(int fd, uint8_t *buf, size_t *len, size_t want, bool *eof)
{
    while (*len < want) {
        ssize_t got = read(fd, buf + *len, want - *len);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0)
            return false;
        if (got == 0) {
            *eof = true;
            return true;
        }
        *len += (size_t)got;
    }
    return true;
}

/* Grows buf to hold `want` bytes and a NUL. */
static gp_status
reserve(gp_ctx *ctx, uint8_t **buf, size_t len, size_t *cap, size_t want)
{
    if (want + 1 <= *cap)
        return GP_OK;
    size_t ncap = *cap ? *cap : FIRST_READ;
    while (ncap < want + 1)
        if (!gp__size_mul(ncap, 2, &ncap))
            return gp__fail(ctx, GP_ERR_LIMIT, NULL, "an input of %zu bytes is too large", want);
    uint8_t *grown = gp__alloc(ctx, ncap);
    if (!grown)
        return ctx->last_status;
    if (len)
        memcpy(grown, *buf, len);
    gp__free(ctx, *buf);
    *buf = grown;
    *cap = ncap;
    return GP_OK;
}

gp_status
gp__input_read(gp_ctx *ctx, const char *path, gp__bound_fn bound, uint64_t stream_cap,
               uint8_t **data, size_t *size)
{
    *data = NULL;
    *size = 0;
    int fd;
    bool regular;
    uint64_t file_size;
    gp_status st = gp__input_open(ctx, path, false, &fd, &regular, &file_size);
    if (st != GP_OK)
        return st;
    st = gp__input_read_fd(ctx, path, fd, regular, file_size, bound, stream_cap, data, size);
    close(fd);
    return st;
}

gp_status
gp__input_read_fd(gp_ctx *ctx, const char *path, int fd, bool regular, uint64_t file_size,
                  gp__bound_fn bound, uint64_t stream_cap, uint8_t **data, size_t *size)
{
    *data = NULL;
    *size = 0;
    bool eof = false;
    gp_status st = GP_OK;
    char saved[GP_MESSAGE_MAX / 2];
    gp__subject_push(ctx, path, saved);
    const uint64_t max = ctx->config.max_file_bytes;
    /* A regular file says how large it is; a stream says it only through its header. */
    uint64_t limit = regular ? max : (bound ? MAX_HEADER : (stream_cap ? stream_cap : max));
    if (limit > max)
        limit = max;
    if (regular && file_size > max)
        st = gp__fail(ctx, GP_ERR_LIMIT, path, "file of %llu bytes exceeds the limit of %llu",
                      (unsigned long long)file_size, (unsigned long long)max);
    uint8_t *buf = NULL;
    size_t len = 0, cap = 0;
    /* known: the limit is final; strict: reaching past it is an error (a file or text is too
     * large), not the end of an image whose header says where it ends. */
    bool known = regular || !bound, strict = known, grow = false;
    size_t step =
        regular && file_size > 0 && file_size < SIZE_MAX - 1 ? (size_t)file_size + 1 : FIRST_READ;
    while (st == GP_OK && !eof) {
        uint64_t ceiling = limit + (strict ? 1 : 0);
        size_t want = (uint64_t)len + step > ceiling ? (size_t)ceiling : len + step;
        if (want <= len) {
            if (strict)
                st = gp__fail(ctx, GP_ERR_LIMIT, path, "input exceeds the limit of %llu bytes",
                              (unsigned long long)limit);
            break;
        }
        st = reserve(ctx, &buf, len, &cap, want);
        if (st == GP_OK && !fill(fd, buf, &len, want, &eof))
            st = gp__fail(ctx, GP_ERR_IO, path, "cannot read: %s", strerror(errno));
        if (st != GP_OK || known) {
            if (grow)
                step = len; /* doubling: never far ahead of the bytes that came */
            continue;
        }
        uint64_t total = 0;
        int64_t dims[2] = {0, 0};
        gp__bound b = bound(buf, len, eof, &total, dims);
        if (b == GP__BOUND_NONE)
            break;
        if (b == GP__BOUND_MORE) {
            step = len; /* the header goes on: read as much again */
            continue;
        }
        /* The context's image limits, before any pixel is read, as a regular file's header
         * meets them in its decoder. */
        if (dims[0] > 0 && dims[1] > 0 &&
            (st = gp__ctx_check_image(ctx, path, dims[0], dims[1])) != GP_OK)
            break;
        if (total > max) {
            st = gp__fail(ctx, GP_ERR_LIMIT, path,
                          "its header describes %llu bytes, over the limit of %llu",
                          (unsigned long long)total, (unsigned long long)max);
            break;
        }
        known = true;
        limit = total;
        step = total > len ? (size_t)(total - len) : 0;
        if (step == 0)
            break;
        /* A header alone must not allocate the image it declares (PF 30000 30000 took 10 GiB
         * before a pixel came): the buffer grows as the bytes really arrive, at most doubling,
         * so a stream that ends early costs what it sent. */
        grow = true;
        if (step > len)
            step = len;
    }
    gp__subject_restore(ctx, saved);
    if (st == GP_OK && len == 0)
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "file is empty");
    if (st != GP_OK) {
        gp__free(ctx, buf);
        return st;
    }
    buf[len] = '\0';
    *data = buf;
    *size = len;
    return GP_OK;
}

gp_status
gp__file_read_all(gp_ctx *ctx, const char *path, uint8_t **data, size_t *size)
{
    return gp__input_read(ctx, path, NULL, GP_STREAM_TEXT_MAX, data, size);
}

const char *
gp__input_replaced_by(const gp_ctx *ctx, const char *path)
{
    struct stat sb;
    if (stat(path, &sb) != 0)
        return NULL;
    for (size_t i = 0; i < ctx->input_count; i++)
        if (ctx->inputs[i].dev == (uint64_t)sb.st_dev && ctx->inputs[i].ino == (uint64_t)sb.st_ino)
            return ctx->inputs[i].path;
    return NULL;
}

/* A host that removes the temporaries when SIGINT, SIGTERM or SIGHUP ends it (the glossprint
 * command does) must never see a file exist unreported, or reported once its name is gone: a
 * handler there would leave it behind or remove a name no longer its own. So those signals wait,
 * on this thread, from each change of a temporary until the host is told of it. Nothing is
 * blocked for a context without a temp callback. */
bool
gp__signals_hold(const gp_ctx *ctx, sigset_t *saved)
{
    if (!ctx->config.temp)
        return false;
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    return pthread_sigmask(SIG_BLOCK, &set, saved) == 0;
}

/* Ends gp__signals_hold: a signal that came meanwhile is delivered now. errno is kept. */
void
gp__signals_deliver(bool deferred, const sigset_t *saved)
{
    int e = errno;
    if (deferred)
        (void)pthread_sigmask(SIG_SETMASK, saved, NULL);
    errno = e;
}

int
gp__temp_create(gp_ctx *ctx, char *templ)
{
    sigset_t saved;
    bool deferred = gp__signals_hold(ctx, &saved);
    int fd = mkstemp(templ);
    int e = errno;
    if (fd >= 0)
        (void)fcntl(fd, F_SETFD, FD_CLOEXEC);
    if (fd >= 0 && ctx->config.temp)
        ctx->config.temp(ctx->config.temp_user, templ, 1);
    errno = e;
    gp__signals_deliver(deferred, &saved);
    return fd;
}

void
gp__temp_remove(gp_ctx *ctx, const char *path, bool unlink_it)
{
    sigset_t saved;
    bool deferred = gp__signals_hold(ctx, &saved);
    if (unlink_it)
        unlink(path);
    if (ctx->config.temp)
        ctx->config.temp(ctx->config.temp_user, path, 0);
    gp__signals_deliver(deferred, &saved);
}

int
gp__temp_rename(gp_ctx *ctx, const char *tmp_path, const char *final_path)
{
    sigset_t saved;
    bool deferred = gp__signals_hold(ctx, &saved);
    int rc = rename(tmp_path, final_path);
    int e = errno;
    if (rc == 0 && ctx->config.temp)
        ctx->config.temp(ctx->config.temp_user, tmp_path, 0);
    errno = e;
    gp__signals_deliver(deferred, &saved);
    return rc;
}

const char *
gp__temp_dir(void)
{
    const char *dir = getenv("TMPDIR");
    return dir && dir[0] ? dir : "/tmp";
}

void
gp__subject_push(gp_ctx *ctx, const char *path, char *saved)
{
    memcpy(saved, ctx->subject, sizeof ctx->subject);
    if (path)
        snprintf(ctx->subject, sizeof ctx->subject, "%s", path);
}

void
gp__subject_restore(gp_ctx *ctx, const char *saved)
{
    memcpy(ctx->subject, saved, sizeof ctx->subject);
}

gp_status
gp_file_read(gp_ctx *ctx, const char *path, uint64_t max_stream_bytes, char **data, size_t *size)
{
    if (data)
        *data = NULL;
    if (size)
        *size = 0;
    if (!ctx || !path || !data || !size)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_file_read: bad arguments")
                   : GP_ERR_INVALID_ARG;
    uint8_t *bytes;
    gp_status st = gp__input_read(
        ctx, path, NULL, max_stream_bytes ? max_stream_bytes : GP_STREAM_TEXT_MAX, &bytes, size);
    if (st == GP_OK)
        *data = (char *)bytes;
    return st;
}

void
gp_file_free(gp_ctx *ctx, char *data)
{
    if (ctx)
        gp__free(ctx, data);
}
