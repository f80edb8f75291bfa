/* SPDX-License-Identifier: MIT */
/*
 * Small dense linear algebra for the optimization: the symmetric eigen-decomposition (cyclic
 * Jacobi) that the nearest-neighbour index's principal axes and the least-squares weights use,
 * the minimum-norm least squares of the ink seeds (both methods), and the Cholesky solve of the
 * Levenberg-Marquardt steps. Plain double loops, no state.
 */
#include "optimize/linalg.h"

#include <math.h>
#include <stddef.h>

/* Eigenvalues of the normal matrix below this fraction of the largest are dropped (singular
 * values below 1e-5 of the largest): the 5 nearest samples are often linearly dependent (most
 * pixels of a real photograph on a 6-level gamut give ratios below 1e-15, measured), and then
 * the least-squares weights are the minimum-norm ones. */
#define PINV_TOLERANCE 1e-10
#define JACOBI_SWEEPS 60

void
gp__eigen_sym(int n, double *a, double *v)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            v[i * n + j] = i == j;
    for (int sweep = 0; sweep < JACOBI_SWEEPS; sweep++) {
        double off = 0, diag = 0;
        for (int i = 0; i < n; i++) {
            diag += a[i * n + i] * a[i * n + i];
            for (int j = i + 1; j < n; j++)
                off += a[i * n + j] * a[i * n + j];
        }
        if (off <= 1e-30 * diag || off == 0)
            break;
        for (int p = 0; p < n; p++)
            for (int q = p + 1; q < n; q++) {
                double apq = a[p * n + q];
                if (apq == 0)
                    continue;
                double theta = (a[q * n + q] - a[p * n + p]) / (2 * apq);
                double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
                double c = 1 / sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < n; k++) {
                    double akp = a[k * n + p], akq = a[k * n + q];
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for (int k = 0; k < n; k++) {
                    double apk = a[p * n + k], aqk = a[q * n + k];
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
                for (int k = 0; k < n; k++) {
                    double vkp = v[k * n + p], vkq = v[k * n + q];
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
    }
}

void
gp__lstsq(int n, int m, const double *B, const double *y, double *x)
{
    double h[GP__LSTSQ_MAX * GP__LSTSQ_MAX], v[GP__LSTSQ_MAX * GP__LSTSQ_MAX];
    double g[GP__LSTSQ_MAX];
    for (int i = 0; i < n; i++) {
        const double *bi = B + (size_t)i * (size_t)m;
        double gi = 0;
        for (int d = 0; d < m; d++)
            gi += bi[d] * y[d];
        g[i] = gi;
        for (int j = i; j < n; j++) {
            const double *bj = B + (size_t)j * (size_t)m;
            double s = 0;
            for (int d = 0; d < m; d++)
                s += bi[d] * bj[d];
            h[i * n + j] = h[j * n + i] = s;
        }
    }
    gp__eigen_sym(n, h, v);
    double lmax = 0;
    for (int i = 0; i < n; i++)
        lmax = h[i * n + i] > lmax ? h[i * n + i] : lmax;
    for (int i = 0; i < n; i++)
        x[i] = 0;
    if (!(lmax > 0))
        return;
    for (int e = 0; e < n; e++) {
        double l = h[e * n + e];
        if (!(l > PINV_TOLERANCE * lmax))
            continue;
        double proj = 0;
        for (int i = 0; i < n; i++)
            proj += v[i * n + e] * g[i];
        proj /= l;
        for (int i = 0; i < n; i++)
            x[i] += v[i * n + e] * proj;
    }
}

bool
gp__cholesky_solve(int n, double a[16], const double *b, double *x)
{
    double l[16] = {0};
    for (int i = 0; i < n; i++)
        for (int j = 0; j <= i; j++) {
            double s = a[i * 4 + j];
            for (int k = 0; k < j; k++)
                s -= l[i * 4 + k] * l[j * 4 + k];
            if (i == j) {
                if (!(s > 0))
                    return false;
                l[i * 4 + i] = sqrt(s);
            } else {
                l[i * 4 + j] = s / l[j * 4 + j];
            }
        }
    double z[4];
    for (int i = 0; i < n; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++)
            s -= l[i * 4 + k] * z[k];
        z[i] = s / l[i * 4 + i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = z[i];
        for (int k = i + 1; k < n; k++)
            s -= l[k * 4 + i] * x[k];
        x[i] = s / l[i * 4 + i];
    }
    return true;
}
