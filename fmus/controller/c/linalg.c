/* Small dense linear algebra for the laws: LU with partial pivoting, the near-singularity
 * test and matrix-vector products, in the operation order of controller/laws/linalg.py.
 * Square matrices are ROBOT_N x ROBOT_N, row-major. */
#include <math.h>
#include <string.h>

#include "law.h"

#define N ROBOT_N

/* LU = the packed factors of A with rows permuted as piv; returns det A (exactly 0.0 when a
 * pivot is zero, the factorisation then stops). */
double lu_factor(const double A[], double LU[], int piv[]) {
    double det = 1.0;
    memcpy(LU, A, sizeof(double) * N * N);
    for (int i = 0; i < N; i++) piv[i] = i;
    for (int k = 0; k < N; k++) {
        int p = k;
        double big = fabs(LU[k * N + k]);
        for (int i = k + 1; i < N; i++) {
            if (fabs(LU[i * N + k]) > big) {
                big = fabs(LU[i * N + k]);
                p = i;
            }
        }
        if (p != k) {
            for (int j = 0; j < N; j++) {
                const double t = LU[k * N + j];
                LU[k * N + j] = LU[p * N + j];
                LU[p * N + j] = t;
            }
            const int t = piv[k];
            piv[k] = piv[p];
            piv[p] = t;
            det = -det;
        }
        const double pivot = LU[k * N + k];
        det *= pivot;
        if (pivot == 0.0) return 0.0;
        for (int i = k + 1; i < N; i++) {
            LU[i * N + k] /= pivot;
            const double f = LU[i * N + k];
            for (int j = k + 1; j < N; j++) LU[i * N + j] -= f * LU[k * N + j];
        }
    }
    return det;
}

/* Solve A x = b from lu_factor's output (A nonsingular); x must not alias b. */
void lu_solve(const double LU[], const int piv[], const double b[], double x[]) {
    for (int i = 0; i < N; i++) {
        double acc = b[piv[i]];
        for (int j = 0; j < i; j++) acc -= LU[i * N + j] * x[j];
        x[i] = acc;
    }
    for (int i = N - 1; i >= 0; i--) {
        double acc = x[i];
        for (int j = i + 1; j < N; j++) acc -= LU[i * N + j] * x[j];
        x[i] = acc / LU[i * N + i];
    }
}

/* |det A| below 1e-12 of the product of A's row norms (the Hadamard bound). */
bool is_near_singular(const double A[], double det) {
    double bound = 1.0;
    for (int i = 0; i < N; i++) {
        double row = 0.0;
        for (int j = 0; j < N; j++) row += A[i * N + j] * A[i * N + j];
        bound *= sqrt(row);
    }
    return !(fabs(det) > 1e-12 * bound);
}

/* out = A x for an m x n matrix A. */
void matvec(int m, int n, const double A[], const double x[], double out[]) {
    for (int i = 0; i < m; i++) {
        double acc = 0.0;
        for (int j = 0; j < n; j++) acc += A[i * n + j] * x[j];
        out[i] = acc;
    }
}

/* out = A^T x for an m x n matrix A. */
void rmatvec(int m, int n, const double A[], const double x[], double out[]) {
    for (int j = 0; j < n; j++) out[j] = 0.0;
    for (int i = 0; i < m; i++) {
        const double xi = x[i];
        for (int j = 0; j < n; j++) out[j] += A[i * n + j] * xi;
    }
}
