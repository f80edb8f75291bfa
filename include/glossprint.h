/* SPDX-License-Identifier: MIT */
/*
 * glossprint: print high-dynamic-range images with glossy inks on a metallic substrate.
 *
 * This is the umbrella header: it declares the context, status codes and messages, and includes
 * one header per concern from include/glossprint/. Conventions that hold everywhere:
 *
 *  - Every fallible call returns a gp_status; GP_OK is 0. On failure the context's last error
 *    holds one line, "path: reason", and the context's message callback has been called with it.
 *  - gp_X_create(..., gp_X **out) sets *out to NULL on failure; gp_X_destroy(NULL) is a no-op.
 *  - Ownership is stated at each declaration: Borrowed (valid until the parent changes or dies;
 *    do not free), Owned (the caller frees it with the named destroy), Copied (the library keeps
 *    its own copy).
 *  - The library keeps no global mutable state. A context may be used by one thread at a time;
 *    different contexts may be used concurrently. The library never prints.
 */
#ifndef GLOSSPRINT_H
#define GLOSSPRINT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(GP_BUILDING_LIBRARY) && defined(__GNUC__)
#define GP_API __attribute__((visibility("default")))
#else
#define GP_API
#endif

#define GP_VERSION_MAJOR 0
#define GP_VERSION_MINOR 1
#define GP_VERSION_PATCH 0
#define GP_VERSION_STRING "0.1.0"
/** GP_VERSION_MAJOR * 10000 + GP_VERSION_MINOR * 100 + GP_VERSION_PATCH of the headers. */
#define GP_VERSION_NUMBER (GP_VERSION_MAJOR * 10000 + GP_VERSION_MINOR * 100 + GP_VERSION_PATCH)

/** The version number of the library that is linked (compare with GP_VERSION_NUMBER). */
GP_API int gp_version(void);
/** The version of the linked library as a string such as "0.1.0". Borrowed (static). */
GP_API const char *gp_version_string(void);
/** Seconds on a monotonic clock (CLOCK_MONOTONIC), the one the reports' timings are taken
 * with, so that a host's own timings compare with them. Thread-safe. */
GP_API double gp_clock_seconds(void);

/* ---------------------------------------------------------------------------------------- */
/* Status codes                                                                              */
/* ---------------------------------------------------------------------------------------- */

/** A status: GP_OK or one of the GP_ERR_* classes. Kept as int32_t for ABI stability. */
typedef int32_t gp_status;

/* One list generates the enum, the names and the default messages (see status.c). */
#define GP_STATUS_LIST(X)                                                                          \
    X(GP_OK, "success")                                                                            \
    X(GP_ERR_INVALID_ARG, "invalid argument")                                                      \
    X(GP_ERR_BAD_INPUT, "bad input")                                                               \
    X(GP_ERR_UNSUPPORTED, "unsupported")                                                           \
    X(GP_ERR_LIMIT, "limit exceeded")                                                              \
    X(GP_ERR_IO, "input/output error")                                                             \
    X(GP_ERR_NOMEM, "out of memory")                                                               \
    X(GP_ERR_CANCELLED, "cancelled")

#define GP_STATUS_ENUM_ENTRY(name, text) name,
enum gp_status_code { GP_STATUS_LIST(GP_STATUS_ENUM_ENTRY) GP_STATUS_COUNT };
#undef GP_STATUS_ENUM_ENTRY

/** The code's name, e.g. "GP_ERR_BAD_INPUT"; "GP_ERR_UNKNOWN" for any other value. Borrowed. */
GP_API const char *gp_status_name(gp_status status);
/** A short description of the code, e.g. "bad input". Borrowed (static). */
GP_API const char *gp_status_message(gp_status status);

/* ---------------------------------------------------------------------------------------- */
/* The context                                                                               */
/* ---------------------------------------------------------------------------------------- */

typedef struct gp_ctx gp_ctx;

/** How serious a message is. */
typedef enum gp_log_level {
    GP_LOG_ERROR = 0,   /**< the call that sent it fails with the given status */
    GP_LOG_WARNING = 1, /**< the call goes on; something was repaired or ignored */
    GP_LOG_INFO = 2     /**< a note, e.g. which part of a multi-part file was read */
} gp_log_level;

