/* SPDX-License-Identifier: MIT */
/* `glossprint separate`, and the separation print --separate feeds strip by strip. */
#ifndef GP_CLI_CMD_SEPARATE_H
#define GP_CLI_CMD_SEPARATE_H

#include "cli.h"

/* The most a line on a written job takes (cli_separate_end). */
#define CLI_DONE_LINE 1024

/* Separates an ink map just written to `inks_path` into `job_path` (.pdf or .tif) with the
 * defaults of `glossprint separate` at `dpi` (0: its default), and its report beside it (chart
 * --separate): the three calls below with the whole map as one strip. Returns the exit code;
 * errors are printed, the line on what was written is not (the caller's commit comes first). */
int cli_separate_inkmap(gp_ctx *ctx, const gp_inkmap *inkmap, const char *inks_path,
                        const char *job_path, double dpi, bool quiet);

/* print --separate fed strip by strip, for a print that never holds its whole ink map: begin
 * once the map's size is known, rows for each strip top to bottom, end once. Each returns an
 * exit code and prints its own errors, once. The job and its report are outputs of the run,
 * held by the context like the ink map and committed by cli_finish. */
typedef struct cli_separation cli_separation;

/* The report beside a separation's job, named with the job's format so that JOB.pdf and
 * JOB.tif of one stem keep theirs apart: JOB.pdf -> JOB-pdf.json, JOB.tif -> JOB-tif.json
 * (malloc'd; NULL where cli_report_beside gives none). */
char *cli_job_report_beside(const char *job_path);

/* Checks that neither the job, its report nor its proof would overwrite the ink map (or each
 * other), and starts the job for a map of width x height, with a proof PNG at `proof` unless
 * NULL (borrowed for the call), at `dpi` (0: separate's default). `inks_path` and `job_path`
 * are borrowed until
 * cli_separate_end (the report names the ink map as its source). On CLI_OK *out is the job;
 * otherwise NULL. */
int cli_separate_begin(gp_ctx *ctx, const char *inks_path, const char *job_path, const char *proof,
                       int32_t width, int32_t height, double dpi, bool quiet, cli_separation **out);

/* Separates the next `rows` rows of the map (width * rows pixels of r, g, b, white; borrowed).
 * After a failure every later call returns the same code without printing it again. */
int cli_separate_rows(cli_separation *s, int32_t rows, const uint8_t *inks);

/* With `commit`: finishes the job (every row must have been given), writes its report and puts
 * in `done` the line that says what was written ("" when quiet), for the caller to print once
 * cli_finish has put the outputs in place; returns CLI_OK or the error's code. Without `commit`
 * (the run failed elsewhere) or after a failed strip: removes the job and returns CLI_OK, or
 * that strip's code. `done` is "" unless the job was written. Frees `s`; NULL is CLI_OK. */
int cli_separate_end(cli_separation *s, bool commit, char done[CLI_DONE_LINE]);

#endif /* GP_CLI_CMD_SEPARATE_H */
