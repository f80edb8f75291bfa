/* SPDX-License-Identifier: MIT */
/*
 * CIELAB of linear Rec.709 RGB (CIE 15:2004, D65 white) and the CIEDE2000 colour difference, as
 * written in Sharma, Wu and Dalal, "The CIEDE2000 color-difference formula: implementation
 * notes, supplementary test data, and mathematical observations", Color Research and
 * Application 30(1), 2005 (equations 2-22 there; kL = kC = kH = 1).
 */
#include "measure/ciede2000.h"

#include <math.h>

#define DEG (M_PI / 180.0)

/* cos and sin of the phases of the T term (Sharma et al. 2005, eq. 15): 30, 6 and 63 degrees */
#define COS30 0.86602540378443865
#define SIN30 0.5
#define COS6 0.99452189536827333
#define SIN6 0.10452846326765347
#define COS63 0.45399049973954675
#define SIN63 0.89100652418836786

static double
pow7(double x)
{
    double x2 = x * x;
    return x2 * x2 * x2 * x;
}

static double
lab_f(double t)
{
    const double e = 216.0 / 24389.0, k = 24389.0 / 27.0;
    return t > e ? cbrt(t) : (k * t + 16.0) / 116.0;
}

void
gp__lab_from_linear(const float rgb[3], double lab[3])
{
    double c[3];
    for (int i = 0; i < 3; i++)
        c[i] = rgb[i] < 0 ? 0 : (rgb[i] > 1 ? 1 : (double)rgb[i]);
    /* Rec.709 primaries with D65 (IEC 61966-2-1), the white's Y = 1 */
    double x = 0.4123908 * c[0] + 0.3575843 * c[1] + 0.1804808 * c[2];
    double y = 0.2126390 * c[0] + 0.7151687 * c[1] + 0.0721923 * c[2];
    double z = 0.0193308 * c[0] + 0.1191948 * c[1] + 0.9505322 * c[2];
    double fx = lab_f(x / 0.9504559), fy = lab_f(y), fz = lab_f(z / 1.0890578);
    lab[0] = 116.0 * fy - 16.0;
    lab[1] = 500.0 * (fx - fy);
    lab[2] = 200.0 * (fy - fz);
}

/* The hue angle in degrees, [0, 360); 0 where a and b are both 0 (Sharma's eq. 7). */
static double
hue_deg(double b, double a)
{
    if (a == 0 && b == 0)
        return 0;
    double h = atan2(b, a) / DEG;
    return h < 0 ? h + 360.0 : h;
}

double
gp__ciede2000(const double lab1[3], const double lab2[3])
{
    double l1 = lab1[0], a1 = lab1[1], b1 = lab1[2];
    double l2 = lab2[0], a2 = lab2[1], b2 = lab2[2];
    double cab = 0.5 * (sqrt(a1 * a1 + b1 * b1) + sqrt(a2 * a2 + b2 * b2));
    double c7 = pow7(cab);
    double g = 0.5 * (1 - sqrt(c7 / (c7 + 6103515625.0))); /* 25^7 */
    double ap1 = (1 + g) * a1, ap2 = (1 + g) * a2;
    double cp1 = sqrt(ap1 * ap1 + b1 * b1), cp2 = sqrt(ap2 * ap2 + b2 * b2);
    double hp1 = hue_deg(b1, ap1), hp2 = hue_deg(b2, ap2);
    double dl = l2 - l1, dc = cp2 - cp1, dh = 0;
    if (cp1 * cp2 != 0) {
        dh = hp2 - hp1;
        if (dh > 180)
            dh -= 360;
        else if (dh < -180)
            dh += 360;
    }
    double dhh = 2 * sqrt(cp1 * cp2) * sin(0.5 * dh * DEG);
    double lbar = 0.5 * (l1 + l2), cbar = 0.5 * (cp1 + cp2), hbar = hp1 + hp2;
    if (cp1 * cp2 != 0) {
        if (fabs(hp1 - hp2) <= 180)
            hbar *= 0.5;
        else
            hbar = hbar < 360 ? 0.5 * (hbar + 360) : 0.5 * (hbar - 360);
    }
    /* cos(k hbar + phase) for k = 1..4 from one cosine and sine by the angle-sum rules */
    double c1 = cos(hbar * DEG), s1 = sin(hbar * DEG);
    double c2 = c1 * c1 - s1 * s1, s2 = 2 * s1 * c1;
    double c3 = c2 * c1 - s2 * s1, s3 = s2 * c1 + c2 * s1;
    double c4 = c2 * c2 - s2 * s2, s4 = 2 * s2 * c2;
    double t = 1 - 0.17 * (c1 * COS30 + s1 * SIN30) + 0.24 * c2 + 0.32 * (c3 * COS6 - s3 * SIN6) -
               0.20 * (c4 * COS63 + s4 * SIN63);
    double dtheta = 30 * exp(-((hbar - 275) / 25) * ((hbar - 275) / 25));
    double cbar7 = pow7(cbar);
    double rc = 2 * sqrt(cbar7 / (cbar7 + 6103515625.0));
    double l50 = (lbar - 50) * (lbar - 50);
    double sl = 1 + 0.015 * l50 / sqrt(20 + l50);
    double sc = 1 + 0.045 * cbar, sh = 1 + 0.015 * cbar * t;
    double rt = -sin(2 * dtheta * DEG) * rc;
    double ql = dl / sl, qc = dc / sc, qh = dhh / sh;
    return sqrt(ql * ql + qc * qc + qh * qh + rt * qc * qh);
}
