/* SPDX-License-Identifier: MIT */
/* The press a print or an evaluation is made for (gamut, viewing, appearance table) and the
 * report JSON that names it. */
#include "press_setup.h"
#include "paths.h"

#include <stdlib.h>
#include <string.h>

void
cli_press_paths(cli_press *press, const char *gamut_path, gp_viewing_config *viewing)
{
    memset(press, 0, sizeof *press);
    press->probe_abs = viewing->probe_path ? cli_absolute(viewing->probe_path) : NULL;
    press->gamut_abs = gamut_path ? cli_absolute(gamut_path) : NULL;
    if (press->probe_abs)
        viewing->probe_path = press->probe_abs;
}

gp_status
cli_press_open(gp_ctx *ctx, cli_press *press, const char *gamut_path, gp_viewing_config *viewing)
{
    gp_status st = gamut_path ? gp_gamut_load(ctx, gamut_path, &press->gamut)
                              : gp_gamut_virtual(ctx, NULL, 16, &press->gamut);
    if (st == GP_OK)
        st = gp_viewing_fit_gamut(ctx, viewing, press->gamut);
    if (st == GP_OK)
        st = gp_viewing_create(ctx, viewing, &press->viewing);
    return st;
}

gp_status
cli_press_view_at(gp_ctx *ctx, cli_press *press, const gp_viewing_config *config)
{
    gp_viewing *viewing = NULL;
    gp_status st = gp_viewing_create(ctx, config, &viewing);
    if (st != GP_OK)
        return st;
    gp_viewing_destroy(press->viewing);
    press->viewing = viewing;
    /* the appearance table was the old frames' */
    gp_appearance_destroy(press->appearance);
    press->appearance = NULL;
    return GP_OK;
}

gp_status
cli_press_report(gp_ctx *ctx, const cli_press *press, const char *path, const char *input,
                 const char *gamut_path, const char *inkmap_path, double read_s,
                 double appearance_s, const gp_solution *sol)
{
    char *input_abs = cli_absolute(input);
    gp_report_source src = GP_REPORT_SOURCE_INIT;
    src.input_path = input_abs ? input_abs : input;
    src.gamut_path = press->gamut_abs ? press->gamut_abs : gamut_path;
    src.gamut = press->gamut;
    src.viewing = press->viewing;
    src.inkmap_path = inkmap_path;
    /* The digest of the map as this run leaves it (held, not yet committed); a map read from a
     * stream has none, and its report then records only the path. */
    char sha[GP_SHA256_HEX_SIZE];
    if (inkmap_path && gp_file_sha256(ctx, inkmap_path, sha) == GP_OK)
        src.inkmap_sha256 = sha;
    else
        gp_ctx_clear_error(ctx);
    src.read_s = read_s;
    src.appearance_s = appearance_s;
    gp_status st = gp_report_write(ctx, path, &src, sol);
    free(input_abs);
    return st;
}

void
cli_press_close(cli_press *press)
{
    gp_appearance_destroy(press->appearance);
    gp_viewing_destroy(press->viewing);
    gp_gamut_destroy(press->gamut);
    free(press->probe_abs);
    free(press->gamut_abs);
    memset(press, 0, sizeof *press);
}
