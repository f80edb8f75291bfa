/* SPDX-License-Identifier: MIT */
/*
 * The gamut's CSV format (docs/gamut-csv.md): a header row naming the 13 columns in any order,
 * then one row per ink sample. Every defect is reported with its line number.
 */
#include "internal.h"
#include "appearance/gamut_csv.h"
#include "checked.h"
#include "core/atomic.h"
#include "core/input.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NCOL 13
#define FIELD_MAX 64

static const char *const column_names[NCOL] = {"r",       "g",       "b",      "w",    "rd_r",
                                               "rd_g",    "rd_b",    "rs_r",   "rs_g", "rs_b",
                                               "alpha_r", "alpha_g", "alpha_b"};

/* One parsed data row: its values in column order and its line, for messages. */
typedef struct csv_row {
    double v[NCOL];
    size_t line;
} csv_row;

/* The distinct values of one ink channel seen so far, kept sorted (at most 256 allowed). */
typedef struct level_set {
    int count;
    float value[257];
} level_set;

/* Cuts the next line out of the buffer; false at the end. Strips "\r". */
static bool
next_line(char **cursor, char *end, char **line, size_t *len)
{
    char *p = *cursor;
    if (p >= end)
        return false;
    char *nl = memchr(p, '\n', (size_t)(end - p));
    char *stop = nl ? nl : end;
    *line = p;
    *len = (size_t)(stop - p);
    if (*len > 0 && p[*len - 1] == '\r')
        (*len)--;
    *cursor = nl ? nl + 1 : end;
    return true;
}

static bool
blank(const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (s[i] != ' ' && s[i] != '\t')
            return false;
    return true;
}

/* Splits a line on commas into at most `max` fields, trimming blanks and one pair of quotes.
 * Returns the number of fields (max + 1 if there are more). Fields are copied, truncated to
 * FIELD_MAX - 1 characters (a longer field is no number anyway). */
static int
split(const char *s, size_t n, char fields[][FIELD_MAX], int max)
{
    int count = 0;
    size_t start = 0;
    for (size_t i = 0; i <= n; i++) {
        if (i < n && s[i] != ',')
            continue;
        if (count == max)
            return max + 1;
        size_t a = start, b = i;
        while (a < b && (s[a] == ' ' || s[a] == '\t'))
            a++;
        while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t'))
            b--;
        if (b - a >= 2 && s[a] == '"' && s[b - 1] == '"') {
            a++;
            b--;
        }
        size_t len = b - a < FIELD_MAX - 1 ? b - a : FIELD_MAX - 1;
        memcpy(fields[count], s + a, len);
        fields[count][len] = '\0';
        if (b - a >= FIELD_MAX - 1)
            fields[count][FIELD_MAX - 2] = '?'; /* too long to be a number; keep it invalid */
        count++;
        start = i + 1;
    }
    return count;
}

static bool
parse_number(const char *s, double *out)
{
    if (!*s)
        return false;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*end)
        return false;
    *out = v;
    return true;
}

/* Adds x to the set unless present; false if the set would exceed 256 values. */
static bool
level_add(level_set *set, float x)
{
    int lo = 0, hi = set->count;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (set->value[mid] < x)
            lo = mid + 1;
        else
            hi = mid;
    }
    if (lo < set->count && set->value[lo] == x)
        return true;
    if (set->count == 256)
        return false;
    memmove(set->value + lo + 1, set->value + lo, (size_t)(set->count - lo) * sizeof(float));
    set->value[lo] = x;
    set->count++;
    return true;
}

static int
level_index(const float *value, int n, float x)
{
    int lo = 0, hi = n - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (value[mid] < x)
            lo = mid + 1;
        else if (value[mid] > x)
            hi = mid - 1;
        else
            return mid;
    }
    return -1;
}

