/* Remark 4's parameter projection of the kinematic estimates (controller/laws/projection.py):
 * the admissible set at q is {a : lower <= a <= upper, |det J(q, a)| >= det_floor}.
 * restore_estimate moves an estimate that violates the floor back along the gradient of
 * |det J| (Newton steps); project_rate removes the part of the adaptation rate that would
 * decrease |det J| on the boundary and clips the Euler update to the box. */
#include <math.h>

#include "law.h"

#define N ROBOT_N
#define NK ROBOT_NK

/* numpy's maximum and minimum: a nan in either argument is the result. */
static double np_maximum(double a, double b) {
    if (isnan(a) || isnan(b)) return isnan(a) ? a : b;
    return a >= b ? a : b;
}

static double np_minimum(double a, double b) {
    if (isnan(a) || isnan(b)) return isnan(a) ? a : b;
    return a <= b ? a : b;
}

/* out = min(max(a, lower), upper); true when that changed a component. */
static bool clip_to_box(const Projection *proj, const double a[], double out[]) {
    bool changed = false;
    for (int i = 0; i < NK; i++) {
        const double c = np_minimum(np_maximum(a[i], proj->lower[i]), proj->upper[i]);
        changed |= c != a[i];
        out[i] = c;
    }
    return changed;
}

static double dot(const double a[], const double b[]) {
    double acc = 0.0;
    for (int i = 0; i < NK; i++) acc += a[i] * b[i];
    return acc;
}

/* |det J(q, a)| and its gradient in a: J is linear in a, so by Jacobi's formula
 * d det / d a_i = det(J) tr(J^-1 J(q, e_i)). */
double abs_det_and_gradient(const double q[], const double a[], double grad[]) {
    double J[N * N], LU[N * N], Ji[N * N], e[NK], column[N], solved[N];
    int piv[N];
    robot_jacobian(q, a, J);
    const double det = lu_factor(J, LU, piv);
    for (int i = 0; i < NK; i++) grad[i] = 0.0;
    if (det == 0.0) return 0.0;
    for (int i = 0; i < NK; i++) {
        for (int k = 0; k < NK; k++) e[k] = k == i ? 1.0 : 0.0;
        robot_jacobian(q, e, Ji);
        double tr = 0.0;
        for (int j = 0; j < N; j++) {
            for (int k = 0; k < N; k++) column[k] = Ji[k * N + j];
            lu_solve(LU, piv, column, solved);
            tr += solved[j];
        }
        grad[i] = fabs(det) * tr;
    }
    return fabs(det);
}

/* out = the estimate a brought inside the admissible set at q; returns the projected bits. */
int restore_estimate(const Projection *proj, const double q[], const double a[], double out[]) {
    double g[NK];
    if (!proj->enabled) {
        for (int i = 0; i < NK; i++) out[i] = a[i];
        return 0;
    }
    int flag = clip_to_box(proj, a, out) ? PROJECTED_BOX : 0;
    for (int iteration = 0; iteration < 8; iteration++) {
        const double d = abs_det_and_gradient(q, out, g);
        if (d >= proj->det_floor) break;
        const double gg = dot(g, g);
        if (gg == 0.0) break;
        flag |= PROJECTED_DET;
        const double c = (1.0001 * proj->det_floor - d) / gg;
        for (int i = 0; i < NK; i++) out[i] = out[i] + c * g[i];
        clip_to_box(proj, out, out);
    }
    return flag;
}

/* next = the projected Euler update a + h rate; returns the projected bits. */
int project_rate(const Projection *proj, const double q[], const double a[],
                 const double rate[], double h, double next[]) {
    double g[NK];
    for (int i = 0; i < NK; i++) next[i] = a[i] + h * rate[i];
    if (!proj->enabled) return 0;
    int flag = 0;
    const double d = abs_det_and_gradient(q, a, g);
    const double along = dot(g, rate);
    if (d < 1.05 * proj->det_floor && along < 0.0) {
        const double gg = dot(g, g);
        if (gg > 0.0) {
            const double c = along / gg;
            for (int i = 0; i < NK; i++) next[i] = a[i] + h * (rate[i] - c * g[i]);
            flag |= PROJECTED_DET;
        }
    }
    if (clip_to_box(proj, next, next)) flag |= PROJECTED_BOX;
    return flag;
}
