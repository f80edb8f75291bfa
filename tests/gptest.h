/* SPDX-License-Identifier: MIT */
/*
 * A small test harness: each GP_TEST(name) is a case, run by name (`test_x name`) so that each
 * is its own ctest. Checks record a failure and go on; GPT_REQUIRE stops the case.
 */
#ifndef GPTEST_H
#define GPTEST_H

#include "glossprint.h"
#include "image/image.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>

typedef struct gpt_case {
    const char *name;
    void (*fn)(void);
} gpt_case;

#define GP_TEST(name) static void gpt_##name(void)
#define GPT_CASE(name)                                                                             \
    {                                                                                              \
#name, gpt_##name                                                                          \
    }
#define GP_TEST_MAIN(...)                                                                          \
    int main(int argc, char **argv)                                                                \
    {                                                                                              \
        static const gpt_case cases[] = {__VA_ARGS__};                                             \
        return gpt_main(cases, sizeof cases / sizeof cases[0], argc, argv);                        \
    }

int gpt_main(const gpt_case *cases, size_t count, int argc, char **argv);

void gpt_fail_at(const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Ends the current case as skipped (exit 77); under CI=true it fails instead. */
_Noreturn void gpt_skip(const char *why);
/* Ends the current case as failed. */
_Noreturn void gpt_abort(void);

#define GPT_CHECK(cond)                                                                            \
    do {                                                                                           \
        if (!(cond))                                                                               \
            gpt_fail_at(__FILE__, __LINE__, "check failed: %s", #cond);                            \
    } while (0)
/* As GPT_CHECK, with a printf-style explanation. */
#define GPT_CHECK_MSG(cond, ...)                                                                   \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            gpt_fail_at(__FILE__, __LINE__, "check failed: %s", #cond);                            \
            gpt_fail_at(__FILE__, __LINE__, __VA_ARGS__);                                          \
        }                                                                                          \
    } while (0)
#define GPT_REQUIRE(cond)                                                                          \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            gpt_fail_at(__FILE__, __LINE__, "requirement failed: %s", #cond);                      \
            gpt_abort();                                                                           \
        }                                                                                          \
    } while (0)
#define GPT_NEAR(a, b, tol)                                                                        \
    do {                                                                                           \
        double gpt_a_ = (double)(a), gpt_b_ = (double)(b);                                         \
        if (!(fabs(gpt_a_ - gpt_b_) <= (double)(tol)))                                             \
            gpt_fail_at(__FILE__, __LINE__, "%s = %.9g and %s = %.9g differ by more than %g", #a,  \
                        gpt_a_, #b, gpt_b_, (double)(tol));                                        \
    } while (0)
#define GPT_OK(expr)                                                                               \
    do {                                                                                           \
        gp_status gpt_st_ = (expr);                                                                \
        if (gpt_st_ != GP_OK) {                                                                    \
            gpt_fail_at(__FILE__, __LINE__, "%s returned %s: %s", #expr, gp_status_name(gpt_st_),  \
                        gpt_last_message());                                                       \
            gpt_abort();                                                                           \
        }                                                                                          \
    } while (0)

/* A context whose message callback records the last error and warning (see below) and whose
 * allocator counts live blocks; gpt_ctx_destroy fails the case on a leak. */
gp_ctx *gpt_ctx(void);
/* As gpt_ctx, with the other fields (limits, adaptation, ...) of `base`. */
gp_ctx *gpt_ctx_from(const gp_ctx_config *base);
void gpt_ctx_destroy(gp_ctx *ctx);
/* Makes the Nth allocation from now on (1-based) of a gpt_ctx fail; 0 disables. */
void gpt_fail_allocation(long n);
/* The number of allocations made through gpt_ctx contexts so far. */
long gpt_allocation_count(void);
/* The last error and warning messages seen by gpt_ctx contexts, "" if none. */
const char *gpt_last_message(void);
const char *gpt_last_warning(void);

/* The path of a file in the shared data folder; skips the case (fails under CI=true) if the
 * folder is missing. Borrowed: valid until the next call. */
const char *gpt_data(const char *relative);
/* The real photograph hdri/NAME.exr of the shared data, resampled to width x height (skips as
 * gpt_data does when the data is missing). Owned: gp_image_destroy. */
gp_image *gpt_real_image(gp_ctx *ctx, const char *name, int width, int height);
/* The realized appearance (frames * 3 values) of an 8-bit ink: gp_gamut_blend's weights on the
 * table's rows, summed here in double, independently of the optimizer's own model. */
void gpt_realize(const gp_gamut *g, const gp_appearance *app, const uint8_t q[4], double *out);
/* A fresh, empty temporary directory for this case, removed at exit. */
const char *gpt_tmpdir(void);
/* A path in gpt_tmpdir(). Borrowed: valid until the next call (rotates among 8 buffers). */
const char *gpt_tmp(const char *name);

/* Runs the glossprint command with `args` (a shell-quoted string) and returns its exit code;
 * its standard output and error are kept in the buffers returned below. */
int gpt_cli(const char *args);
/* gpt_cli on the arguments printf formats from `fmt` (at most 16 KiB; longer aborts). */
int gpt_clif(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* As gpt_cli, killed after `seconds` (0: no limit); a killed run returns -1. */
int gpt_cli_timed(int seconds, const char *args);
const char *gpt_cli_stdout(void);
const char *gpt_cli_stderr(void);

/* A file being built in memory by a test (keep them static: they are large). */
typedef struct gpt_buf {
    uint8_t data[1 << 19];
    size_t len;
} gpt_buf;
/* Appends n bytes; fails the case if the buffer would overflow. */
void gpt_put(gpt_buf *b, const void *p, size_t n);
/* Appends a string without its terminator. */
void gpt_put_str(gpt_buf *b, const char *s);

/* Writes `size` bytes to `path`; fails the case on error. */
void gpt_write_file(const char *path, const void *data, size_t size);
/* True if the file exists. */
bool gpt_file_exists(const char *path);
/* True if the two files hold the same bytes (else says how they differ); fails the case if
 * one cannot be read. */
bool gpt_same_file(const char *a, const char *b);
/* The number of entries in a directory, excluding . and .. */
int gpt_dir_count(const char *dir);
/* The number of entries of a directory whose name contains `part`. */
int gpt_dir_count_matching(const char *dir, const char *part);
/* A tmpfs of `kib` KiB mounted in the case's folder (unmounted at exit), or NULL (with a note)
 * where mounting is not allowed: the caller then limits file sizes with RLIMIT_FSIZE. */
const char *gpt_small_disk(int kib);

#endif /* GPTEST_H */