/**
 * Receives every error, warning and note. `message` is one line without a newline, usually
 * "path: reason"; it is borrowed for the duration of the call. Called from the calling thread.
 */
typedef void (*gp_message_fn)(void *user, gp_log_level level, gp_status status,
                              const char *message);

/**
 * Reports progress of a long call: `stage` names the stage ("optimize", "render"), `done` of
 * `total` units are finished. Return non-zero to cancel: the call then fails with
 * GP_ERR_CANCELLED. Called only from the calling thread, outside parallel regions.
 */
typedef int (*gp_progress_fn)(void *user, const char *stage, uint64_t done, uint64_t total);

/** Allocates `size` bytes (never 0) or returns NULL. */
typedef void *(*gp_alloc_fn)(void *user, size_t size);
/** Frees memory from the matching gp_alloc_fn; never called with NULL. */
typedef void (*gp_free_fn)(void *user, void *ptr);
/**
 * Told when the library creates a temporary file (`created` 1) and when it is gone again,
 * removed or renamed into place (`created` 0), so that a host which may be stopped by a signal
 * can remove what is left (the glossprint command does). `path` is borrowed for the call.
 * Called from the thread that called the library, never from a signal handler. On that thread
 * SIGINT, SIGTERM and SIGHUP are blocked from each creation, removal or rename until this call
 * has been made, so that a handler of theirs which runs on that thread finds every temporary
 * that exists reported, and none reported that is gone (another thread's handler may not: the
 * command's hands such a signal to the thread that runs the library).
 */
typedef void (*gp_temp_fn)(void *user, const char *path, int created);

/** White-point adaptation when a file's chromaticities name another white than D65. */
typedef enum gp_adaptation {
    GP_ADAPT_NONE = 0, /**< none: XYZ is kept, as OpenEXR's RGBtoXYZ and XYZtoRGB do (default) */
    GP_ADAPT_BRADFORD  /**< the Bradford transform from the file's white to D65 */
} gp_adaptation;

/**
 * What a context is made from. Initialize with GP_CTX_CONFIG_INIT, then change fields: the
 * `size` field lets later versions add fields without breaking callers.
 */
typedef struct gp_ctx_config {
    size_t size;              /**< sizeof(gp_ctx_config), set by GP_CTX_CONFIG_INIT */
    gp_alloc_fn alloc;        /**< NULL: malloc */
    gp_free_fn free;          /**< NULL: free; set both or neither */
    void *alloc_user;         /**< passed to alloc and free */
    gp_message_fn message;    /**< NULL: messages are only kept as the last error */
    void *message_user;       /**< passed to message */
    gp_progress_fn progress;  /**< NULL: no progress reports */
    void *progress_user;      /**< passed to progress */
    uint64_t max_pixels;      /**< largest image accepted, in pixels; 0: 2^31 */
    int32_t max_width;        /**< largest width accepted; 0: 2^24 */
    int32_t max_height;       /**< largest height accepted; 0: 2^24 */
    uint64_t max_alloc_bytes; /**< largest single allocation; 0: 2^36 (64 GiB) */
    uint64_t max_file_bytes;  /**< largest input file read; 0: 2^34 (16 GiB) */
    int32_t threads;          /**< threads for parallel work; 0: OpenMP's default */
    gp_temp_fn temp;          /**< NULL: temporary files are not reported */
    void *temp_user;          /**< passed to temp */
    int32_t fifo_wait_ms;     /**< how long a FIFO input may have nothing to read; 0: 10000 */
    int32_t adaptation;       /**< a gp_adaptation for files with another white; 0: none */
    int32_t keep_inputs;      /**< 1: no output may replace a file this context has read: the
                                   write fails with GP_ERR_INVALID_ARG (the command's rule) */
} gp_ctx_config;

#define GP_CTX_CONFIG_INIT                                                                         \
    {                                                                                              \
        .size = sizeof(gp_ctx_config)                                                              \
    }

/** The versioned form of GP_CTX_CONFIG_INIT, for a language without C's initializers or a program
 * that wants the library's defaults: sets the first `size` bytes of *x to the defaults
 * and its size to `size`. Pass sizeof *x, the layout the program was built with.
 * GP_ERR_INVALID_ARG for NULL or a size that covers no field or exceeds this library's. */
GP_API gp_status gp_ctx_config_init(gp_ctx_config *x, size_t size);

