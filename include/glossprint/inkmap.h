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

#ifdef __cplusplus
}
#endif

#endif /* GLOSSPRINT_INKMAP_H */