/* Reads the header: map[i] is the column of field i. */
static gp_status
parse_header(gp_ctx *ctx, const char *path, const char *line, size_t len, int map[NCOL])
{
    char fields[NCOL + 1][FIELD_MAX];
    /* A UTF-8 byte order mark, as spreadsheets write one. */
    if (len >= 3 && memcmp(line, "\xEF\xBB\xBF", 3) == 0) {
        line += 3;
        len -= 3;
    }
    int n = split(line, len, fields, NCOL);
    bool seen[NCOL] = {false};
    for (int i = 0; i < n && i < NCOL; i++) {
        int col = -1;
        for (int c = 0; c < NCOL; c++)
            if (strcmp(fields[i], column_names[c]) == 0)
                col = c;
        if (col < 0)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "line 1: unknown column '%s' (expected r,g,b,w,rd_r,rd_g,rd_b,rs_r,"
                            "rs_g,rs_b,alpha_r,alpha_g,alpha_b)",
                            fields[i]);
        if (seen[col])
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line 1: column '%s' appears twice",
                            fields[i]);
        seen[col] = true;
        map[i] = col;
    }
    if (n > NCOL)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "line 1: more than %d columns (unknown extra columns)", NCOL);
    for (int c = 0; c < NCOL; c++)
        if (!seen[c])
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line 1: missing column '%s'",
                            column_names[c]);
    return GP_OK;
}

static gp_status
parse_row(gp_ctx *ctx, const char *path, size_t lineno, const char *line, size_t len,
          const int map[NCOL], csv_row *row)
{
    char fields[NCOL + 1][FIELD_MAX];
    int n = split(line, len, fields, NCOL);
    if (n != NCOL)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line %zu: %s%d fields, expected %d", lineno,
                        n > NCOL ? "more than " : "", n > NCOL ? NCOL : n, NCOL);
    row->line = lineno;
    for (int i = 0; i < NCOL; i++) {
        int col = map[i];
        double x;
        if (!parse_number(fields[i], &x))
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line %zu: %s '%s' is not a number",
                            lineno, column_names[col], fields[i]);
        if (!isfinite(x))
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line %zu: %s is %s (must be finite)",
                            lineno, column_names[col], fields[i]);
        if (col < 4) {
            if (x < 0 || x > 255)
                return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                                "line %zu: ink %s = %g is outside 0-255", lineno, column_names[col],
                                x);
        } else if (col >= 10) {
            if (!(x > 0))
                return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                                "line %zu: %s = %g (roughness must be > 0)", lineno,
                                column_names[col], x);
        } else if (x < 0) {
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "line %zu: %s = %g is negative (reflectances must be >= 0)", lineno,
                            column_names[col], x);
        }
        /* Below 2^128 - 2^103 a double rounds to a finite float (FLT_MAX itself included). */
        if (col >= 4 && fabs(x) >= 0x1.ffffffp+127)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line %zu: %s = %g does not fit a float",
                            lineno, column_names[col], x);
        row->v[col] = x;
    }
    return GP_OK;
}

static int
compare_size(const void *a, const void *b)
{
    size_t x = *(const size_t *)a, y = *(const size_t *)b;
    return (x > y) - (x < y);
}

/* The grid index of a row's ink. */
static size_t
row_index(const csv_row *row, const gp_gamut_levels *levels)
{
    size_t k = 0;
    for (int c = 0; c < 4; c++)
        k = k * (size_t)levels->count[c] +
            (size_t)level_index(levels->value[c], levels->count[c], (float)row->v[c]);
    return k;
}

/* Names the first combination no row has, for a grid too large to allocate: sorts the rows'
 * grid indices and finds the first gap. Always fails (BAD_INPUT, or NOMEM). */
static gp_status
name_hole(gp_ctx *ctx, const char *path, const csv_row *rows, size_t nrows,
          const gp_gamut_levels *levels, size_t grid)
{
    size_t *k = gp__alloc_array(ctx, nrows, sizeof *k);
    if (!k)
        return ctx->last_status;
    for (size_t i = 0; i < nrows; i++)
        k[i] = row_index(&rows[i], levels);
    qsort(k, nrows, sizeof *k, compare_size);
    size_t missing = 0;
    for (size_t i = 0; i < nrows && k[i] <= missing; i++)
        if (k[i] == missing)
            missing++;
    gp__free(ctx, k);
    float ink[4];
    size_t rest = missing;
    for (int c = 3; c >= 0; c--) {
        size_t n = (size_t)levels->count[c];
        ink[c] = levels->value[c][rest % n];
        rest /= n;
    }
    return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                    "hole in the grid: no row for r=%g g=%g b=%g w=%g (the %d x %d x %d x %d "
                    "levels need %zu rows, the file has %zu)",
                    (double)ink[0], (double)ink[1], (double)ink[2], (double)ink[3],
                    levels->count[0], levels->count[1], levels->count[2], levels->count[3], grid,
                    nrows);
}

