/* SPDX-License-Identifier: MIT */
/* Colour: primaries to XYZ and back as OpenEXR does, optional Bradford adaptation, Rec.709 and
 * the sRGB curve. */
#include "internal.h"
#include "image/color.h"

#include <math.h>
#include <string.h>

/* Rec.709 primaries and D65 white, as chromaticities rx ry gx gy bx by wx wy. */
static const float rec709_chromaticities[8] = {0.64f, 0.33f, 0.30f,   0.60f,
                                               0.15f, 0.06f, 0.3127f, 0.3290f};

static bool
invert3(double m[3][3], double inv[3][3])
{
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (!isfinite(det) || fabs(det) < 1e-12)
        return false;
    inv[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det;
    inv[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
    inv[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
    inv[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det;
    inv[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
    inv[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
    inv[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det;
    inv[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
    inv[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
    return true;
}

static void
mul3(double a[3][3], double b[3][3], double out[3][3])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
}

/* OpenEXR's RGBtoXYZ (ImfChromaticities.cpp): the columns are each primary's (x, y, 1 - x - y),
 * scaled so that RGB = 1 gives the white at Y = 1. Only the white needs y != 0: the primaries
 * may lie anywhere, as CIE XYZ's blue (0, 0) and ACES AP0's blue (0.0001, -0.077) do. */
bool
gp__rgb_to_xyz_matrix(const float c[8], double m[3][3])
{
    for (int i = 0; i < 8; i++)
        if (!isfinite(c[i]))
            return false;
    if (!(fabs((double)c[7]) > 1e-9))
        return false;
    double p[3][3];
    for (int k = 0; k < 3; k++) {
        double x = c[2 * k], y = c[2 * k + 1];
        p[0][k] = x;
        p[1][k] = y;
        p[2][k] = 1.0 - x - y;
    }
    double white[3] = {c[6] / c[7], 1.0, (1.0 - c[6] - c[7]) / c[7]};
    double inv[3][3];
    if (!invert3(p, inv))
        return false;
    for (int k = 0; k < 3; k++) {
        double s = inv[k][0] * white[0] + inv[k][1] * white[1] + inv[k][2] * white[2];
        for (int r = 0; r < 3; r++)
            m[r][k] = p[r][k] * s;
    }
    return true;
}

bool
gp__rec709_to_rgb_matrix(const float chromaticities[8], double m[3][3])
{
    double rec_to_xyz[3][3], to_xyz[3][3], xyz_to_rgb[3][3];
    if (!gp__rgb_to_xyz_matrix(chromaticities, to_xyz) || !invert3(to_xyz, xyz_to_rgb))
        return false;
    gp__rgb_to_xyz_matrix(rec709_chromaticities, rec_to_xyz);
    mul3(xyz_to_rgb, rec_to_xyz, m);
    return true;
}

/* Bradford chromatic adaptation from white (wx, wy) to white (dx, dy). */
static void
bradford(double wx, double wy, double dx, double dy, double out[3][3])
{
    double b[3][3] = {
        {0.8951, 0.2664, -0.1614}, {-0.7502, 1.7135, 0.0367}, {0.0389, -0.0685, 1.0296}};
    double binv[3][3];
    invert3(b, binv);
    double src[3] = {wx / wy, 1.0, (1 - wx - wy) / wy};
    double dst[3] = {dx / dy, 1.0, (1 - dx - dy) / dy};
    double cs[3], cd[3];
    for (int i = 0; i < 3; i++) {
        cs[i] = b[i][0] * src[0] + b[i][1] * src[1] + b[i][2] * src[2];
        cd[i] = b[i][0] * dst[0] + b[i][1] * dst[1] + b[i][2] * dst[2];
    }
    double d[3][3] = {{cd[0] / cs[0], 0, 0}, {0, cd[1] / cs[1], 0}, {0, 0, cd[2] / cs[2]}};
    double t[3][3];
    mul3(d, b, t);
    mul3(binv, t, out);
}

void
gp__rgb_apply_matrix(float *p, size_t pixels, const double m[3][3])
{
    for (size_t i = 0; i < pixels; i++) {
        double r = p[3 * i], g = p[3 * i + 1], b = p[3 * i + 2];
        for (int k = 0; k < 3; k++)
            p[3 * i + (size_t)k] = (float)(m[k][0] * r + m[k][1] * g + m[k][2] * b);
    }
}

gp_status
gp__primaries_matrix(gp_ctx *ctx, const char *path, const float chromaticities[8], bool *apply,
                     double m[3][3])
{
    *apply = false;
    bool same = true;
    for (int i = 0; i < 8; i++)
        if (fabsf(chromaticities[i] - rec709_chromaticities[i]) > 1e-4f)
            same = false;
    if (same)
        return GP_OK;
    double to_xyz[3][3], rec_to_xyz[3][3], xyz_to_rec[3][3], adapt[3][3], t[3][3];
    if (!gp__rgb_to_xyz_matrix(chromaticities, to_xyz))
        return gp__fail(ctx, GP_ERR_BAD_INPUT, path,
                        "degenerate chromaticities (%g,%g %g,%g %g,%g white %g,%g)",
                        (double)chromaticities[0], (double)chromaticities[1],
                        (double)chromaticities[2], (double)chromaticities[3],
                        (double)chromaticities[4], (double)chromaticities[5],
                        (double)chromaticities[6], (double)chromaticities[7]);
    gp__rgb_to_xyz_matrix(rec709_chromaticities, rec_to_xyz);
    invert3(rec_to_xyz, xyz_to_rec);
    /* OpenEXR converts through XYZ as it is; adapting the white is the user's choice. */
    if (ctx->config.adaptation == GP_ADAPT_BRADFORD && chromaticities[7] > 0)
        bradford(chromaticities[6], chromaticities[7], rec709_chromaticities[6],
                 rec709_chromaticities[7], adapt);
    else
        memcpy(adapt, (double[3][3]){{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, sizeof adapt);
    mul3(adapt, to_xyz, t);
    mul3(xyz_to_rec, t, m);
    *apply = true;
    return GP_OK;
}

void
gp__xyz_matrix(double m[3][3])
{
    double rec_to_xyz[3][3];
    gp__rgb_to_xyz_matrix(rec709_chromaticities, rec_to_xyz);
    invert3(rec_to_xyz, m);
}

float
gp_srgb_encode(float linear)
{
    if (!(linear > 0.0f))
        return 0.0f;
    if (linear >= 1.0f)
        return 1.0f;
    if (linear <= 0.0031308f)
        return 12.92f * linear;
    return 1.055f * powf(linear, 1.0f / 2.4f) - 0.055f;
}

float
gp_srgb_decode(float encoded)
{
    if (!(encoded > 0.0f))
        return 0.0f;
    if (encoded >= 1.0f)
        return 1.0f;
    if (encoded <= 0.04045f)
        return encoded / 12.92f;
    return powf((encoded + 0.055f) / 1.055f, 2.4f);
}

void
gp__encode_srgb(const float *rgb, size_t pixels, double scale, int bits, void *out)
{
    const float s = (float)scale;
    if (bits == 16) {
        uint16_t *o = out;
        for (size_t i = 0; i < pixels * 3; i++)
            o[i] = (uint16_t)lrintf(gp_srgb_encode(rgb[i] * s) * 65535.0f);
    } else {
        uint8_t *o = out;
        for (size_t i = 0; i < pixels * 3; i++)
            o[i] = (uint8_t)lrintf(gp_srgb_encode(rgb[i] * s) * 255.0f);
    }
}
