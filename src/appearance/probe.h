/* SPDX-License-Identifier: MIT */
/*
 * Light probes (probe.c): a lat-long HDR image and its integrals over the print's hemisphere.
 */
#ifndef GP_APPEARANCE_PROBE_H
#define GP_APPEARANCE_PROBE_H

#include "internal.h"
#include "image/image.h"

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

/* A lat-long light probe, scaled, with its brightest pixels kept apart: they are summed
 * exactly, the rest is importance-sampled through the Ward lobe (docs: viewing in
 * include/glossprint/viewing.h). World frame: z is the probe's zenith (the print's normal
 * before it turns), x the viewer's side. */
typedef struct gp__probe {
    gp_ctx *ctx;
    int32_t width, height;
    float *rgb;         /* width * height * 3 radiance, after the scale */
    uint8_t *is_bright; /* width * height: 1 where the pixel is in `bright` */
    float *bright;      /* bright_count * 6: world direction, radiance * solid angle */
    size_t bright_count;
    double rotate;       /* azimuth offset, radians */
    double rotate_turns; /* the same in turns */
    double *row_cos;     /* height + 1: cos of each row's upper edge's polar angle */
} gp__probe;

/* The light probe image at `path`, read once per context and kept until the context goes or
 * another probe is read. Borrowed. */
gp_status gp__probe_image_cached(gp_ctx *ctx, const char *path, const gp_image **out);

/* Reads a probe (any format of gp_image_read, 2:1), rotates it by rotate_deg in azimuth and
 * scales it so that its mean luminance over the sphere is 1, times scale[ch]. */
gp_status gp__probe_load(gp_ctx *ctx, const char *path, double rotate_deg, const double scale[3],
                         gp__probe **out);
gp_status gp__probe_copy(gp_ctx *ctx, const gp__probe *src, gp__probe **out);
void gp__probe_destroy(gp__probe *probe);

/* The radiance seen along a world direction (unit), nearest pixel. */
void gp__probe_lookup(const gp__probe *probe, const double dir[3], float rgb[3]);

/* For each of `count` print tilts (radians; the print's normal is (sin t, 0, cos t) in the
 * world), the cosine-weighted integral of the probe over the print's hemisphere. */
gp_status gp__probe_diffuse(const gp__probe *probe, const double *tilt, int count,
                            double (*out)[3]);

/* The integral of lobe(alpha; l, v) cos(theta_l) L(l) over the print's hemisphere, v in the
 * print's frame, the print tilted by `tilt` radians: S(alpha, t) of docs/design.md, "Rendering". */
void gp__probe_specular(const gp__probe *probe, double alpha, const double v[3], double tilt,
                        double out[3]);

#endif /* GP_APPEARANCE_PROBE_H */
