/* SPDX-License-Identifier: MIT */
/*
 * What render and report share (cli/render_setup.c): the ink map, the print's report JSON (its
 * viewing, gamut, exposures and input as defaults), the gamut, the viewing and its appearance
 * table, and the HDR image at the ink map's size.
 */
#ifndef GP_CLI_RENDER_SETUP_H
#define GP_CLI_RENDER_SETUP_H

#include "cli.h"

/* Viewing options given on the command line, kept as argv positions so that they can be
 * applied over the report JSON's viewing once it is read. */
#define CLI_SETUP_MAX_VIEWING_ARGS 64

/* The command line's choices. */
typedef struct cli_setup_args {
    const char *inkmap;    /* INKS.tif */
    const char *json;      /* --json; NULL: INKS.json beside the ink map, if it exists */
    const char *gamut;     /* --gamut; NULL: the JSON's, or the virtual press with 16 levels */
    const char *hdr;       /* --hdr or --side-by-side; NULL: none (report: the JSON's input) */
    const char *exposures; /* --exposures; NULL: the JSON's */
    bool resize;           /* --resize: scale the image to the ink map */
    bool stream_inkmap;    /* open the ink map for reading in strips instead of reading it */
    int viewing_argc;
    int viewing_argi[CLI_SETUP_MAX_VIEWING_ARGS];
} cli_setup_args;

/* Everything loaded; free with cli_setup_free. */
typedef struct cli_setup {
    gp_ctx *ctx;              /* the context it was loaded with (json_text is its memory) */
    gp_inkmap *inkmap;        /* NULL with stream_inkmap */
    gp_inkmap_reader *reader; /* with stream_inkmap, else NULL */
    int32_t width, height;    /* the ink map's */
    gp_gamut *gamut;
    char gamut_name[1200];
    gp_viewing_config viewing_config;
    gp_viewing *viewing;
    gp_appearance *appearance;
    char *json_path; /* the report JSON read, or NULL */
    char *json_text; /* its text, or NULL */
    char *hdr_path;  /* the image read, or NULL */
    gp_image *hdr;   /* at the ink map's size, or NULL */
    double key;      /* the image's key */
    double exposures[GP_MAX_FRAMES];
    bool have_exposures;
    double initial[GP_MAX_FRAMES];
    bool have_initial;
    gp_init_rule init_rule;
    double init_percentile;
    char *probe_path; /* the JSON's probe, owned */
} cli_setup;

/*
 * Handles a viewing option at argv[*i] (recording it) or one of --json, --gamut, --exposures,
 * --resize. Returns 1 if handled (and moves *i past its value), 0 if not one of these,
 * -1 after a usage error.
 */
int cli_setup_parse(cli_setup_args *a, const char *cmd, int argc, char **argv, int *i);
/* The input named on the command line (the ink map, the image, the JSON, the gamut, the
 * exposures) that writing `output` would overwrite, or NULL (cli_overwritten_input). */
const char *cli_setup_overwritten(const cli_setup_args *a, const char *output);

/*
 * Loads everything for `cmd` with the context `ctx`: `want_hdr_default` takes the JSON's input
 * when no image was named. Returns an exit code (CLI_OK or the failure, already printed).
 */
int cli_setup_load(gp_ctx *ctx, const char *cmd, const cli_setup_args *a, int argc, char **argv,
                   bool want_hdr_default, cli_setup *s);
/*
 * What render and report start with: a context (cli_ctx_create) whose messages without a file
 * of their own name the ink map, and cli_setup_load. NULL with *rc the exit code (printed) on
 * failure; the caller destroys the context after cli_setup_free.
 */
gp_ctx *cli_setup_open(const char *cmd, const cli_common *common, const cli_setup_args *a, int argc,
                       char **argv, bool want_hdr_default, cli_setup *s, int *rc);
void cli_setup_free(cli_setup *s);

/* The exposure of the target at any half angle: linear between the viewing's frames. */
double cli_setup_exposure_at(const cli_setup *s, double half_angle_deg);

#endif /* GP_CLI_RENDER_SETUP_H */
