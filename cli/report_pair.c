/* SPDX-License-Identifier: MIT */
/* Whether a report JSON and an ink map were written by one run (the report records its map's
 * SHA-256). */
#include "report_pair.h"
#include "messages.h"
#include "paths.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int
cli_check_pair(gp_ctx *ctx, const char *inkmap, const char *json, const gp_report_info *info,
               bool beside)
{
    if (!info->inkmap_sha256[0] || strcmp(inkmap, "-") == 0)
        return CLI_OK; /* a report from before digests, or a map that cannot be read twice */
    if (!beside && !(info->inkmap_path && cli_same_file(info->inkmap_path, inkmap)))
        return CLI_OK; /* the report of another map, named on purpose */
    char sha[GP_SHA256_HEX_SIZE];
    if (gp_file_sha256(ctx, inkmap, sha) != GP_OK) {
        gp_ctx_clear_error(ctx);
        return CLI_OK; /* a FIFO or device: read once, by the command */
    }
    if (strcmp(sha, info->inkmap_sha256) == 0)
        return CLI_OK;
    return cli_error(CLI_BAD_INPUT,
                     "%s: describes another ink map than %s (its sha256 %.12s..., the map's "
                     "%.12s...): the two were not written by one run (print again, or name the "
                     "map's own report)",
                     json, inkmap, info->inkmap_sha256, sha);
}

int
cli_check_report_beside(gp_ctx *ctx, const char *inkmap)
{
    char *json = cli_report_beside(inkmap);
    struct stat sb;
    int rc = CLI_OK;
    if (json && stat(json, &sb) == 0 && S_ISREG(sb.st_mode)) {
        gp_report_info info = GP_REPORT_INFO_INIT;
        /* a file there that is no report of a print is not this command's business */
        if (gp_report_read(ctx, json, &info) == GP_OK)
            rc = cli_check_pair(ctx, inkmap, json, &info, true);
        else
            gp_ctx_clear_error(ctx);
        gp_report_info_clear(ctx, &info);
    }
    free(json);
    return rc;
}

void
cli_check_gamut_separation(gp_ctx *ctx, const char *inkmap, const gp_separate_config *job)
{
    char *json = cli_report_beside(inkmap);
    struct stat sb;
    if (json && stat(json, &sb) == 0 && S_ISREG(sb.st_mode)) {
        gp_report_info info = GP_REPORT_INFO_INIT;
        if (gp_report_read(ctx, json, &info) == GP_OK && info.gamut_path)
            (void)gp_fit_separation_check(ctx, info.gamut_path, job);
        gp_ctx_clear_error(ctx);
        gp_report_info_clear(ctx, &info);
    }
    free(json);
}
