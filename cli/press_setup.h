/* SPDX-License-Identifier: MIT */
/* The press a print or an evaluation is made for (gamut, viewing, appearance table) and the
 * report JSON that names it. */
#ifndef GP_CLI_PRESS_SETUP_H
#define GP_CLI_PRESS_SETUP_H

#include "cli.h"

/* The press a print or an evaluation is made for: the gamut, the viewing and its appearance
 * table, and the absolute paths by which the report names the gamut and the probe (so that
 * render and report find them from any folder). */
typedef struct cli_press {
    char *gamut_abs, *probe_abs; /* owned */
    gp_gamut *gamut;
    gp_viewing *viewing;
    gp_appearance *appearance;
} cli_press;

/* Empties `press` and takes the absolute paths of the gamut (NULL: the virtual press) and of
 * the viewing's probe, which then names the absolute one. */
void cli_press_paths(cli_press *press, const char *gamut_path, gp_viewing_config *viewing);

/* Loads the gamut (the virtual press, 16 levels, without one), fits the viewing's start to it
 * and creates the viewing; the appearance table is the caller's next step. */
gp_status cli_press_open(gp_ctx *ctx, cli_press *press, const char *gamut_path,
                         gp_viewing_config *viewing);

/* The press seen at the viewing `config` instead (a print's frames moved to where it shows
 * them): its viewing replaced, its appearance table (the old frames') dropped. */
gp_status cli_press_view_at(gp_ctx *ctx, cli_press *press, const gp_viewing_config *config);

/* Writes the report JSON of `sol` to `path` ("-": standard output): the input by its absolute
 * path, the gamut, the viewing, the ink map's path and the seconds spent reading and on the
 * appearance table. */
gp_status cli_press_report(gp_ctx *ctx, const cli_press *press, const char *path, const char *input,
                           const char *gamut_path, const char *inkmap_path, double read_s,
                           double appearance_s, const gp_solution *sol);

/* Frees what `press` holds; an empty one is a no-op. */
void cli_press_close(cli_press *press);

#endif /* GP_CLI_PRESS_SETUP_H */
