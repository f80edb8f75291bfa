/* SPDX-License-Identifier: MIT */
/*
 * Small dense linear algebra (linalg.c): row-major double matrices of at most GP__LSTSQ_MAX
 * rows, no allocation, no state. Private to the library; never installed.
 */
#ifndef GP_LINALG_H
#define GP_LINALG_H

#include <stdbool.h>

/* The most columns gp__lstsq solves for (its scratch is on the stack). */
#define GP__LSTSQ_MAX 16

/* The eigen-decomposition of a symmetric n x n matrix (row-major, overwritten: its diagonal
 * ends as the eigenvalues) by cyclic Jacobi rotations; v gets the eigenvectors as columns. */
void gp__eigen_sym(int n, double *a, double *v);
/* Solves min |B x - y|^2 for n <= GP__LSTSQ_MAX columns b_j (each of m doubles, column j at
 * B + j * m), through the normal equations and a pseudo-inverse (eigenvalues below 1e-10 of the
 * largest are dropped), so a rank-deficient system (T = 1, equal samples) still gets the
 * minimum-norm solution. */
void gp__lstsq(int n, int m, const double *B, const double *y, double *x);
/* Solves the n x n system (n <= 4, row stride 4) a x = b by Cholesky; false if a is not
 * positive definite. */
bool gp__cholesky_solve(int n, double a[16], const double *b, double *x);

#endif /* GP_LINALG_H */
