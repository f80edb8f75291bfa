/* SPDX-License-Identifier: MIT */
/* Whether a report JSON and an ink map were written by one run (the report records its map's
 * SHA-256). */
#ifndef GP_CLI_REPORT_PAIR_H
#define GP_CLI_REPORT_PAIR_H

#include "cli.h"

/* Whether the report `json` (read into `info`) and the ink map `inkmap` belong together: a
 * report records its map's SHA-256, and one that describes this map (found beside it, or
 * naming the same file) with another digest is of another run (a SIGKILL or a crash between two
 * renames of a commit, or a file copied over one of them). CLI_OK, or CLI_BAD_INPUT printed. A
 * report without a digest, and a map read from a stream, pass. */
int cli_check_pair(gp_ctx *ctx, const char *inkmap, const char *json, const gp_report_info *info,
                   bool beside);

/* cli_check_pair for the report beside the ink map (INKS.json), if there is one that reads as
 * a report; for commands that do not otherwise read it (separate). */
int cli_check_report_beside(gp_ctx *ctx, const char *inkmap);

/* Warns (gp_fit_separation_check) when the gamut the report beside the ink map names was
 * measured on a chart separated with other settings than `job`; nothing without such a report
 * or gamut. */
void cli_check_gamut_separation(gp_ctx *ctx, const char *inkmap, const gp_separate_config *job);

#endif /* GP_CLI_REPORT_PAIR_H */
