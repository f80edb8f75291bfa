/* SPDX-License-Identifier: MIT */
/* What the subcommands of the glossprint command share. */
#ifndef GP_CLI_H
#define GP_CLI_H

#include "glossprint.h"

#include <stdbool.h>
#include <stdio.h>

/* Exit codes (docs/design.md, "Interfaces"): 0 success, 1 usage error, 2 bad input, 3 I/O or
 * resource failure. */
enum { CLI_OK = 0, CLI_USAGE = 1, CLI_BAD_INPUT = 2, CLI_IO = 3 };

/* Each subcommand: argv[0] is the subcommand's name. Returns the exit code. */
int cmd_info(int argc, char **argv);
int cmd_convert(int argc, char **argv);
int cmd_gamut(int argc, char **argv);
int cmd_print(int argc, char **argv);
int cmd_eval(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_report(int argc, char **argv);
int cmd_separate(int argc, char **argv);
int cmd_chart(int argc, char **argv);
int cmd_fit(int argc, char **argv);

/* Options every subcommand shares. */
typedef struct cli_common {
    bool quiet;       /* --quiet: no warnings, notes or progress */
    int threads;      /* --threads N; 0: default */
    bool adapt_white; /* --adapt-white: Bradford from a file's white to D65 */
} cli_common;

/* A context whose messages go to stderr as "glossprint: ..." lines (warnings and notes unless
 * quiet) and whose progress shows a bar when stderr is a terminal. It holds its outputs until
 * cli_finish, tracks its temporaries for the signal handlers, refuses to overwrite its inputs
 * and runs on as many threads as could be started. NULL on failure (reported). */
gp_ctx *cli_ctx_create(const cli_common *common);
/* Ends a run: with rc CLI_OK, puts every held output in place (an error is printed and its
 * exit code returned); otherwise removes them and returns rc. */
int cli_finish(gp_ctx *ctx, int rc);
/* The report JSON beside an output (INKS.tif -> INKS.json); NULL for standard output, a device
 * or a FIFO, or when out of memory. Owned: free. */
char *cli_report_beside(const char *output);
/* Where a report JSON goes: `given` (--report), else beside `output` (cli_report_beside), which
 * *owned then holds (free; NULL otherwise). NULL if neither. */
const char *cli_report_path(const char *given, const char *output, char **owned);
/* Prints "glossprint: message" (a warning or note outside the library). */
void cli_note(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* One line on stderr, formatted, its control bytes written as \xHH (a file name may hold an
 * ESC or a newline), and a newline. */
void cli_line(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* The library's temp callback: records the temporaries that exist (signals.c). */
void cli_temp_event(void *user, const char *path, int created);
/* Starts the command again with glibc's malloc asking for transparent huge pages (huge_pages.c),
 * once; returns where that cannot or should not be done. */
void cli_huge_pages(char **argv);
/* Installs the handlers that remove the temporaries on SIGINT, SIGTERM and SIGHUP, and makes a
 * closed pipe a write error (EPIPE) instead of a silent death by SIGPIPE. Called first, on the
 * thread that will run the library: a fatal signal is handled there. */
void cli_signals_install(void);
/* Starts `requested` threads (0: OpenMP's default) as far as the system allows, warns unless
 * quiet when fewer could be started, and returns how many to use (threads.c). */
int cli_threads_start(int requested, bool quiet);
/* The exit code for a library status (the one place the mapping lives). */
int cli_exit_code(gp_status status);
/* Parses a shared option at argv[*i] (--quiet/-q, --threads N, --adapt-white) into `common`: 1 if
 * it was one
 * (*i moved past its value), 0 if not, -1 on a usage error already printed for `cmd`. */
int cli_common_option(cli_common *common, const char *cmd, int argc, char **argv, int *i);
/* A command's --help: its own text, then the viewing options' (viewing_opts.h) when it takes
 * them. */
typedef struct cli_help {
    const char *text;
    bool viewing;
} cli_help;
/* Prints a command's help to fp. */
void cli_help_print(const cli_help *help, FILE *fp);
/*
 * Every command parses its arguments the same way: one loop over argv (cli_parse_args; info's
 * and convert's, which share no option groups, are their own), each argument tried against the
 * shared options (viewing_opts.h, render_setup.h), then against the command's own, and last
 * against what all commands share, cli_shared_arg: --help/-h (prints `help`, returns CLI_OK),
 * --quiet/--threads/--adapt-white (cli_common_option), an unknown option (a usage error), and a
 * positional argument, which goes into the first empty one of pos[0..npos) ("unexpected
 * argument" once all are full). Returns -1 to go on, else the exit code.
 */
int cli_shared_arg(const char *cmd, int argc, char **argv, int *i, cli_common *common,
                   const cli_help *help, const char **pos, int npos);
/* The value of the option at argv[*i] into *out, *i moved past it; -1 to go on, or CLI_USAGE
 * after "OPTION needs a `what`" when the value is missing or empty. */
int cli_option_value(const char *cmd, int argc, char **argv, int *i, const char *what,
                     const char **out);

/* How a command's arguments are parsed, for cli_parse_args. */
typedef struct cli_args {
    const char *cmd;
    /* The shared options tried first: render and report's (render_setup.h, which records the
     * viewing options; the ink map is then required), else the viewing options into `viewing`;
     * NULL: none. */
    struct cli_setup_args *setup;
    gp_viewing_config *viewing;
    /* The rest of argv[*i]: the command's own options, then cli_shared_arg. Returns -1 to go on
     * (*i moved past a value) or the exit code. */
    int (*own)(void *own_args, int argc, char **argv, int *i);
    void *own_args;
} cli_args;
/* The one argument loop of the commands, over argv[first..argc). Returns -1 to go on, else
 * the exit code. */
int cli_parse_args(const cli_args *spec, int argc, char **argv, int first);
/* Prints the context's last error as one line and returns the status's exit code. */
int cli_fail(gp_ctx *ctx, gp_status status);
/* A monotonic clock in seconds, for the timings of reports. */
double cli_seconds(void);
/* Prints "glossprint CMD: message" and a hint to use --help; returns CLI_USAGE. */
int cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Prints "glossprint: message" for an error outside the library and returns `code`. */
int cli_error(int code, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Parses a whole string as a finite number in [lo, hi]; false if it is not one. */
bool cli_parse_double(const char *s, double lo, double hi, double *out);
/* Parses a whole string as an integer in [lo, hi]; false if it is not one. */
bool cli_parse_int(const char *s, long lo, long hi, long *out);
/* The first of n inputs (NULL entries skipped) that writing `output` would overwrite: the same
 * existing file, or the same path; NULL if none or if `output` is "-". */
const char *cli_overwritten_input(const char *output, const char *const *inputs, int n);
/* The absolute path of an existing file (its copy if it cannot be resolved); NULL for "-" or
 * out of memory. Owned: free. */
char *cli_absolute(const char *path);
/* Writes `s` as a JSON string literal, escaped. */
void cli_json_string(FILE *fp, const char *s);
/* True if a and b name the same existing file (so an output would overwrite an input). */
bool cli_same_file(const char *a, const char *b);

/* ---- what print and eval share ---- */

/* Rows [y0, y0 + rows) of a gp_image_reader and of a gp_image in memory (gp_read_rows_fn), and
 * of a gp_inkmap_reader (gp_read_inks_fn); `user` is the reader or the image. */
gp_status cli_reader_rows(void *reader, int32_t y0, int32_t rows, float *rgb);
gp_status cli_image_rows(void *image, int32_t y0, int32_t rows, float *rgb);
gp_status cli_ink_rows(void *reader, int32_t y0, int32_t rows, uint8_t *inks);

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
/* Writes the report JSON of `sol` to `path` ("-": standard output): the input by its absolute
 * path, the gamut, the viewing, the ink map's path and the seconds spent reading and on the
 * appearance table. */
gp_status cli_press_report(gp_ctx *ctx, const cli_press *press, const char *path, const char *input,
                           const char *gamut_path, const char *inkmap_path, double read_s,
                           double appearance_s, const gp_solution *sol);
/* Frees what `press` holds; an empty one is a no-op. */
void cli_press_close(cli_press *press);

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

/* The most a line on a written job takes (cli_separate_end). */
#define CLI_DONE_LINE 1024

/* Separates an ink map just written to `inks_path` into `job_path` (.pdf or .tif) with the
 * defaults of `glossprint separate` at `dpi` (0: its default), and its report beside it (print
 * --separate, chart --separate): the three
 * calls below with the whole map as one strip. Returns the exit code; errors are printed, the
 * line on what was written is not (the caller's commit comes first). */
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
 * NULL (borrowed for the call). `inks_path` and `job_path` are borrowed until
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

#endif /* GP_CLI_H */
