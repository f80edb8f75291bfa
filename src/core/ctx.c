/* SPDX-License-Identifier: MIT */
/* The context: configuration, allocator, messages and progress. The only state there is. */
#include "internal.h"
#include "checked.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define DEFAULT_MAX_PIXELS (UINT64_C(1) << 31)
#define DEFAULT_MAX_SIDE (INT32_C(1) << 24)
#define DEFAULT_MAX_ALLOC (UINT64_C(1) << 36)
#define DEFAULT_MAX_FILE (UINT64_C(1) << 34)
#define DEFAULT_FIFO_WAIT_MS 10000

#define HUGE_PAGE ((size_t)2 << 20)
#define LARGE_ALLOC ((size_t)2 << 20)

static void *
default_alloc(void *user, size_t size)
{
    (void)user;
    /* The tables of a print (the gamut's appearance, the colour table's) are written once
     * through: in 2 MiB pages (where the kernel gives them on request) one fault maps what 512
     * faults of 4 KiB pages would, a tenth of the print's time in a virtual machine. */
    if (size >= LARGE_ALLOC) {
        void *p = NULL;
        if (posix_memalign(&p, HUGE_PAGE, size) != 0)
            return NULL;
#ifdef MADV_HUGEPAGE
        (void)madvise(p, size, MADV_HUGEPAGE);
#endif
        return p;
    }
    return malloc(size);
}

static void
default_free(void *user, void *ptr)
{
    (void)user;
    free(ptr);
}

/* Copies `path` into out (out_size bytes), cut in the middle to fit `room` characters, so that
 * a very long name still leaves the reason of the message in place. */
static void
fit_path(const char *path, size_t room, char *out, size_t out_size)
{
    size_t len = strlen(path);
    if (room >= out_size)
        room = out_size - 1;
    if (len <= room || room < 16) {
        snprintf(out, out_size, "%.*s", (int)(room < len ? room : len), path);
        return;
    }
    size_t head = (room - 3) / 2, tail = room - 3 - head;
    snprintf(out, out_size, "%.*s...%s", (int)head, path, path + len - tail);
}

static void
send_message(gp_ctx *ctx, gp_log_level level, gp_status status, const char *path, const char *fmt,
             va_list ap)
{
    char text[GP_MESSAGE_MAX / 2];
    char shown[GP_MESSAGE_MAX];
    char line[2 * GP_MESSAGE_MAX];
    vsnprintf(text, sizeof text, fmt, ap);
    /* A message with no file of its own (out of memory, a limit) names what the call is about. */
    if (!path || !path[0])
        path = ctx->subject;
    if (path && path[0]) {
        fit_path(path, GP_MESSAGE_MAX - 3 - strlen(text), shown, sizeof shown);
        snprintf(line, sizeof line, "%s: %s", shown, text);
    } else {
        snprintf(line, sizeof line, "%s", text);
    }
    /* One line, always: a reason quoted from a file must not break the message in two. */
    for (char *c = line; *c; c++)
        if (*c == '\n' || *c == '\r')
            *c = ' ';
    if (level == GP_LOG_ERROR) {
        ctx->last_status = status;
        size_t len = strlen(line);
        if (len >= sizeof ctx->last_error)
            len = sizeof ctx->last_error - 1;
        memcpy(ctx->last_error, line, len);
        ctx->last_error[len] = '\0';
    }
    if (ctx->config.message)
        ctx->config.message(ctx->config.message_user, level, status, line);
}

gp_status
gp__message(gp_ctx *ctx, gp_log_level level, gp_status status, const char *path, const char *fmt,
            ...)
{
    va_list ap;
    va_start(ap, fmt);
    send_message(ctx, level, status, path, fmt, ap);
    va_end(ap);
    return status;
}

gp_status
gp__progress(gp_ctx *ctx, const char *stage, uint64_t done, uint64_t total)
{
    if (!ctx->config.progress)
        return GP_OK;
    if (ctx->config.progress(ctx->config.progress_user, stage, done, total) != 0)
        return gp__fail(ctx, GP_ERR_CANCELLED, NULL, "%s: cancelled", stage);
    return GP_OK;
}

void *
gp__alloc(gp_ctx *ctx, size_t n)
{
    if (n == 0) {
        gp__fail(ctx, GP_ERR_INVALID_ARG, NULL, "internal: allocation of 0 bytes");
        return NULL;
    }
    if ((uint64_t)n > ctx->config.max_alloc_bytes) {
        gp__fail(ctx, GP_ERR_LIMIT, NULL, "allocation of %zu bytes exceeds the limit of %llu", n,
                 (unsigned long long)ctx->config.max_alloc_bytes);
        return NULL;
    }
    void *p = ctx->config.alloc(ctx->config.alloc_user, n);
    if (!p)
        gp__fail(ctx, GP_ERR_NOMEM, NULL, "out of memory allocating %zu bytes", n);
    return p;
}

void *
gp__alloc_array(gp_ctx *ctx, size_t count, size_t size)
{
    size_t n;
    if (!gp__size_mul(count, size, &n)) {
        gp__fail(ctx, GP_ERR_LIMIT, NULL, "allocation of %zu x %zu bytes overflows", count, size);
        return NULL;
    }
    return gp__alloc(ctx, n);
}

void *
gp__calloc_array(gp_ctx *ctx, size_t count, size_t size)
{
    void *p = gp__alloc_array(ctx, count, size);
    if (p)
        memset(p, 0, count * size);
    return p;
}

