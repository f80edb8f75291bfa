/* SPDX-License-Identifier: MIT */
/*
 * What every file of the library shares, and only that: the context, its messages, its
 * allocation and its option structs (ctx.c), with the checked sizes (checked.h). Each module's
 * own interface is in the header beside its .c file. Never installed; names with a gp__ prefix
 * are private to the library but used across its files.
 */
#ifndef GP_INTERNAL_H
#define GP_INTERNAL_H

#include "checked.h"
#include "glossprint.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

#if defined(__GNUC__) || defined(__clang__)
#define GP_PRINTF(fmt_index, first_arg) __attribute__((format(printf, fmt_index, first_arg)))
#else
#define GP_PRINTF(fmt_index, first_arg)
#endif

/* The hottest loops (the SSIM filters, the display luminances, Eq. 1 per pixel, the ink
 * model), compiled twice where the compiler can, for AVX2 and for the baseline, the processor
 * choosing at load time (GCC's target_clones: Clang 14 does not export a cloned function from
 * its file, so Clang builds, the ThreadSanitizer one among them, have the baseline only).
 * Without contraction into FMA (ISO C's default in GCC) and without reductions reordered, both
 * give the same bits. Their files are compiled without trapping math (CMakeLists.txt), so that
 * their clamps vectorize. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) &&                             \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define GP__AVX2_PATHS 1 /* also the code written for AVX2 alone (display_encode.c) */
#define GP__WIDE_VECTORS __attribute__((target_clones("avx2", "default")))
#else
#define GP__WIDE_VECTORS
#endif

/* For a loop over runs whose inner loop is to vectorize: GCC's -O3 unrolls the outer loop and
 * jams two runs into one inner loop, which it does not vectorize (the sweep's copies took 3.7
 * ms of interior's print on one thread jammed, 2.1 ms not). */
#if defined(__GNUC__) && !defined(__clang__)
#define GP__NO_UNROLL_AND_JAM __attribute__((optimize("no-loop-unroll-and-jam")))
#else
#define GP__NO_UNROLL_AND_JAM
#endif

#define GP_MESSAGE_MAX 1024

/* The library's own name for the public frame limit (viewing.h). */
#define GP__MAX_FRAMES GP_MAX_FRAMES

/* A regular file this context has read: an output may not replace it. */
typedef struct gp__input_id {
    uint64_t dev;
    uint64_t ino;
    char *path;
} gp__input_id;

/* An output written under its temporary name and held until gp_ctx_commit_outputs. */
typedef struct gp__held {
    char *tmp_path;   /* the temporary file */
    char *final_path; /* where it goes; NULL: standard output */
    bool stream;      /* final_path is a device or FIFO: copied into it, not renamed */
    int fd;           /* the stream's target, once opened; -1 before */
} gp__held;

/* What a context holds: its configuration with defaults filled in, its last error, the inputs
 * it has read and the outputs it holds back. */
struct gp_ctx {
    gp_ctx_config config;
    gp_status last_status;
    char last_error[GP_MESSAGE_MAX];
    char subject[GP_MESSAGE_MAX / 2]; /* names messages that have no file of their own */
    gp__input_id *inputs;
    size_t input_count, input_cap;
    bool holding; /* gp_ctx_hold_outputs was called: commits wait for gp_ctx_commit_outputs */
    gp__held *held;
    size_t held_count, held_cap;
    /* The last light probe read, by its path: a viewing's probe is read once however many
     * viewings name it (fitting a viewing makes several; "-" can be read only once). Kept by
     * probe.c, which leaves the function that frees it, so that the context calls no module
     * above it. */
    char *probe_path;
    void *probe_image;
    void (*probe_image_free)(void *image);
};

/* ---- option structs (ctx.c) ---- */

/* Reads a caller's option struct whose first field is its size: copies the prefix that size
 * covers over `dst` (the library's struct of `full` bytes, holding the defaults) and sets dst's
 * size to `full`, so that a program built against an older, shorter header keeps working and
 * gets the defaults for the fields it does not know (docs/style.md, item 8). False, with `dst`
 * untouched, when the size covers no field after itself or is larger than `full`: the caller
 * reports it. */
bool gp__options_prefix(void *dst, const void *src, size_t full);

/* An output struct whose first field is its size (gp_metrics, gp_image_stats, ...): true if the
 * caller's `given` size covers a field after itself and no more than the library's `full`. */
bool gp__output_size_ok(size_t given, size_t full);
/* Copies the prefix of the library's full struct `src` that the caller's struct `dst` covers
 * (its size, checked by gp__output_size_ok) into it, keeping the caller's size, so that a
 * program built against an older, shorter header gets the fields it knows. */
void gp__output_copy(void *dst, const void *src);

/* ---- limits (ctx.c) ---- */

/* Checks an image of width x height against the context's limits (sides, pixels, and its float
 * RGB bytes); reports GP_ERR_LIMIT or BAD_INPUT naming `path`. */
gp_status gp__ctx_check_image(gp_ctx *ctx, const char *path, int64_t width, int64_t height);

/* ---- messages (ctx.c) ---- */

/* Formats "path: reason" (or just the reason for a NULL path) and sends it to the callback at
 * `level`; an error is also stored as the last error. Returns `status`. */
gp_status gp__message(gp_ctx *ctx, gp_log_level level, gp_status status, const char *path,
                      const char *fmt, ...) GP_PRINTF(5, 6);

/* An error: reported, stored and returned, so an error site reports and returns at once. */
#define gp__fail(ctx, status, ...) gp__message(ctx, GP_LOG_ERROR, status, __VA_ARGS__)

/* A warning or a note; the last error is not touched. */
#define gp__warn(ctx, ...) ((void)gp__message(ctx, GP_LOG_WARNING, GP_OK, __VA_ARGS__))
#define gp__note(ctx, ...) ((void)gp__message(ctx, GP_LOG_INFO, GP_OK, __VA_ARGS__))

/* Reports progress; returns GP_ERR_CANCELLED (already reported) if the callback asks to stop. */
gp_status gp__progress(gp_ctx *ctx, const char *stage, uint64_t done, uint64_t total);

/* ---- memory (ctx.c) ---- */

/* Allocates n bytes through the context's allocator; NULL (reported as GP_ERR_NOMEM, or
 * GP_ERR_LIMIT above the cap) for 0, above the cap, or on failure. */
void *gp__alloc(gp_ctx *ctx, size_t n);

/* As gp__alloc for count * size bytes, checked for overflow. */
void *gp__alloc_array(gp_ctx *ctx, size_t count, size_t size);

/* As gp__alloc_array, zero-filled. */
void *gp__calloc_array(gp_ctx *ctx, size_t count, size_t size);

/* Frees memory from gp__alloc*; NULL is a no-op. */
void gp__free(gp_ctx *ctx, void *ptr);

/* gp__free of each of n pointers: for the structs that own many arrays. */
void gp__free_each(gp_ctx *ctx, void *const *ptrs, size_t n);

/* Copies a string into the context's memory; NULL on failure (reported). */
char *gp__strdup(gp_ctx *ctx, const char *s);

/* The number of threads to use for parallel work (>= 1). */
int gp__threads(const gp_ctx *ctx);

#endif /* GP_INTERNAL_H */