/* Parses the whole file held in `text` (NUL-terminated at text[size]). */
static gp_status
parse(gp_ctx *ctx, const char *path, char *text, size_t size, gp_gamut **out)
{
    char *cursor = text, *end = text + size, *line;
    size_t len, lineno = 0;
    int map[NCOL];
    bool have_header = false;
    while (!have_header && next_line(&cursor, end, &line, &len)) {
        lineno++;
        if (blank(line, len))
            continue;
        if (lineno != 1)
            return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                            "line %zu: the header must be the first line", lineno);
        gp_status st = parse_header(ctx, path, line, len, map);
        if (st != GP_OK)
            return st;
        have_header = true;
    }
    if (!have_header)
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line 1: missing header");
    /* Rows are at least 26 bytes ("0,0,0,0,0,0,0,0,0,0,1,1,1\n"), which bounds the count. */
    size_t cap = size / 26 + 1;
    csv_row *rows = gp__alloc_array(ctx, cap, sizeof *rows);
    if (!rows)
        return ctx->last_status;
    level_set *sets = gp__calloc_array(ctx, 4, sizeof *sets);
    if (!sets) {
        gp__free(ctx, rows);
        return ctx->last_status;
    }
    size_t nrows = 0;
    gp_status st = GP_OK;
    while (st == GP_OK && next_line(&cursor, end, &line, &len)) {
        lineno++;
        if (blank(line, len))
            continue;
        if (nrows == cap) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line %zu: too many rows", lineno);
            break;
        }
        st = parse_row(ctx, path, lineno, line, len, map, &rows[nrows]);
        if (st != GP_OK)
            break;
        for (int c = 0; c < 4 && st == GP_OK; c++)
            if (!level_add(&sets[c], (float)rows[nrows].v[c]))
                st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                              "line %zu: ink %s has more than 256 distinct levels", lineno,
                              column_names[c]);
        nrows++;
    }
    gp_gamut *g = NULL;
    if (st == GP_OK && nrows == 0)
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "line %zu: no samples after the header",
                      lineno + 1);
    bool reflects = false;
    for (size_t i = 0; i < nrows && !reflects; i++)
        for (int ch = 4; ch < 10; ch++)
            reflects = reflects || rows[i].v[ch] > 0;
    /* Nothing could be printed with it, and no viewing could normalize its appearance. */
    if (st == GP_OK && !reflects)
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                      "no sample reflects any light (every rd and rs is 0)");
    gp_gamut_levels levels;
    memset(&levels, 0, sizeof levels);
    size_t grid = 1;
    for (int c = 0; c < 4 && st == GP_OK; c++) {
        if (sets[c].count < 2)
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                          "ink %s has only %d level (a gamut needs 2 to 256 per ink)",
                          column_names[c], sets[c].count);
        levels.count[c] = sets[c].count;
        memcpy(levels.value[c], sets[c].value, (size_t)sets[c].count * sizeof(float));
        grid *= (size_t)sets[c].count; /* at most 256^4, fits size_t */
    }
    if (st == GP_OK && nrows < grid && grid > (size_t)1 << 26)
        /* Before the grid is allocated: a file a few rows long must not ask for 2^32 samples.
         * Smaller grids have their hole named once the rows are placed. */
        st = name_hole(ctx, path, rows, nrows, &levels, grid);
    if (st == GP_OK)
        st = gp_gamut_create(ctx, &levels, &g);
    size_t *owner = NULL; /* the row (1-based) that filled each sample, for duplicates */
    if (st == GP_OK) {
        owner = gp__calloc_array(ctx, grid, sizeof *owner);
        if (!owner)
            st = ctx->last_status;
    }
    for (size_t i = 0; i < nrows && st == GP_OK; i++) {
        const csv_row *row = &rows[i];
        size_t k = row_index(row, &levels);
        if (owner[k]) {
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                          "line %zu: duplicate ink r=%g g=%g b=%g w=%g (first on line %zu)",
                          row->line, row->v[0], row->v[1], row->v[2], row->v[3],
                          rows[owner[k] - 1].line);
            break;
        }
        owner[k] = i + 1;
        gp_ward *s = &gp_gamut_samples(g)[k];
        for (int ch = 0; ch < 3; ch++) {
            s->rho_d[ch] = (float)row->v[4 + ch];
            s->rho_s[ch] = (float)row->v[7 + ch];
            s->alpha[ch] = (float)row->v[10 + ch];
        }
    }
    for (size_t k = 0; k < grid && st == GP_OK; k++)
        if (!owner[k]) {
            float ink[4];
            gp_gamut_sample_ink(g, k, ink);
            st = gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                          "hole in the grid: no row for r=%g g=%g b=%g w=%g (the %d x %d x %d x %d "
                          "levels need %zu rows, the file has %zu)",
                          (double)ink[0], (double)ink[1], (double)ink[2], (double)ink[3],
                          levels.count[0], levels.count[1], levels.count[2], levels.count[3], grid,
                          nrows);
        }
    if (st == GP_OK) {
        /* Ward's model is not bound to conserve energy, but a sum above 1 usually means a
         * mislabelled column or a percentage: say so once, and go on. */
        size_t over = 0, first = 0;
        int first_ch = 0;
        for (size_t i = 0; i < nrows; i++)
            for (int ch = 0; ch < 3; ch++)
                if (rows[i].v[4 + ch] + rows[i].v[7 + ch] > 1.0) {
                    if (over == 0) {
                        first = rows[i].line;
                        first_ch = ch;
                    }
                    over++;
                }
        if (over)
            gp__warn(ctx, path,
                     "line %zu: rd_%c + rs_%c > 1 (reflects more light than it receives); %zu "
                     "sample channel(s) like it",
                     first, "rgb"[first_ch], "rgb"[first_ch], over);
    }
    gp__free(ctx, owner);
    gp__free(ctx, sets);
    gp__free(ctx, rows);
    if (st != GP_OK) {
        gp_gamut_destroy(g);
        return st;
    }
    *out = g;
    return GP_OK;
}