void
gp__free(gp_ctx *ctx, void *ptr)
{
    if (ptr)
        ctx->config.free(ctx->config.alloc_user, ptr);
}

void
gp__free_each(gp_ctx *ctx, void *const *ptrs, size_t n)
{
    for (size_t i = 0; i < n; i++)
        gp__free(ctx, ptrs[i]);
}

char *
gp__strdup(gp_ctx *ctx, const char *s)
{
    size_t n = strlen(s) + 1;
    char *copy = gp__alloc(ctx, n);
    if (copy)
        memcpy(copy, s, n);
    return copy;
}

int
gp__threads(const gp_ctx *ctx)
{
    if (ctx->config.threads > 0)
        return ctx->config.threads;
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

double
gp_clock_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

bool
gp__options_prefix(void *dst, const void *src, size_t full)
{
    size_t given;
    memcpy(&given, src, sizeof given);
    if (given <= sizeof given || given > full)
        return false;
    memcpy(dst, src, given);
    memcpy(dst, &full, sizeof full);
    return true;
}

bool
gp__output_size_ok(size_t given, size_t full)
{
    return given > sizeof given && given <= full;
}

void
gp__output_copy(void *dst, const void *src)
{
    size_t given;
    memcpy(&given, dst, sizeof given);
    memcpy(dst, src, given);
    memcpy(dst, &given, sizeof given);
}

gp_status
gp__ctx_check_image(gp_ctx *ctx, const char *path, int64_t width, int64_t height)
{
    const gp_ctx_config *c = &ctx->config;
    if (width <= 0 || height <= 0)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "invalid image size %lldx%lld",
                        (long long)width, (long long)height);
    if (width > c->max_width)
        return gp__fail(ctx, GP_ERR_LIMIT, path, "width %lld exceeds the limit of %d",
                        (long long)width, (int)c->max_width);
    if (height > c->max_height)
        return gp__fail(ctx, GP_ERR_LIMIT, path, "height %lld exceeds the limit of %d",
                        (long long)height, (int)c->max_height);
    /* Both sides are below 2^31, so the product fits in 64 bits. */
    uint64_t pixels = (uint64_t)width * (uint64_t)height;
    if (pixels > c->max_pixels)
        return gp__fail(ctx, GP_ERR_LIMIT, path,
                        "%lldx%lld is %llu pixels, more than the limit of %llu", (long long)width,
                        (long long)height, (unsigned long long)pixels,
                        (unsigned long long)c->max_pixels);
    size_t bytes;
    if (!gp__size_mul3((size_t)width, (size_t)height, 3 * sizeof(float), &bytes))
        return gp__fail(ctx, GP_ERR_LIMIT, path, "%lldx%lld pixels overflow memory sizes",
                        (long long)width, (long long)height);
    return GP_OK;
}

gp_status
gp_ctx_create(const gp_ctx_config *config, gp_ctx **out)
{
    if (!out)
        return GP_ERR_INVALID_ARG;
    *out = NULL;
    gp_ctx_config c = GP_CTX_CONFIG_INIT;
    if (config) {
        /* Read only the fields the caller's struct has (its size says how many). */
        if (config->size < offsetof(gp_ctx_config, threads) + sizeof(int32_t) ||
            config->size > sizeof(gp_ctx_config))
            return GP_ERR_INVALID_ARG;
        memcpy(&c, config, config->size);
        c.size = sizeof c;
    }
    if ((c.alloc == NULL) != (c.free == NULL) || c.threads < 0 || c.max_width < 0 ||
        c.max_height < 0 || c.fifo_wait_ms < 0 ||
        (c.adaptation != GP_ADAPT_NONE && c.adaptation != GP_ADAPT_BRADFORD))
        return GP_ERR_INVALID_ARG;
    if (!c.alloc) {
        c.alloc = default_alloc;
        c.free = default_free;
    }
/* a limit left 0 takes its default */
#define LIMIT_OR_DEFAULT(field, value) c.field = c.field ? c.field : (value)
    LIMIT_OR_DEFAULT(max_pixels, DEFAULT_MAX_PIXELS);
    LIMIT_OR_DEFAULT(max_width, DEFAULT_MAX_SIDE);
    LIMIT_OR_DEFAULT(max_height, DEFAULT_MAX_SIDE);
    LIMIT_OR_DEFAULT(max_alloc_bytes, DEFAULT_MAX_ALLOC);
    LIMIT_OR_DEFAULT(max_file_bytes, DEFAULT_MAX_FILE);
    LIMIT_OR_DEFAULT(fifo_wait_ms, DEFAULT_FIFO_WAIT_MS);
#undef LIMIT_OR_DEFAULT
    gp_ctx *ctx = c.alloc(c.alloc_user, sizeof *ctx);
    if (!ctx)
        return GP_ERR_NOMEM;
    memset(ctx, 0, sizeof *ctx);
    ctx->config = c;
    *out = ctx;
    return GP_OK;
}

void
gp_ctx_set_subject(gp_ctx *ctx, const char *name)
{
    if (ctx)
        snprintf(ctx->subject, sizeof ctx->subject, "%s", name ? name : "");
}

const char *
gp_ctx_last_error(const gp_ctx *ctx)
{
    return ctx ? ctx->last_error : "";
}

gp_status
gp_ctx_last_status(const gp_ctx *ctx)
{
    return ctx ? ctx->last_status : GP_ERR_INVALID_ARG;
}

void
gp_ctx_clear_error(gp_ctx *ctx)
{
    if (ctx) {
        ctx->last_status = GP_OK;
        ctx->last_error[0] = '\0';
    }
}
