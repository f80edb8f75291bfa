/* SPDX-License-Identifier: MIT */
/* Atomic output: write beside the target under a temporary name, rename on success. */
#include "internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static bool
is_stdout(const char *path)
{
    return strcmp(path, "-") == 0;
}

/* The process's umask, read without changing it: umask(2) can only be read by setting it,
 * which would race with other threads of a host program. Linux reports it in /proc. */
static mode_t
current_umask(void)
{
    FILE *fp = fopen("/proc/self/status", "r");
    unsigned int mask = 022;
    char line[256];
    while (fp && fgets(line, sizeof line, fp))
        if (sscanf(line, "Umask: %o", &mask) == 1)
            break;
    if (fp)
        fclose(fp);
    return (mode_t)mask;
}

/* mkstemp makes the file 0600; give it the mode a plainly created file would have, or the mode
 * of the file it replaces. */
static void
set_final_mode(int fd, const char *final_path)
{
    struct stat sb;
    mode_t mode = (mode_t)(0666 & ~current_umask());
    if (final_path && stat(final_path, &sb) == 0)
        mode = sb.st_mode & 07777;
    (void)fchmod(fd, mode);
}

gp_status
gp__atomic_begin(gp_ctx *ctx, const char *path, gp__atomic *out)
{
    memset(out, 0, sizeof *out);
    const char *name = is_stdout(path) ? "/tmp/glossprint-stdout" : path;
    size_t len = strlen(name), n;
    if (!gp__size_add(len, sizeof ".tmp-XXXXXX", &n))
        return gp__fail(ctx, GP_ERR_LIMIT, path, "path too long");
    out->tmp_path = gp__alloc(ctx, n);
    if (!out->tmp_path)
        return ctx->last_status;
    snprintf(out->tmp_path, n, "%s.tmp-XXXXXX", name);
    if (!is_stdout(path)) {
        out->final_path = gp__strdup(ctx, path);
        if (!out->final_path) {
            gp__atomic_abort(ctx, out);
            return ctx->last_status;
        }
    }
    int fd = mkstemp(out->tmp_path);
    if (fd < 0) {
        int e = errno;
        gp__free(ctx, out->tmp_path);
        gp__free(ctx, out->final_path);
        memset(out, 0, sizeof *out);
        return gp__fail(ctx, GP_ERR_IO, path, "cannot create a temporary file beside it: %s",
                        strerror(e));
    }
    set_final_mode(fd, out->final_path);
    out->fp = fdopen(fd, "wb");
    if (!out->fp) {
        int e = errno;
        close(fd);
        gp__atomic_abort(ctx, out);
        return gp__fail(ctx, GP_ERR_IO, path, "cannot open temporary file: %s", strerror(e));
    }
    return GP_OK;
}

static gp_status
copy_to_stdout(gp_ctx *ctx, const char *tmp_path)
{
    FILE *in = fopen(tmp_path, "rb");
    if (!in)
        return gp__fail(ctx, GP_ERR_IO, "-", "cannot reopen temporary file: %s", strerror(errno));
    char buf[65536];
    size_t got;
    gp_status st = GP_OK;
    while ((got = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, got, stdout) != got) {
            st = gp__fail(ctx, GP_ERR_IO, "-", "cannot write to standard output: %s",
                          strerror(errno));
            break;
        }
    if (st == GP_OK && ferror(in))
        st = gp__fail(ctx, GP_ERR_IO, "-", "cannot read temporary file");
    fclose(in);
    if (st == GP_OK && fflush(stdout) != 0)
        st = gp__fail(ctx, GP_ERR_IO, "-", "cannot write to standard output: %s", strerror(errno));
    return st;
}

gp_status
gp__atomic_commit(gp_ctx *ctx, gp__atomic *a)
{
    const char *shown = a->final_path ? a->final_path : "-";
    gp_status st = GP_OK;
    if (a->fp) {
        bool bad = ferror(a->fp) != 0;
        if (fclose(a->fp) != 0 || bad)
            st = gp__fail(ctx, GP_ERR_IO, shown, "cannot write: %s",
                          errno ? strerror(errno) : "write error");
        a->fp = NULL;
    }
    if (st == GP_OK) {
        if (a->final_path) {
            if (rename(a->tmp_path, a->final_path) != 0)
                st = gp__fail(ctx, GP_ERR_IO, shown, "cannot rename into place: %s",
                              strerror(errno));
        } else {
            st = copy_to_stdout(ctx, a->tmp_path);
        }
    }
    if (st != GP_OK || !a->final_path)
        remove(a->tmp_path);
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
        remove(a->tmp_path);
    gp__free(ctx, a->tmp_path);
    gp__free(ctx, a->final_path);
    memset(a, 0, sizeof *a);
}
