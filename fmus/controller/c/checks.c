/* The controller's parameter checks beyond min, max and positive (controller/laws/checks.py):
 * the matrix gains symmetric and positive (semi)definite, the projection's box ordered. */
#include <math.h>
#include <stdio.h>

#include "model.h"

#define MAX2(a, b) ((a) > (b) ? (a) : (b))
#define MAXN MAX2(MAX2(RC_PD, RC_PK), MAX2(LAW_K_SIZE, RC_N))
#define JACOBI_SWEEPS 60

/* Zero a[p][q] of the symmetric n x n matrix a by one Jacobi rotation. */
static void rotate(int n, double a[], int p, int q) {
    const double theta = (a[q * n + q] - a[p * n + p]) / (2.0 * a[p * n + q]);
    const double t = (theta >= 0.0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
    const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
    for (int k = 0; k < n; k++) {
        const double akp = a[k * n + p], akq = a[k * n + q];
        a[k * n + p] = c * akp - s * akq;
        a[k * n + q] = s * akp + c * akq;
    }
    for (int k = 0; k < n; k++) {
        const double apk = a[p * n + k], aqk = a[q * n + k];
        a[p * n + k] = c * apk - s * aqk;
        a[q * n + k] = s * apk + c * aqk;
    }
}

/* The smallest eigenvalue of the symmetric n x n matrix A (cyclic Jacobi). */
static double smallest_eigenvalue(int n, const double A[]) {
    double a[MAXN * MAXN];
    for (int i = 0; i < n * n; i++) a[i] = A[i];
    for (int sweep = 0; sweep < JACOBI_SWEEPS; sweep++) {
        double off = 0.0;
        for (int p = 0; p < n; p++)
            for (int q = p + 1; q < n; q++) off += a[p * n + q] * a[p * n + q];
        if (off == 0.0) break;
        for (int p = 0; p < n; p++)
            for (int q = p + 1; q < n; q++)
                if (a[p * n + q] != 0.0) rotate(n, a, p, q);
    }
    double smallest = a[0];
    for (int i = 1; i < n; i++) smallest = fmin(smallest, a[i * n + i]);
    return smallest;
}

/* A symmetric positive definite (or, if semi, semidefinite) n x n gain called name. */
static bool check_gain(const char *name, int n, const double A[], bool semi, char *message,
                       size_t size) {
    double largest = 0.0;
    for (int i = 0; i < n * n; i++) largest = fmax(largest, fabs(A[i]));
    for (int i = 0; i < n; i++) {
        for (int j = i + 1; j < n; j++) {
            if (fabs(A[i * n + j] - A[j * n + i]) <= 1e-12 * (1.0 + largest)) continue;
            snprintf(message, size, "%s: expected a symmetric matrix, got %s[%d,%d] = %.17g "
                     "and %s[%d,%d] = %.17g", name, name, i + 1, j + 1, A[i * n + j], name,
                     j + 1, i + 1, A[j * n + i]);
            return false;
        }
    }
    const double smallest = smallest_eigenvalue(n, A);
    if (smallest > 0.0 || (semi && smallest == 0.0)) return true;
    snprintf(message, size, "%s: expected a positive %sdefinite matrix, smallest eigenvalue "
             "%.6g", name, semi ? "semi" : "", smallest);
    return false;
}

#ifdef LAW_CHECKS_K_NULL
static bool all_zero(int count, const double A[]) {
    for (int i = 0; i < count; i++)
        if (A[i] != 0.0) return false;
    return true;
}
#endif

static bool check_box(const ModelData *m, char *message, size_t size) {
    for (int i = 0; i < RC_PK; i++) {
        if (m->projection_lower[i] <= m->projection_upper[i]) continue;
        snprintf(message, size, "projection: expected lower <= upper, got "
                 "projection.lower[%d] = %.17g > projection.upper[%d] = %.17g", i + 1,
                 m->projection_lower[i], i + 1, m->projection_upper[i]);
        return false;
    }
    return true;
}

bool checkParameters(const ModelData *m, char *message, size_t size) {
    const LawGains *g = &m->gains;
#ifdef LAW_CHECKS_K
    if (!check_gain("K", LAW_K_SIZE, g->K, false, message, size)) return false;
#endif
#ifdef LAW_CHECKS_K_NULL
    /* 0 (the baseline as published) or positive definite (its inverse weighs the null space) */
    if (!all_zero(RC_N * RC_N, g->K_null) &&
        !check_gain("K_null", RC_N, g->K_null, false, message, size)) return false;
#endif
#ifdef LAW_CHECKS_GAMMA_D
    if (!check_gain("Gamma_d", RC_PD, g->Gamma_d, true, message, size)) return false;
#endif
    if (!check_gain("Gamma_k", RC_PK, g->Gamma_k, true, message, size)) return false;
    return check_box(m, message, size);
}
