/* SPDX-License-Identifier: MIT */
/*
 * Separation: the ink map's RGB turned into the press's CMYK through Little CMS 2, with the
 * white ink carried through as a named spot colour, written as a file a print shop can run: a
 * PDF/X-4 (ISO 15930-7) whose one image is in a DeviceN/NChannel colour space (PDF 1.6,
 * section 4.5.5), or a separated TIFF (TIFF 6, section 16) whose white is an extra sample named
 * by Photoshop image resources, or the TIFF 6 InkSet/InkNames form. Both are written strip by
 * strip: no whole-image buffer. Included by glossprint.h; do not include on its own.
 */
#ifndef GLOSSPRINT_SEPARATE_H
#define GLOSSPRINT_SEPARATE_H

#ifdef __cplusplus
extern "C" {
#endif

/** Ghostscript's CMYK profile as Debian 12 installs it (package libgs-common): the press profile
 * used when none is given. It is a stand-in for the shop's own profile, not a press's. */
#define GP_SEPARATE_DEFAULT_PRESS_PROFILE "/usr/share/color/icc/ghostscript/default_cmyk.icc"

/** What file a separation writes. */
typedef enum gp_separate_format {
    GP_SEPARATE_AUTO = 0, /**< from the output's suffix: .pdf, or .tif/.tiff */
    GP_SEPARATE_PDF = 1,  /**< PDF/X-4, the image in DeviceN [Cyan Magenta Yellow Black White] */
    GP_SEPARATE_TIFF = 2  /**< separated TIFF: CMYK and the white as a spot extra sample */
} gp_separate_format;

/** How a TIFF names its white ink. */
typedef enum gp_separate_tiff_form {
    /** InkSet CMYK, the white an unspecified extra sample named and marked as a spot channel by
     * Photoshop image resources (tag 34377: names 1006 and 1045, DisplayInfo 1077), stored as
     * Photoshop stores spot channels: 0 is full ink, 255 (65535) none. */
    GP_SEPARATE_TIFF_PHOTOSHOP = 0,
    /** InkSet multi-ink with NumberOfInks 5 and InkNames (TIFF 6, section 16); every sample,
     * the white included, stored 0 = no ink. */
    GP_SEPARATE_TIFF_MULTIINK = 1
} gp_separate_tiff_form;

/**
 * How to separate. Initialize with GP_SEPARATE_INIT, then change fields. Strings are borrowed
 * for the call.
 */
typedef struct gp_separate_config {
    size_t size;               /**< sizeof(gp_separate_config), set by GP_SEPARATE_INIT */
    gp_separate_format format; /**< GP_SEPARATE_AUTO: from the output's suffix */
    const char *ink_profile;   /**< the ink map's RGB; NULL: Little CMS's built-in sRGB */
    const char *press_profile; /**< the press's CMYK; NULL: GP_SEPARATE_DEFAULT_PRESS_PROFILE */
    int intent;                /**< ICC rendering intent 0-3; default 1 (relative colorimetric) */
    int black_point_compensation; /**< 1 (default): on */
    double tac_percent;           /**< total area coverage limit, 100-400 %; 0: the profile's own
                                       (cmsDetectTAC) */
    int bits;                     /**< 8 (default) or 16 bits per sample */
    double dpi;                   /**< pixels per inch of the print; 0: 700, as the paper printed */
    double width_mm;              /**< if > 0: the print's width, which sets the resolution */
    double bleed_mm;              /**< PDF: bleed on each side, edge pixels repeated; 0: none */
    const char *condition;        /**< PDF: the output condition's name; NULL: the profile's
                                       description */
    const char *white_name;    /**< the white's colorant name; NULL: "White"; not All, None, Cyan,
                                  Magenta, Yellow or Black (any case) */
    double white_alternate[4]; /**< the white's CMYK alternate at full tint (0-1 each) */
    int silver;                /**< 1: Color-Logic form, a "CL 4713 SILVER" separation holding
                                    1 - white instead of the white */
    gp_separate_tiff_form tiff_form; /**< TIFF: how the white is named */
    int tiff_lzw;                    /**< TIFF: 1 LZW, 0 Deflate (default) */
    const char *title;               /**< PDF: the document's title; NULL: the output's name */
    /** If not NULL: also write an 8-bit sRGB PNG proof here (the name must end in .png): the
     * CMYK written, taken back to sRGB through the press profile by Little CMS (relative
     * colorimetric, or absolute under an absolute intent; no black-point compensation), laid
     * over the white where it has full coverage and over a metal grey where it has none, mixed
     * by coverage (docs/press.md, "The proof"). Committed just after the job (together while
     * the context holds outputs); a job that fails leaves no proof. */
    const char *proof;
    /** PDF: 1 adds a slug below the bleed, outside the TrimBox and BleedBox (the MediaBox grows
     * by GP_SEPARATE_SLUG_MM): the job's title, press profile and condition, ink limit, white
     * name and date in black, in a font drawn in the file (Type 3), so the job stays PDF/X-4.
     * 0 (default): none. A TIFF has no page: ignored there, with a warning. */
    int slug;
} gp_separate_config;

/** The slug's height (gp_separate_config.slug), in millimetres: half an inch. */
#define GP_SEPARATE_SLUG_MM 12.7

#define GP_SEPARATE_INIT                                                                           \
    {                                                                                              \
        .size = sizeof(gp_separate_config), .format = GP_SEPARATE_AUTO, .intent = 1,               \
        .black_point_compensation = 1, .bits = 8, .tiff_form = GP_SEPARATE_TIFF_PHOTOSHOP          \
    }

/** The versioned form of GP_SEPARATE_INIT, for a language without C's initializers or a program
 * that wants the library's defaults: sets the first `size` bytes of *x to the defaults
 * and its size to `size`. Pass sizeof *x, the layout the program was built with.
 * GP_ERR_INVALID_ARG for NULL or a size that covers no field or exceeds this library's. */
GP_API gp_status gp_separate_config_init(gp_separate_config *x, size_t size);

/**
 * What a separation did: the transform's parameters (so a chart printed to measure a gamut can
 * go through the same path) and what the coverage limit changed. Filled by gp_separate_*.
 */
typedef struct gp_separation_info {
    size_t size; /**< sizeof(gp_separation_info), set by GP_SEPARATION_INFO_INIT: the library
                      fills the fields it covers */
    gp_separate_format format;
    char ink_profile[512];       /**< path, or "*sRGB" for the built-in */
    char ink_description[256];   /**< the profile's description tag */
    char press_profile[512];     /**< path */
    char press_description[256]; /**< the profile's description tag */
    int press_is_default;        /**< 1: the Ghostscript stand-in */
    char press_profile_id[33];   /**< MD5 of the press profile (ICC profile ID), hex */
    int intent;
    int black_point_compensation;
    double tac_detected_percent; /**< cmsDetectTAC of the press profile */
    double tac_percent;          /**< the limit applied */
    uint64_t pixels;             /**< pixels separated */
    uint64_t pixels_limited;     /**< pixels whose coverage the limit reduced */
    double max_coverage_percent; /**< the highest C+M+Y+K written */
    int bits;
    int32_t width, height; /**< the image, in pixels (bleed excluded) */
    double dpi;
    double width_mm, height_mm; /**< the trimmed print */
    double bleed_mm;
    char white_name[64]; /**< the spot colorant as written ("CL 4713 SILVER" with silver) */
    double white_alternate[4];
    int silver;
    gp_separate_tiff_form tiff_form;
    char condition[256];
    char document_id[64]; /**< PDF: xmpMM:DocumentID, "uuid:..." */
    /** The press profile's table Little CMS used: "B2A1" (the intent's own), "B2A0" (the
     * perceptual table, for a profile without the intent's: a note says so), "B2D1" ... */
    char press_table[8];
    char ink_table[8];        /**< the same for the ink profile ("A2B0", ...; "matrix") */
    int condition_registered; /**< PDF: 1 if `condition` is a characterization in the ICC's
                                   registry (FOGRA39, GRACoL2013, ...): RegistryName written */
    char proof[512];    /**< the proof PNG's path (gp_separate_config.proof); "" without one */
    int proof_intent;   /**< the intent of the proof's transform: 1, or 3 under an absolute
                             separation (no black-point compensation) */
    double proof_metal; /**< the bare metal's reflectance in the proof, linear, relative to the
                             white's (0.2) */
    double slug_mm;     /**< PDF: the slug's height below the bleed (GP_SEPARATE_SLUG_MM); 0:
                             none */
} gp_separation_info;

#define GP_SEPARATION_INFO_INIT                                                                    \
    {                                                                                              \
        .size = sizeof(gp_separation_info)                                                         \
    }

/** The versioned form of GP_SEPARATION_INFO_INIT: sets the first `size` bytes of *x to the
 * defaults and its size to `size`; pass sizeof *x. GP_ERR_INVALID_ARG for NULL or a size
 * that covers no field or exceeds this library's. */
GP_API gp_status gp_separation_info_init(gp_separation_info *x, size_t size);

/**
 * Separates an ink map file (a TIFF of 8- or 16-bit r, g, b, white samples, as gp_inkmap_write
 * and `glossprint print` write it) into `out_path`, reading it strip by strip. A map without a
 * white sample, a profile that is not RGB (ink) or CMYK (press), or a broken ICC file fails with
 * GP_ERR_BAD_INPUT or GP_ERR_UNSUPPORTED naming the file; so does a TIFF that is not RGB (a
 * CMYK TIFF), and a profile whose tags lie outside it or whose description cannot be read.
 * Before anything is written, a PDF page past 14,400 units (200 inches) a side, bleed included
 * (ISO 32000-1, Annex C), fails with GP_ERR_INVALID_ARG, and plates, bleed included, past the
 * context's width, height or pixel limits with GP_ERR_LIMIT. The output is written atomically,
 * so a failed call leaves no file. `config` may be NULL for the defaults. `info` may be NULL;
 * otherwise it is initialized with GP_SEPARATION_INFO_INIT and gets the fields its size covers.
 * Errors: GP_ERR_INVALID_ARG, GP_ERR_IO, GP_ERR_BAD_INPUT, GP_ERR_UNSUPPORTED, GP_ERR_LIMIT,
 * GP_ERR_NOMEM.
 */
GP_API gp_status gp_separate_file(gp_ctx *ctx, const char *inks_path, const char *out_path,
                                  const gp_separate_config *config, gp_separation_info *info);
/** As gp_separate_file, from an ink map in memory (borrowed for the call). */
GP_API gp_status gp_separate_inkmap(gp_ctx *ctx, const gp_inkmap *inkmap, const char *out_path,
                                    const gp_separate_config *config, gp_separation_info *info);

/**
 * A separation fed with the ink map's rows as they are made, so that a caller that produces the
 * map strip by strip never holds all of it: open, write every row top to bottom in strips of
 * any height, close. gp_separate_file and gp_separate_inkmap are this writer's users, and the
 * file it writes is the one they write for the same rows (the same bytes, apart from the PDF's
 * dates and ids, which differ on every run). Nothing in the separation needs the whole map:
 * each pixel is converted and limited on its own, the counts of `info` are sums and maxima over
 * the rows, and the PDF's bottom bleed repeats the last row, which the writer keeps. Not
 * thread-safe: one thread uses a writer at a time (its conversion runs on the context's
 * threads).
 */
typedef struct gp_separation_writer gp_separation_writer;

/**
 * Starts the shop's file at `out_path` for an ink map of `width` x `height` pixels: checks the
 * configuration and the size against the context's limits, opens the profiles and the
 * transform, and creates the output under a temporary name beside `out_path` (the PDF's header
 * objects and the TIFF's tags are written now). `config` may be NULL for the defaults; it and
 * its strings are borrowed for this call only; `out_path` is copied. Errors as
 * gp_separate_inkmap (GP_ERR_INVALID_ARG, GP_ERR_IO, GP_ERR_BAD_INPUT, GP_ERR_UNSUPPORTED,
 * GP_ERR_LIMIT, GP_ERR_NOMEM); on failure `*out` is NULL and no file is left. Owned: end it with
 * gp_separation_writer_close.
 */
GP_API gp_status gp_separation_writer_open(gp_ctx *ctx, const char *out_path, int32_t width,
                                           int32_t height, const gp_separate_config *config,
                                           gp_separation_writer **out);
/**
 * Separates and writes the next `rows` rows of `inks`: rows * width pixels of four 8-bit
 * samples r, g, b, white (the layout of gp_inkmap_data), borrowed for the call (copied where
 * kept); 0 rows is a no-op (`inks` may then be NULL). Rows are converted 64 at a time: rows
 * given in shorter strips are gathered (copied) until 64 are there or the map is complete, so
 * that a strip of one row keeps the threads as busy as a long one, and the error of writing
 * such rows may come from a later call. Reports progress (stage "separate", rows written of
 * the height) and honours its cancellation. More rows than the map has left fail with
 * GP_ERR_INVALID_ARG. After a failure the writer keeps it: later writes return it again
 * without writing, and close removes the file. Errors: GP_ERR_INVALID_ARG, GP_ERR_IO,
 * GP_ERR_NOMEM, GP_ERR_CANCELLED.
 */
GP_API gp_status gp_separation_writer_write(gp_separation_writer *w, int32_t rows,
                                            const uint8_t *inks);
/**
 * Ends the separation and frees `w` (NULL: nothing to do, GP_OK). With `commit` non-zero, once
 * every row was written and no write failed, finishes the file and puts it in place atomically
 * (or holds it, while the context holds outputs, for gp_ctx_commit_outputs) and fills `info`
 * (may be NULL). Otherwise, or if finishing fails, the temporary file is removed, nothing
 * appears at the output's path and `info` is untouched; a commit before the last row fails
 * with GP_ERR_INVALID_ARG, one after a failed write returns that write's status. With `commit`
 * 0 the call returns GP_OK. Errors: GP_ERR_INVALID_ARG, GP_ERR_IO, GP_ERR_LIMIT, GP_ERR_NOMEM,
 * or a failed write's status.
 */
GP_API gp_status gp_separation_writer_close(gp_separation_writer *w, int commit,
                                            gp_separation_info *info);
/**
 * Writes `info` as a JSON object to `path`, atomically: the transform's parameters (profiles,
 * intent, black-point compensation), the coverage limit and what it changed, the job's
 * geometry, and the SHA-256 of the job at `job_path` ("job_sha256") and of its proof
 * ("proof.sha256") as this context leaves them (held, or in place; a held FIFO or standard
 * output: the bytes it will be given; none for one already written), so that a reader can tell
 * a job and a report of two runs apart. Errors:
 * GP_ERR_INVALID_ARG, GP_ERR_IO, GP_ERR_NOMEM.
 */
GP_API gp_status gp_separation_info_write(gp_ctx *ctx, const gp_separation_info *info,
                                          const char *source_path, const char *job_path,
                                          const char *path);

#ifdef __cplusplus
}
#endif

#endif /* GLOSSPRINT_SEPARATE_H */
