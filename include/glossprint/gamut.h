/* SPDX-License-Identifier: MIT */
/*
 * The ink gamut: a full grid of ink combinations (r, g, b, w), each with a Ward BRDF per colour
 * channel (Dong 2012, Sec. 3.1), and the virtual press that models one when no measurements are
 * given. Included by glossprint.h; do not include on its own.
 */
#ifndef GLOSSPRINT_GAMUT_H
#define GLOSSPRINT_GAMUT_H

#ifdef __cplusplus
extern "C" {
#endif

/** Isotropic Ward parameters per colour channel (R, G, B). */
typedef struct gp_ward {
    float rho_d[3]; /**< diffuse albedo */
    float rho_s[3]; /**< specular albedo */
    float alpha[3]; /**< roughness (RMS slope), > 0 */
} gp_ward;

/**
 * The isotropic Ward BRDF of channel `ch` for unit vectors `l` (to the light) and `v` (to the
 * viewer) about the normal (0, 0, 1): rho_d/pi + rho_s exp(-tan^2(th)/a^2) / (4 pi a^2
 * sqrt(cos(ti) cos(to))). 0 when either direction is below the surface. Units: 1/sr.
 */
GP_API double gp_ward_eval(const gp_ward *ward, int ch, const double l[3], const double v[3]);

/** A grid of ink samples: levels per channel of r, g, b, w (device values 0-255). */
typedef struct gp_gamut gp_gamut;

/** The levels of each ink channel, strictly increasing, in 0..255. */
typedef struct gp_gamut_levels {
    int count[4];        /**< 2..256 levels for r, g, b, w */
    float value[4][256]; /**< value[c][0..count[c]-1] */
} gp_gamut_levels;

/**
 * Creates a gamut on the given grid with every sample's BRDF zeroed; fill them through
 * gp_gamut_samples. Errors: GP_ERR_INVALID_ARG (bad levels), GP_ERR_NOMEM.
 * Owned: gp_gamut_destroy.
 */
GP_API gp_status gp_gamut_create(gp_ctx *ctx, const gp_gamut_levels *levels, gp_gamut **out);
GP_API void gp_gamut_destroy(gp_gamut *gamut);

/** The grid of the gamut. Borrowed. */
GP_API const gp_gamut_levels *gp_gamut_get_levels(const gp_gamut *gamut);
/** The number of samples, the product of the four level counts. */
GP_API size_t gp_gamut_sample_count(const gp_gamut *gamut);
/**
 * The samples' BRDFs. Sample k has level indices (ir, ig, ib, iw) with
 * k = ((ir * nG + ig) * nB + ib) * nW + iw. Borrowed.
 */
GP_API gp_ward *gp_gamut_samples(gp_gamut *gamut);
GP_API const gp_ward *gp_gamut_samples_const(const gp_gamut *gamut);
/** The ink values (r, g, b, w) of sample k. */
GP_API void gp_gamut_sample_ink(const gp_gamut *gamut, size_t k, float ink[4]);

/** An ink as a multilinear blend of at most 16 gamut samples; weights sum to 1. */
typedef struct gp_blend {
    uint32_t index[16];
    float weight[16];
    int count;
} gp_blend;

/**
 * The multilinear blend of the 16 samples around `ink` (clamped into the grid). Since the
 * rendering is linear in the BRDF, the appearance of the ink is the same blend of the samples'
 * appearances: a mixture of lobes, never a lobe of mixed parameters (docs/design.md, "The model").
 */
GP_API void gp_gamut_blend(const gp_gamut *gamut, const float ink[4], gp_blend *out);

/**
 * Reads a gamut from the CSV format of docs/gamut-csv.md (header
 * r,g,b,w,rd_r,rd_g,rd_b,rs_r,rs_g,rs_b,alpha_r,alpha_g,alpha_b; "-": standard input). Every
 * defect is reported with its line number. Errors: GP_ERR_IO, GP_ERR_BAD_INPUT, GP_ERR_NOMEM.
 * Owned: gp_gamut_destroy.
 */
GP_API gp_status gp_gamut_load(gp_ctx *ctx, const char *path, gp_gamut **out);
/** Writes a gamut as CSV, atomically; a load of the file gives back the same values exactly. */
GP_API gp_status gp_gamut_save(gp_ctx *ctx, const gp_gamut *gamut, const char *path);

/** The physical parameters of the virtual press (docs/virtual-press.md gives the sources). */
typedef struct gp_press_params {
    size_t size;               /**< sizeof(gp_press_params) */
    double substrate_rho_s[3]; /**< metal's specular reflectance */
    double substrate_rho_d;    /**< metal's diffuse reflectance */
    double substrate_alpha;    /**< metal's roughness */
    double density[3][3];      /**< reflection densities, rows C, M, Y; columns R, G, B */
    double surface_reflection; /**< colourless reflection of an inked surface (Fresnel) */
    double white_rho_d;        /**< full-coverage white ink's diffuse reflectance */
    double white_rho_s;        /**< residual specular of full white ink */
    double white_alpha;        /**< roughness of white ink's lobe */
} gp_press_params;

/** Fills `params` with the defaults of docs/virtual-press.md. */
GP_API void gp_press_params_default(gp_press_params *params);
/** The versioned form of gp_press_params_default: the first `size` bytes of *x get the
 * defaults and its size is `size`; pass sizeof *x. GP_ERR_INVALID_ARG for NULL or a size that
 * covers no field or exceeds this library's. */
GP_API gp_status gp_press_params_init(gp_press_params *x, size_t size);
/**
 * Reads "name = value" lines over `params` (filled by gp_press_params_default first; "#"
 * starts a comment; three-valued parameters take one or three numbers), as docs/virtual-press.md
 * lists them. `params` is changed only on success. Errors: GP_ERR_IO, GP_ERR_BAD_INPUT (an
 * unknown name, a bad number or a value out of range, with its line), GP_ERR_INVALID_ARG.
 */
GP_API gp_status gp_press_params_load(gp_ctx *ctx, const char *path, gp_press_params *params);

/**
 * The virtual press: a gamut of `levels` evenly spaced levels per channel (2..256; the paper's
 * 16 gives 65,536 samples) computed from the physical model. `params` NULL: the defaults.
 * Errors: GP_ERR_INVALID_ARG (levels or a parameter out of range), GP_ERR_LIMIT (too many
 * samples for the allocation limit: 256 levels are 2^32 samples), GP_ERR_NOMEM.
 * Owned: gp_gamut_destroy.
 */
GP_API gp_status gp_gamut_virtual(gp_ctx *ctx, const gp_press_params *params, int levels,
                                  gp_gamut **out);

#ifdef __cplusplus
}
#endif

#endif /* GLOSSPRINT_GAMUT_H */
