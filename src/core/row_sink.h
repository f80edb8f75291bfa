/* SPDX-License-Identifier: MIT */
/*
 * The bookkeeping every strip writer of a file shares (gp_image_writer, gp_inkmap_writer,
 * gp_separation_writer): the copy of the path that names the output, the atomic temporary the
 * format writes into, the rows taken against the rows the file has, the failure that ends the
 * writing, and the close that commits the file or removes it.
 */
#ifndef GP_ROW_SINK_H
#define GP_ROW_SINK_H

#include "internal.h"
#include "core/atomic.h"

/* An output written row by row into an atomic temporary. Zeroed before gp__row_sink_init. */
typedef struct gp__row_sink {
    gp_ctx *ctx;
    char *path;        /* copied: names the output in messages */
    int32_t height;    /* the rows the file has */
    int32_t rows_done; /* rows taken so far */
    gp_status failed;  /* GP_OK until a write fails: then only close is left */
    gp__atomic atomic; /* zeroed until gp__row_sink_begin */
} gp__row_sink;

/* Copies `path` into the zeroed sink `s`. */
gp_status gp__row_sink_init(gp_ctx *ctx, const char *path, gp__row_sink *s);
/* Creates the temporary for a file of `height` rows. With `by_path` its stream is closed at
 * once, for the libraries that write by name (OpenEXR, libtiff) to open atomic.tmp_path. */
gp_status gp__row_sink_begin(gp__row_sink *s, int32_t height, bool by_path);
/* Whether `rows` more rows (`data` their samples) may be written: the earlier failure, or a
 * message naming `call` when rows is negative, data is missing or more rows than are left come;
 * such a call is refused without ending the writing. */
gp_status gp__row_sink_check(gp__row_sink *s, const char *call, int32_t rows, const void *data);
/* Records a write of `rows` rows that ended with `st`: counted, or kept as the failure.
 * Returns st. */
gp_status gp__row_sink_count(gp__row_sink *s, int32_t rows, gp_status st);
/* Whether the file may be committed: the failure of a write, or a message when rows are
 * missing. */
gp_status gp__row_sink_complete(gp__row_sink *s);
/* Ends the output: committed (renamed into place) when `commit` and `st` is GP_OK, else the
 * temporary is removed; the path is freed either way. Returns `st`, or the commit's failure.
 * Safe on a sink that is zeroed but for its context, or already closed. */
gp_status gp__row_sink_close(gp__row_sink *s, int commit, gp_status st);

#endif /* GP_ROW_SINK_H */
