/* SPDX-License-Identifier: MIT */
/*
 * Inputs (input.c): opening without hanging on a FIFO, reading no further than a format allows,
 * the inputs an output may not replace, the temporary files told to the host, and the signals held
 * while they are.
 */
#ifndef GP_CORE_INPUT_H
#define GP_CORE_INPUT_H

#include "internal.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* Largest text input (gamut CSV, JSON, press parameters) read from a stream, which has no size
 * of its own to check: a regular file is limited by max_file_bytes. */
#define GP_STREAM_TEXT_MAX (UINT64_C(64) << 20)

/* How much of a stream an image may take, from the bytes read so far (`eof`: there are no
 * more): GP__BOUND_MORE (read more first), GP__BOUND_KNOWN (*total bytes at most, and in dims
 * the width and height the header declares, {0, 0} where it declares none) or GP__BOUND_NONE
 * (not an image we read: stop reading, the decoder will say why). */
typedef enum gp__bound { GP__BOUND_MORE, GP__BOUND_KNOWN, GP__BOUND_NONE } gp__bound;
typedef gp__bound (*gp__bound_fn)(const uint8_t *data, size_t len, bool eof, uint64_t *total,
                                  int64_t dims[2]);

/* Opens `path` ("-": standard input) for reading without ever blocking in open: a FIFO is
 * given config.fifo_wait_ms to have something to read. Refuses directories, sockets and, if
 * `need_seek`, anything but a regular file (GP_ERR_UNSUPPORTED). Records a regular file as an
 * input of the context if config.keep_inputs asks for it. *fd is the caller's to close; *regular
 * and *size describe it. */
gp_status gp__input_open(gp_ctx *ctx, const char *path, bool need_seek, int *fd, bool *regular,
                         uint64_t *size);

/* Reads a whole input into memory: a regular file up to max_file_bytes; a stream (standard
 * input, a FIFO, a device) as far as `bound` allows, or up to `stream_cap` bytes if `bound` is
 * NULL. A NUL follows the *size bytes. *data is owned by the caller (gp__free). */
gp_status gp__input_read(gp_ctx *ctx, const char *path, gp__bound_fn bound, uint64_t stream_cap,
                         uint8_t **data, size_t *size);

/* As gp__input_read for an input gp__input_open has opened (fd is left open). */
gp_status gp__input_read_fd(gp_ctx *ctx, const char *path, int fd, bool regular, uint64_t file_size,
                            gp__bound_fn bound, uint64_t stream_cap, uint8_t **data, size_t *size);

/* Reads a whole text input (gp__input_read without a bound). */
gp_status gp__file_read_all(gp_ctx *ctx, const char *path, uint8_t **data, size_t *size);

/* The input of this context that writing `path` would replace, or NULL. Borrowed. */
const char *gp__input_replaced_by(const gp_ctx *ctx, const char *path);

/* Creates a temporary file from `templ` (mkstemp's XXXXXX) and tells the context's temp
 * callback; -1 with errno on failure. SIGINT, SIGTERM and SIGHUP wait on the calling thread
 * until the callback has been told (so do they in the two below), see gp_temp_fn. */
int gp__temp_create(gp_ctx *ctx, char *templ);

/* Removes a temporary file made by gp__temp_create (or renamed away: only tells). */
void gp__temp_remove(gp_ctx *ctx, const char *path, bool unlink_it);

/* Renames a temporary file into place and, if it was renamed, tells the callback it is gone;
 * 0, or -1 with errno (the temporary is still there and still reported). */
int gp__temp_rename(gp_ctx *ctx, const char *tmp_path, const char *final_path);

/* Holds SIGINT, SIGTERM and SIGHUP on the calling thread (a context with a temp callback
 * only), keeping the old mask in `saved`; true if they were held. gp__signals_deliver ends it
 * (a signal that came meanwhile arrives then), keeping errno. */
bool gp__signals_hold(const gp_ctx *ctx, sigset_t *saved);
void gp__signals_deliver(bool held, const sigset_t *saved);

/* The folder for temporaries that have no target beside them: $TMPDIR or /tmp. Borrowed. */
const char *gp__temp_dir(void);

/* Sets the context's subject (see gp_ctx_set_subject) for a call, keeping the old one in
 * `saved` (GP_MESSAGE_MAX / 2 bytes) for gp__subject_restore. */
void gp__subject_push(gp_ctx *ctx, const char *path, char *saved);
void gp__subject_restore(gp_ctx *ctx, const char *saved);

#endif /* GP_CORE_INPUT_H */