/**
 * Creates a context. `config` may be NULL for the defaults; it is copied.
 * Returns GP_ERR_INVALID_ARG for a NULL `out`, a config whose size is too small, or only one of
 * alloc/free set; GP_ERR_NOMEM. *out is NULL on failure. Owned: gp_ctx_destroy.
 */
GP_API gp_status gp_ctx_create(const gp_ctx_config *config, gp_ctx **out);
/** Destroys a context; every handle made from it must be destroyed first. NULL is a no-op. */
GP_API void gp_ctx_destroy(gp_ctx *ctx);
/** The last error message of this context, "" if none. Borrowed: valid until the next call. */
GP_API const char *gp_ctx_last_error(const gp_ctx *ctx);
/** The status of the last error of this context, GP_OK if none. */
GP_API gp_status gp_ctx_last_status(const gp_ctx *ctx);
/** Forgets the last error. */
GP_API void gp_ctx_clear_error(gp_ctx *ctx);
/**
 * Names the file that messages without a file of their own concern (e.g. running out of memory
 * while optimizing the image IN.exr); NULL or "" for none. Copied. The library sets it itself
 * for the duration of each call that reads or writes a file.
 */
GP_API void gp_ctx_set_subject(gp_ctx *ctx, const char *name);
/**
 * Holds back the outputs of this context: from now on each file a call writes is finished
 * under its temporary name and renamed into place only by gp_ctx_commit_outputs, so that the
 * outputs of one run appear together or not at all. Writing one path twice while held fails
 * with GP_ERR_INVALID_ARG.
 */
GP_API void gp_ctx_hold_outputs(gp_ctx *ctx);
/**
 * Puts every held output in place (rename, or a copy into standard output, a device or a FIFO)
 * and stops holding. If one cannot be placed, those not yet placed are removed and its error
 * returned (GP_ERR_IO); the ones placed before it stay, as a rename cannot be undone.
 */
GP_API gp_status gp_ctx_commit_outputs(gp_ctx *ctx);
/** Removes every held output's temporary file and stops holding. gp_ctx_destroy does this. */
GP_API void gp_ctx_discard_outputs(gp_ctx *ctx);
/** The size of a SHA-256 digest written as lowercase hexadecimal, with its terminating NUL. */
#define GP_SHA256_HEX_SIZE 65
/**
 * The SHA-256 digest of a file's bytes, as 64 lowercase hexadecimal digits and a NUL, into
 * `hex`: of the output this context holds for `path` ("-": standard output) if it holds one
 * (written, not yet committed: what gp_ctx_commit_outputs will put there), else of the regular
 * file at `path`. A report records its ink map's digest this way, so that a reader can tell
 * whether an ink map and a report were written by one run. A stream is never read.
 * Errors: GP_ERR_INVALID_ARG, GP_ERR_IO (missing, unreadable, or not a regular file).
 */
GP_API gp_status gp_file_sha256(gp_ctx *ctx, const char *path, char hex[GP_SHA256_HEX_SIZE]);
/**
 * Reads a whole input file ("-": standard input) the way the library reads its own: a FIFO with
 * nothing to read within config.fifo_wait_ms is refused, a directory or socket is refused, a
 * regular file may be up to config.max_file_bytes and a stream up to `max_stream_bytes` (0: 64
 * MiB). The file counts as an input of the context, so no output may replace it. `*data` gets a
 * terminating NUL after `*size` bytes. Errors: GP_ERR_IO, GP_ERR_LIMIT, GP_ERR_BAD_INPUT (empty).
 * Owned: gp_file_free.
 */
GP_API gp_status gp_file_read(gp_ctx *ctx, const char *path, uint64_t max_stream_bytes, char **data,
                              size_t *size);
/** Frees what gp_file_read returned. NULL is a no-op. */
GP_API void gp_file_free(gp_ctx *ctx, char *data);

#ifdef __cplusplus
}
#endif

#include "glossprint/image.h"
#include "glossprint/gamut.h"
#include "glossprint/viewing.h"
#include "glossprint/inkmap.h"
#include "glossprint/optimize.h"
#include "glossprint/render.h"
#include "glossprint/report.h"
#include "glossprint/separate.h"
#include "glossprint/chart.h"
#include "glossprint/fit.h"

#endif /* GLOSSPRINT_H */
