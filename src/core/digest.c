/* SPDX-License-Identifier: MIT */
/*
 * Digests of files (gp_file_sha256): the SHA-256 of an ink map, which its report records so
 * that render, report, eval and separate can tell a map and a report of two runs apart.
 * libmd (the BSD systems' message digests, BSD and ISC licensed) computes it.
 */
#include "internal.h"
#include "core/atomic.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sha2.h>

gp_status
gp_file_sha256(gp_ctx *ctx, const char *path, char hex[GP_SHA256_HEX_SIZE])
{
    if (!ctx)
        return GP_ERR_INVALID_ARG;
    if (!path || !path[0] || !hex)
        return gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_file_sha256: bad arguments");
    hex[0] = '\0';
    const char *held = gp__held_temp(ctx, path);
    const char *read_path = held ? held : path;
    int fd = open(read_path, O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
    if (fd < 0)
        return gp__fail(ctx, GP_ERR_IO, path, "cannot open to take its digest: %s",
                        strerror(errno));
    struct stat sb;
    if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        close(fd);
        return gp__fail(ctx, GP_ERR_IO, path, "not a regular file: no digest taken");
    }
    SHA2_CTX sha;
    SHA256Init(&sha);
    uint8_t buf[65536];
    gp_status st = GP_OK;
    for (;;) {
        ssize_t got = read(fd, buf, sizeof buf);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0)
            st = gp__fail(ctx, GP_ERR_IO, path, "cannot read to take its digest: %s",
                          strerror(errno));
        if (got <= 0)
            break;
        SHA256Update(&sha, buf, (size_t)got);
    }
    close(fd);
    if (st != GP_OK)
        return st;
    uint8_t digest[SHA256_DIGEST_LENGTH];
    SHA256Final(digest, &sha);
    static const char digits[] = "0123456789abcdef";
    for (size_t i = 0; i < sizeof digest; i++) {
        hex[2 * i] = digits[digest[i] >> 4];
        hex[2 * i + 1] = digits[digest[i] & 15];
    }
    hex[2 * sizeof digest] = '\0';
    return GP_OK;
}
