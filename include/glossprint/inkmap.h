/* SPDX-License-Identifier: MIT */
/*
 * The ink map: what the press prints, one ink combination (r, g, b, w) per pixel as 8-bit
 * device values, stored as a TIFF with four samples (R, G, B and the white ink as an extra
 * sample). Included by glossprint.h; do not include on its own.
 */
#ifndef GLOSSPRINT_INKMAP_H
#define GLOSSPRINT_INKMAP_H

#ifdef __cplusplus
extern "C" {
#endif

/** An ink map: width x height pixels of 4 bytes r, g, b, w (0-255), rows top to bottom. */
typedef struct gp_inkmap gp_inkmap;

/**
 * Creates an ink map of width x height pixels, every ink (0, 0, 0, 0). The size is checked
 * against the context's limits (GP_ERR_LIMIT) before allocating. Errors: GP_ERR_INVALID_ARG,
 * GP_ERR_LIMIT, GP_ERR_NOMEM. Owned: gp_inkmap_destroy.
 */
GP_API gp_status gp_inkmap_create(gp_ctx *ctx, int32_t width, int32_t height, gp_inkmap **out);
/** Destroys an ink map. NULL is a no-op. */
GP_API void gp_inkmap_destroy(gp_inkmap *inkmap);

GP_API int32_t gp_inkmap_width(const gp_inkmap *inkmap);
GP_API int32_t gp_inkmap_height(const gp_inkmap *inkmap);
/** The inks: width * height * 4 bytes (r, g, b, w per pixel). Borrowed. */
GP_API uint8_t *gp_inkmap_data(gp_inkmap *inkmap);
GP_API const uint8_t *gp_inkmap_data_const(const gp_inkmap *inkmap);

/**
 * Reads an ink map from a TIFF: 8 or 16 bits (16-bit values are rounded to 8 bits), four samples
 * (the fourth is the white ink) or three (no white ink: w = 0, with a note).
 * Errors: GP_ERR_IO, GP_ERR_BAD_INPUT, GP_ERR_UNSUPPORTED, GP_ERR_LIMIT, GP_ERR_NOMEM.
 * Owned: gp_inkmap_destroy.
 */
GP_API gp_status gp_inkmap_read(gp_ctx *ctx, const char *path, gp_inkmap **out);
/**
 * Writes an ink map as an 8-bit, four-sample TIFF (Deflate), atomically: a failed call leaves
 * no file and the target untouched (see gp_image_write for devices, FIFOs and held outputs).
 * A path whose extension names another image format (.png, .exr, ...) is refused with
 * GP_ERR_INVALID_ARG. Errors: GP_ERR_INVALID_ARG, GP_ERR_IO, GP_ERR_NOMEM.
 */
GP_API gp_status gp_inkmap_write(gp_ctx *ctx, const gp_inkmap *inkmap, const char *path);

/**
 * An ink map TIFF being written strip by strip, rows top to bottom: libtiff compresses a strip of
 * about 64 KiB at a time, so a wall-sized map is written with little memory.
 * gp_inkmap_write is this writer given every row at once (the files are the same bytes).
 * Not thread-safe: one thread at a time per writer, and per context.
 */
typedef struct gp_inkmap_writer gp_inkmap_writer;
/**
 * Starts an ink map TIFF (8-bit, 4 samples, Deflate, strips) of width x height pixels at
 * `path`, by the same rules as gp_inkmap_write: a name of another image format is refused, and
 * nothing appears at `path` before gp_inkmap_writer_close commits. Errors: GP_ERR_INVALID_ARG,
 * GP_ERR_IO, GP_ERR_LIMIT, GP_ERR_NOMEM. Owned: gp_inkmap_writer_close (*out is NULL on
 * failure).
 */
GP_API gp_status gp_inkmap_writer_open(gp_ctx *ctx, const char *path, int32_t width, int32_t height,
                                       gp_inkmap_writer **out);
/**
 * Appends the next `rows` rows: rows * width * 4 bytes (r, g, b, w), borrowed for the call.
 * More rows than are left is GP_ERR_INVALID_ARG and writes nothing; after a failed write every
 * further write fails and the writer can only be closed.
 */
GP_API gp_status gp_inkmap_writer_write(gp_inkmap_writer *writer, int32_t rows,
                                        const uint8_t *inks);
/**
 * Ends the writer and frees it either way. commit != 0 and every row written: the file is
 * finished and renamed into place (or held for gp_ctx_commit_outputs while the context holds
 * outputs). Otherwise the temporary file is removed and the target untouched. Returns as
 * gp_image_writer_close.
 */
GP_API gp_status gp_inkmap_writer_close(gp_inkmap_writer *writer, int commit);

/**
 * An ink map TIFF read strip by strip: only the file's strip that holds a row is decoded
 * (libtiff), so a wall-sized map is read with little memory. gp_inkmap_read reads through it.
 * Not thread-safe: one thread at a time per reader, and per context.
 */
typedef struct gp_inkmap_reader gp_inkmap_reader;
/**
 * Opens an ink map TIFF as gp_inkmap_read reads it (8 or 16 bits, 3 or 4 samples; 3 samples
 * get a note and w = 0). The file counts as an input of the context. Every strip is checked to
 * lie inside the file, so a truncated file fails here, naming the file. Errors: GP_ERR_IO,
 * GP_ERR_BAD_INPUT, GP_ERR_UNSUPPORTED, GP_ERR_LIMIT, GP_ERR_NOMEM. Owned:
 * gp_inkmap_reader_close (*out is NULL on failure).
 */
GP_API gp_status gp_inkmap_reader_open(gp_ctx *ctx, const char *path, gp_inkmap_reader **out);
GP_API int32_t gp_inkmap_reader_width(const gp_inkmap_reader *reader);
GP_API int32_t gp_inkmap_reader_height(const gp_inkmap_reader *reader);
/**
 * Reads rows [y0, y0 + rows) into `inks` (rows * width * 4 bytes: r, g, b, w, as gp_inkmap_read
 * gives them: 16-bit samples rounded to 8 bits, w = 0 for 3 samples). Rows in order are
 * cheapest; going back re-decodes the file's strip. Errors: GP_ERR_INVALID_ARG (rows outside
 * the map), GP_ERR_BAD_INPUT (a strip that does not decode, naming the file and the row).
 */
GP_API gp_status gp_inkmap_reader_read(gp_inkmap_reader *reader, int32_t y0, int32_t rows,
                                       uint8_t *inks);
/** Closes the reader. NULL is a no-op. */
GP_API void gp_inkmap_reader_close(gp_inkmap_reader *reader);

#ifdef __cplusplus
}
#endif

#endif /* GLOSSPRINT_INKMAP_H */
