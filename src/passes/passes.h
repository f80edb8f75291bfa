/* SPDX-License-Identifier: MIT */
/*
 * The print and its measures over an image read in strips (issue 11): pass 1 gathers what the
 * optimization needs (the image's statistics, its luminance histogram and the colour table),
 * pass 2 writes the inks and measures the print, row by row. Memory is the table and a few
 * strips, never the image. An image in memory goes through the same two passes, so a print
 * made from a file in strips and one made from the image in memory are bit for bit the same.
 * Private to the library; never installed.
 */
#ifndef GP_STREAM_H
#define GP_STREAM_H

#include "passes/pairs.h"
#include "optimize/targets.h"

/* Rows of an HDR image, top to bottom: rows [y0, y0 + rows) as linear Rec.709 float RGB. */
typedef struct gp__rows {
    int32_t width, height;
    gp_read_rows_fn read;
    void *user;
} gp__rows;

/* Rows of an ink map, top to bottom (NULL read: none). */
typedef struct gp__ink_rows {
    gp_read_inks_fn read;
    void *user;
} gp__ink_rows;

/* The rows a strip holds: as many as keep a strip of float RGB near STRIP_BYTES, at least
 * GP__STRIP_MIN; the same for every path, so the passes do not depend on where rows come from. */
int32_t gp__strip_rows(int32_t width, int32_t height, int frames);

/* ---- the image's statistics, in rows (gather.c) ---- */

/* Running sums of gp_image_stats, per row and then in row order, so the result does not
 * depend on how the rows were split. */
typedef struct gp__stats_acc {
    double log_sum, ymax, ymin, sum[3];
    uint64_t pixels;
} gp__stats_acc;

void gp__stats_init(gp__stats_acc *acc);
void gp__stats_add_rows(gp__stats_acc *acc, const float *rgb, int32_t width, int32_t rows);
void gp__stats_finish(const gp__stats_acc *acc, gp_image_stats *out);

/* The luminance histogram the percentiles come from: one bin per 2^-10 relative step of a
 * float's value (the top bits of its IEEE representation), so no logarithm per pixel and no
 * range known in advance. */
#define GP__LUMA_BINS (1u << 18)
uint32_t gp__luma_bin(double y);
/* The luminance (the bin's geometric middle) below which a fraction p of the counted pixels lie. */
double gp__luma_percentile(const uint64_t *hist, uint64_t total, double p);

/* ---- groups: the colour table keyed by cell and ink (groups.c) ---- */

/* A hash from (log2-RGB cell, ink) to a group id, with each group's running sums. The print's
 * colours are groups with ink 0; an evaluation groups the pixels of a cell by their ink. */
typedef struct gp__groups gp__groups;

/* A pixel's group key: its cell (bin_stops 0: its exact float colour) and its packed ink. */
typedef struct gp__group_key {
    int32_t k[4];
} gp__group_key;

gp_status gp__groups_create(gp_ctx *ctx, double bin_stops, gp__groups **out);
void gp__groups_destroy(gp__groups *groups);
/* The keys of n pixels (inks NULL: ink 0). Pure: callable from many threads. */
void gp__groups_keys(const gp__groups *groups, const float *rgb, const uint8_t *inks, size_t n,
                     gp__group_key *keys);
/* Adds n pixels to their groups, making new ones as needed; ids (may be NULL) gets each
 * pixel's group. Sequential. */
gp_status gp__groups_insert(gp__groups *groups, const gp__group_key *keys, const float *rgb,
                            size_t n, uint32_t *ids);
/* The groups of n pixels; false if one has none (pass 2 saw a colour pass 1 did not: the
 * input changed between them). Read-only: callable from many threads. */
bool gp__groups_lookup(const gp__groups *groups, const gp__group_key *keys, size_t n,
                       uint32_t *ids);
size_t gp__groups_count(const gp__groups *groups);
/* The ink of a group (4 bytes). */
const uint8_t *gp__groups_ink(const gp__groups *groups, size_t id);
/* Fills colours (h = mean colour / key, weight = pixels) from the groups. */
gp_status gp__groups_colors(gp_ctx *ctx, const gp__groups *groups, double key, gp__colors *out);

/* ---- pass 1 (gather.c) ---- */

/* What pass 1 found. */
typedef struct gp__gathered {
    gp_image_stats stats;
    uint64_t *hist; /* GP__LUMA_BINS counts of the non-zero luminances */
    uint64_t hist_total;
    gp__groups *groups;
    gp__pairs *pairs; /* the adjacent colour pairs, if asked */
} gp__gathered;

/* Reads every row once: statistics, histogram, groups (by ink if inks.read), and with
 * want_pairs the 4-neighbour colour pairs of the order repair. */
gp_status gp__gather(gp_ctx *ctx, const gp__rows *rows, const gp__ink_rows *inks, double bin_stops,
                     bool want_pairs, int frames, gp__gathered *out);
void gp__gathered_free(gp_ctx *ctx, gp__gathered *g);

/* ---- pass 2: the measures, in rows (measure.c) ---- */

typedef struct gp__measure gp__measure;

/* What the measures need before the rows: the groups' colours and their inks' appearances
 * (count * 3 frames floats), the exposures and the key. */
typedef struct gp__measure_setup {
    int32_t width, height;
    int frames;
    double key;
    const double *exposures;
    const gp__colors *colors; /* h, weight per group */
    const float *real;        /* count * 3 frames: each group's printed appearance */
    bool shown_exhaustive;    /* the shown exposures over every candidate (tests) */
} gp__measure_setup;

gp_status gp__measure_begin(gp_ctx *ctx, const gp__measure_setup *setup, gp__measure **out);
/* The next `rows` rows: their pixels and their group ids. */
gp_status gp__measure_rows(gp__measure *m, int32_t rows, const float *rgb, const uint32_t *ids);
/* After the last row: the measures (image_range_stops is the caller's); frees m. */
gp_status gp__measure_end(gp__measure *m, gp_metrics *out);
void gp__measure_abort(gp__measure *m);

/* ---- pass 2 (write_pass.c) ---- */

/* Reads every row again, finds each pixel's group (by ink if inks.read), sends the print's
 * inks q[group] on to write (q NULL: an evaluation, nothing written) and measures the rows;
 * write_s gets the seconds spent finding groups and writing. */
gp_status gp__write_pass(gp_ctx *ctx, const gp__rows *rows, const gp__ink_rows *inks,
                         const gp__groups *groups, const uint8_t *q, gp_write_inks_fn write,
                         void *user, const gp__measure_setup *setup, gp_metrics *out,
                         double *write_s);

#endif /* GP_STREAM_H */