gp_status
gp__gamut_parse(gp_ctx *ctx, const char *path, const uint8_t *data, size_t size, gp_gamut **out)
{
    *out = NULL;
    /* The parser cuts lines in place and wants a terminator: work on a copy. */
    size_t n;
    if (!gp__size_add(size, 1, &n))
        return gp__fail(ctx, GP_ERR_LIMIT, path, "file too large");
    char *text = gp__alloc(ctx, n);
    if (!text)
        return ctx->last_status;
    if (size)
        memcpy(text, data, size);
    text[size] = '\0';
    gp_status st;
    if (memchr(text, '\0', size))
        st = gp__fail(ctx, GP_ERR_BAD_INPUT, path, "not a text file (contains NUL bytes)");
    else
        st = parse(ctx, path, text, size, out);
    gp__free(ctx, text);
    return st;
}

gp_status
gp_gamut_load(gp_ctx *ctx, const char *path, gp_gamut **out)
{
    if (out)
        *out = NULL;
    if (!ctx || !path || !out)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_gamut_load: bad arguments")
                   : GP_ERR_INVALID_ARG;
    uint8_t *data;
    size_t size;
    gp_status st = gp__file_read_all(ctx, path, &data, &size);
    if (st != GP_OK)
        return st;
    st = gp__gamut_parse(ctx, path, data, size, out);
    gp__free(ctx, data);
    return st;
}

gp_status
gp_gamut_save(gp_ctx *ctx, const gp_gamut *gamut, const char *path)
{
    if (!ctx || !gamut || !path)
        return ctx ? gp__fail(ctx, GP_ERR_INVALID_ARG, path, "gp_gamut_save: bad arguments")
                   : GP_ERR_INVALID_ARG;
    gp__atomic a;
    gp_status st = gp__atomic_begin(ctx, path, &a);
    if (st != GP_OK)
        return st;
    FILE *fp = a.fp;
    fputs("r,g,b,w,rd_r,rd_g,rd_b,rs_r,rs_g,rs_b,alpha_r,alpha_g,alpha_b\n", fp);
    const gp_ward *samples = gp_gamut_samples_const(gamut);
    size_t count = gp_gamut_sample_count(gamut);
    for (size_t k = 0; k < count; k++) {
        float ink[4];
        gp_gamut_sample_ink(gamut, k, ink);
        const gp_ward *s = &samples[k];
        /* %.9g prints every float so that it reads back to the same float. */
        fprintf(fp, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                (double)ink[0], (double)ink[1], (double)ink[2], (double)ink[3], (double)s->rho_d[0],
                (double)s->rho_d[1], (double)s->rho_d[2], (double)s->rho_s[0], (double)s->rho_s[1],
                (double)s->rho_s[2], (double)s->alpha[0], (double)s->alpha[1], (double)s->alpha[2]);
    }
    if (ferror(fp)) {
        gp__atomic_abort(ctx, &a);
        return gp__fail(ctx, GP_ERR_IO, path, "cannot write: %s", strerror(errno));
    }
    return gp__atomic_commit(ctx, &a);
}
