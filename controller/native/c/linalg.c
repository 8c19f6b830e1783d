/* Small dense linear algebra of the laws: the twin of controller/laws/kernels/linalg.py,
 * loop for loop. Matrices are row-major; no output overlaps an input. */
#include <math.h>

#include "lawparts.h"

double rc_lu_factor(int64_t n, const double *A, double *LU, int64_t *piv)
{
    rc_copy(LU, A, n * n);
    for (int64_t i = 0; i < n; i++)
        piv[i] = i;
    double det = 1.0;
    for (int64_t k = 0; k < n; k++) {
        int64_t p = k;
        double big = fabs(LU[k * n + k]);
        for (int64_t i = k + 1; i < n; i++) {
            if (fabs(LU[i * n + k]) > big) {
                big = fabs(LU[i * n + k]);
                p = i;
            }
        }
        if (p != k) {
            for (int64_t j = 0; j < n; j++) {
                const double t = LU[k * n + j];
                LU[k * n + j] = LU[p * n + j];
                LU[p * n + j] = t;
            }
            const int64_t t = piv[k];
            piv[k] = piv[p];
            piv[p] = t;
            det = -det;
        }
        const double pivot = LU[k * n + k];
        det *= pivot;
        if (pivot == 0.0)
            return 0.0;
        for (int64_t i = k + 1; i < n; i++) {
            LU[i * n + k] /= pivot;
            const double f = LU[i * n + k];
            for (int64_t j = k + 1; j < n; j++)
                LU[i * n + j] -= f * LU[k * n + j];
        }
    }
    return det;
}

void rc_lu_solve(int64_t n, const double *LU, const int64_t *piv, const double *b, double *x)
{
    for (int64_t i = 0; i < n; i++) {
        double acc = b[piv[i]];
        for (int64_t j = 0; j < i; j++)
            acc -= LU[i * n + j] * x[j];
        x[i] = acc;
    }
    for (int64_t i = n - 1; i >= 0; i--) {
        double acc = x[i];
        for (int64_t j = i + 1; j < n; j++)
            acc -= LU[i * n + j] * x[j];
        x[i] = acc / LU[i * n + i];
    }
}

int rc_is_near_singular(int64_t rows, int64_t cols, const double *A, double det)
{
    double bound = 1.0;
    for (int64_t i = 0; i < rows; i++) {
        double row = 0.0;
        for (int64_t j = 0; j < cols; j++)
            row += A[i * cols + j] * A[i * cols + j];
        bound *= sqrt(row);
    }
    return !(fabs(det) > 1e-12 * bound);
}

/* Four rows at a time, each summed in its own order (j = 0, 1, ...): the bits of one row at
 * a time, without waiting for each addition of a row before the next row's. */
void rc_mat_vec(int64_t rows, int64_t cols, const double *A, const double *x, double *out)
{
    int64_t i = 0;
    for (; i + 4 <= rows; i += 4) {
        const double *a0 = A + i * cols, *a1 = a0 + cols, *a2 = a1 + cols, *a3 = a2 + cols;
        double acc0 = 0.0, acc1 = 0.0, acc2 = 0.0, acc3 = 0.0;
        for (int64_t j = 0; j < cols; j++) {
            acc0 += a0[j] * x[j];
            acc1 += a1[j] * x[j];
            acc2 += a2[j] * x[j];
            acc3 += a3[j] * x[j];
        }
        out[i] = acc0;
        out[i + 1] = acc1;
        out[i + 2] = acc2;
        out[i + 3] = acc3;
    }
    for (; i < rows; i++) {
        double acc = 0.0;
        for (int64_t j = 0; j < cols; j++)
            acc += A[i * cols + j] * x[j];
        out[i] = acc;
    }
}

void rc_mat_t_vec(int64_t rows, int64_t cols, const double *A, const double *x, double *out)
{
    rc_fill(out, cols, 0.0);
    for (int64_t i = 0; i < rows; i++) {
        const double xi = x[i];
        for (int64_t j = 0; j < cols; j++)
            out[j] += A[i * cols + j] * xi;
    }
}

int rc_cholesky(int64_t m, const double *A, double *L)
{
    rc_fill(L, m * m, 0.0);
    for (int64_t i = 0; i < m; i++) {
        for (int64_t j = 0; j <= i; j++) {
            double acc = A[i * m + j];
            for (int64_t k = 0; k < j; k++)
                acc -= L[i * m + k] * L[j * m + k];
            if (i == j) {
                if (!(acc > 0.0))
                    return 0;
                L[i * m + i] = sqrt(acc);
            } else {
                L[i * m + j] = acc / L[j * m + j];
            }
        }
    }
    return 1;
}

void rc_cholesky_solve(int64_t m, const double *L, const double *b, double *x)
{
    double y[RC_MAX_TASK];
    rc_cholesky_solve_work(m, L, b, x, y);
}

void rc_cholesky_solve_work(int64_t m, const double *L, const double *b, double *x, double *y)
{
    for (int64_t i = 0; i < m; i++) {
        double acc = b[i];
        for (int64_t k = 0; k < i; k++)
            acc -= L[i * m + k] * y[k];
        y[i] = acc / L[i * m + i];
    }
    for (int64_t i = m - 1; i >= 0; i--) {
        double acc = y[i];
        for (int64_t k = i + 1; k < m; k++)
            acc -= L[k * m + i] * x[k];
        x[i] = acc / L[i * m + i];
    }
}

void rc_mat_mat_t(int64_t rows, int64_t inner, int64_t cols, const double *A, const double *B,
                  double *out)
{
    for (int64_t i = 0; i < rows; i++)
        for (int64_t j = 0; j < cols; j++) {
            double acc = 0.0;
            for (int64_t c = 0; c < inner; c++)
                acc += A[i * inner + c] * B[j * inner + c];
            out[i * cols + j] = acc;
        }
}

double rc_np_maximum(double a, double b)
{
    if (isnan(a) || isnan(b))
        return isnan(a) ? a : b;
    return a >= b ? a : b;
}

double rc_np_minimum(double a, double b)
{
    if (isnan(a) || isnan(b))
        return isnan(a) ? a : b;
    return a <= b ? a : b;
}
