/* SPDX-License-Identifier: MIT */
/*
 * Viewing conditions (Dong 2012, Sec. 3.2) and the appearance table: how every gamut sample
 * looks in every frame. Included by glossprint.h; do not include on its own.
 */
#ifndef GLOSSPRINT_VIEWING_H
#define GLOSSPRINT_VIEWING_H

#ifdef __cplusplus
extern "C" {
#endif

/** How the frames sweep: the light moves (print fixed) or the print turns (light fixed). */
typedef enum gp_scenario { GP_SCENARIO_LIGHT = 0, GP_SCENARIO_TILT = 1 } gp_scenario;

/**
 * How appearances are scaled into display units: what a viewer adapts to (docs/seen.md).
 * Whatever the scale, the display clips at 1 (glare): gp_render_frame, the report's viewer and
 * the measures all show min(appearance, 1).
 */
typedef enum gp_normalize {
    GP_NORMALIZE_GLOBAL = 0, /**< by the largest value of any sample, frame and channel (the
                                  paper's: one fixed camera exposure for every frame) */
    GP_NORMALIZE_FRAME = 1,  /**< by the largest value of any sample and channel per frame */
    GP_NORMALIZE_WHITE = 2   /**< per frame by the luminance of the gamut's white (the sample
                                  with the most white ink and no colour ink): the viewer adapts
                                  to the print's white, and brighter inks (the metal near the
                                  mirror) clip as glare. The default. */
} gp_normalize;

/** "global", "frame" or "white"; NULL for any other value. Borrowed (static). */
GP_API const char *gp_normalize_name(gp_normalize normalize);
/** The normalization named `name` ("global", "frame", "white") into *out; 0 if none is. */
GP_API int gp_normalize_parse(const char *name, gp_normalize *out);

/** The most frames a viewing may have (gp_viewing_config.frames): arrays of per-frame values,
 * such as the exposures gp_report_read_exposures reads, need no more. */
#define GP_MAX_FRAMES 256

/**
 * A viewing. Angles are signed polar angles in degrees in the plane of light, view and normal,
 * from the print's normal, positive on the viewer's side. Initialize with GP_VIEWING_INIT.
 */
typedef struct gp_viewing_config {
    size_t size;               /**< sizeof(gp_viewing_config) */
    gp_scenario scenario;      /**< default GP_SCENARIO_LIGHT */
    int frames;                /**< T, 1..GP_MAX_FRAMES; default 20 */
    double view_angle_deg;     /**< light: the view's angle; default 45 */
    double separation_deg;     /**< tilt: angle between light and view; default 45 */
    double half_angle_min_deg; /**< first frame's half angle; default 0 */
    double half_angle_max_deg; /**< last frame's half angle; default 45 */
    double light_rgb[3];       /**< directional light's irradiance E (perpendicular to the
                                    light), per channel, >= 0; default white (1, 1, 1) */
    double ambient_ratio;      /**< ambient radiance L / irradiance E; default 0.01 */
    double ambient_rgb[3];     /**< ambient colour; default white */
    const char *probe_path;    /**< a lat-long HDR light probe as the ambient; NULL: none.
                                    It replaces the uniform ambient: scaled so that its mean
                                    luminance over the sphere is ambient_ratio, times
                                    ambient_rgb per channel. Its top row is the zenith, the
                                    print's normal before it turns; its centre column looks
                                    toward the viewer's side; it is piecewise constant over
                                    its pixels. It is fixed in the room: in the tilt scenario
                                    the print turns under it, so relative to the print it
                                    turns by the frame's half angle. */
    double probe_rotate_deg;   /**< the probe's azimuth offset in degrees (turns the probe
                                    about the zenith) */
    gp_normalize normalize;    /**< default GP_NORMALIZE_WHITE */
    int half_angle_min_auto;   /**< 1 (default): gp_viewing_fit_gamut may move the first frame
                                    to where the gamut first shows contrast; 0: the given
                                    half_angle_min_deg stands. gp_viewing_create ignores it. */
    int half_angles_auto;      /**< 1 (default): gp_viewing_fit_gamut places the frames where
                                    the gamut changes (docs/seen.md, "Frames where the press
                                    changes"): from the first frame (above) to where 60% of the
                                    gamut's change is done, at most half_angle_max_deg, each
                                    frame an equal share of the change; it fills
                                    half_angles_deg. 0:
                                    frames evenly spaced from half_angle_min_deg to
                                    half_angle_max_deg, or the given list. gp_viewing_create
                                    ignores it. */
    int half_angles_listed;    /**< 1: the frames are at half_angles_deg[0 .. frames), which
                                    must strictly rise; half_angle_min_deg and
                                    half_angle_max_deg are then taken from its ends */
    double half_angles_deg[GP_MAX_FRAMES]; /**< the frames' half angles, when listed */
    double press_changes_from_deg;         /**< set by gp_viewing_fit_gamut: the half angles between
                                                which the gamut's appearance changes (past the glare
                                                near the mirror, up to where 97% of its change is
                                                done), where a print can sweep; 0 and 0 when not
                                                fitted. Informational: gp_viewing_create ignores them */
    double press_changes_to_deg;
    int frames_where_shown;      /**< 1: the listed frames are where a print shows its schedule,
                                      moved there after its inks were chosen (gp_viewing_where_shown,
                                      a print with gp_optimize_config.move_frames). Informational:
                                      gp_viewing_create ignores it */
    double shown_reach_stops[2]; /**< with frames_where_shown, set by a print with
                                      gp_optimize_config.move_frames: the brightest and the
                                      darkest exposure its sweep shows (measured from the
                                      sweep's start until it shows the schedule's last
                                      exposure or past it). Informational */
} gp_viewing_config;

#define GP_VIEWING_INIT                                                                            \
    {                                                                                              \
        .size = sizeof(gp_viewing_config), .scenario = GP_SCENARIO_LIGHT, .frames = 20,            \
        .view_angle_deg = 45.0, .separation_deg = 45.0, .half_angle_max_deg = 45.0,                \
        .light_rgb = {1, 1, 1}, .ambient_ratio = 0.01, .ambient_rgb = {1, 1, 1},                   \
        .normalize = GP_NORMALIZE_WHITE, .half_angle_min_auto = 1, .half_angles_auto = 1           \
    }

/** The versioned form of GP_VIEWING_INIT, for a language without C's initializers or a program
 * that wants the library's defaults: sets the first `size` bytes of *x to the defaults
 * and its size to `size`. Pass sizeof *x, the layout the program was built with.
 * GP_ERR_INVALID_ARG for NULL or a size that covers no field or exceeds this library's. */
GP_API gp_status gp_viewing_config_init(gp_viewing_config *x, size_t size);

typedef struct gp_viewing gp_viewing;

/**
 * Fits a viewing to a gamut (docs/seen.md): when config->half_angle_min_auto is set, moves
 * half_angle_min_deg up to the first half angle (in steps of 0.25 degrees, below
 * half_angle_max_deg) at which the gamut's darkest sample, seen as gp_normalize WHITE does, is at
 * most 1/7 of the white (4.5 degrees for the virtual press). Nearer the mirror every ink glares
 * brighter than the white (the colour inks' surface reflection follows the metal's sharp lobe), so
 * no frame there can show an image. Leaves it as it is when the gamut has contrast from the start
 * or never. Then, unless half_angles_listed is set, sets press_changes_from_deg and
 * press_changes_to_deg: from the first frame's half angle to the one by which 97% of the gamut's
 * change up to half_angle_max_deg is done, the change of a step being the mean absolute change, in
 * stops, of the samples' display luminances (relative to the white, clipped at 1 and at 1/256).
 * When half_angles_auto is also set, lists the frames from the first frame's half angle to the one
 * by which 60% of that change is done (past it a print's frames stop following its schedule),
 * each step an equal share of the change (half_angles_listed, half_angles_deg, and the ends in
 * half_angle_min_deg and half_angle_max_deg). Errors: GP_ERR_INVALID_ARG (a viewing
 * gp_viewing_create refuses), GP_ERR_NOMEM.
 */
GP_API gp_status gp_viewing_fit_gamut(gp_ctx *ctx, gp_viewing_config *config,
                                      const gp_gamut *gamut);

/**
 * Validates a viewing and loads its probe. Settings that make no sense are GP_ERR_INVALID_ARG
 * naming the setting and the frame (a light below the horizon in frame 7, T = 0, ...); a probe
 * that cannot be read or is not 2:1 is that error of the image layer or GP_ERR_BAD_INPUT.
 * `config` is copied (the probe path too). Owned: gp_viewing_destroy.
 */
GP_API gp_status gp_viewing_create(gp_ctx *ctx, const gp_viewing_config *config, gp_viewing **out);
GP_API void gp_viewing_destroy(gp_viewing *viewing);
/** The configuration (probe_path points at the viewing's own copy). Borrowed. */
GP_API const gp_viewing_config *gp_viewing_get_config(const gp_viewing *viewing);
GP_API int gp_viewing_frames(const gp_viewing *viewing);
/** Frame t's half angle in degrees. */
GP_API double gp_viewing_half_angle_deg(const gp_viewing *viewing, int t);
/** Frame t's light and view polar angles in the print's frame, in degrees. */
GP_API void gp_viewing_angles_deg(const gp_viewing *viewing, int t, double *theta_light,
                                  double *theta_view);

/**
 * The sweep a print is seen through (docs/seen.md, "Sampled where it shows them"): `viewing`'s
 * configuration with its frames replaced by half angles 1/8 degree apart, from 1 degree before
 * its lowest frame's half angle (not across 0, the mirror direction, from frames at 0 or above;
 * not beyond 89 degrees either way) to 3 degrees after its highest, at most
 * GP_MAX_FRAMES of them, listed; and one exposure per swept frame in `swept_exposures`
 * (GP_MAX_FRAMES of room), evenly from the end of `exposures` (the print's schedule, one per
 * frame of `viewing`) that its first frame has to the other end. Measure the print under the
 * sweep at those exposures (gp_evaluate, gp_metrics_compute) to see what it shows at every
 * angle between its frames: the exposures set only the range of the candidates searched, not
 * what is found. Errors: GP_ERR_INVALID_ARG.
 */
GP_API gp_status gp_viewing_sweep_config(gp_ctx *ctx, const gp_viewing *viewing,
                                         const double *exposures, gp_viewing_config *swept,
                                         double *swept_exposures);

/**
 * Moves a print's frames to where its sweep shows their exposures. `swept` is a listed
 * viewing (gp_viewing_sweep_config), `shown` and `shown_ssim` what the print shows in each of
 * its frames (gp_seen's shown_exposure_per_frame and shown_ssim_per_frame; an SSIM of 0 or
 * less: nothing shown there), `exposures` the print's schedule of `frames` frames. The sweep is
 * followed from its first frame up to where it shows its lowest exposure (its highest, for a
 * rising schedule); frame t goes to the first half angle from frame t - 1's on at which the
 * sweep passes exposures[t] (linear between the swept frames), a frame brighter than the sweep
 * ever shows to its start and one darker to where it shows its darkest. Consecutive frames stay
 * at least 0.001 degree apart. The ink map is not changed: measured at the moved frames, a print
 * that is one picture still shows one exposure. Writes the moved frames into `config` (listed,
 * half_angles_auto and half_angle_min_auto cleared, frames set); its other settings are the
 * caller's. Errors: GP_ERR_INVALID_ARG, GP_ERR_BAD_INPUT (the print shows no exposure in any
 * swept frame).
 */
GP_API gp_status gp_viewing_where_shown(gp_ctx *ctx, const gp_viewing_config *swept,
                                        const double *shown, const double *shown_ssim,
                                        const double *exposures, int frames,
                                        gp_viewing_config *config);

/** The appearance of every gamut sample in every frame of a viewing. */
typedef struct gp_appearance gp_appearance;

/**
 * Computes the appearance table A[k][t][ch] (normalized, see gp_normalize) in the separable
 * form I = rho_d D(t) + rho_s S(alpha, t): per frame, the directional light gives
 * E cos(theta_l) brdf(l, v); the ambient gives rho_d D(t) / pi + rho_s S(alpha, t), with D and
 * S integrated once per frame (S on a table over log(alpha), interpolated). Errors:
 * GP_ERR_INVALID_ARG (a roughness <= 0; no sample reflects any light in some frame, so nothing
 * can be normalized), GP_ERR_NOMEM. Owned: gp_appearance_destroy. Neither `gamut` nor
 * `viewing` needs to outlive the result.
 */
GP_API gp_status gp_appearance_compute(gp_ctx *ctx, const gp_gamut *gamut,
                                       const gp_viewing *viewing, gp_appearance **out);
GP_API void gp_appearance_destroy(gp_appearance *appearance);
GP_API size_t gp_appearance_samples(const gp_appearance *appearance);
GP_API int gp_appearance_frames(const gp_appearance *appearance);
/** The table: samples * frames * 3 floats, index (k * frames + t) * 3 + ch. Borrowed. */
GP_API const float *gp_appearance_table(const gp_appearance *appearance);
/** The divisor that normalized frame t (the same for every frame under GLOBAL). */
GP_API double gp_appearance_normalizer(const gp_appearance *appearance, int t);
/**
 * The normalized appearance of any BRDF under the table's viewing, frames * 3 floats into
 * `out` (index t * 3 + ch), with the same divisors as the table: a gamut sample gives its own
 * row back, and a BRDF brighter than the gamut gives values above 1 (nothing is clamped). A
 * roughness outside the table's range is integrated directly, not clamped; a channel with
 * roughness <= 0 is NaN. Reads the appearance only: safe from several threads at once.
 */
GP_API void gp_appearance_of_ward(const gp_appearance *appearance, const gp_ward *ward, float *out);
/**
 * Writes the appearance table as CSV, atomically ("-": standard output; docs/gamut-csv.md):
 * the header r,g,b,w,frame,half_angle_deg,R,G,B, then one row per gamut sample and frame, the
 * sample's inks, the frame's index and half angle, and its normalized appearance (9
 * significant digits). `appearance` must be computed from `gamut` under `viewing`.
 * Errors: GP_ERR_INVALID_ARG (NULL, or a table of another gamut or viewing), GP_ERR_IO.
 */
GP_API gp_status gp_appearance_save_csv(gp_ctx *ctx, const gp_gamut *gamut,
                                        const gp_viewing *viewing, const gp_appearance *appearance,
                                        const char *path);

#ifdef __cplusplus
}
#endif

#endif /* GLOSSPRINT_VIEWING_H */
