/* Remark 4's projection of the kinematic estimates: the twin of
 * controller/laws/kernels/projection.py (the admissible set is in its docstring).
 *
 * Scratch: abs_det_and_gradient uses ls->J_p, ls->J_i, ls->k1 and the robot's workspace;
 * restore and project_rate add ls->k2, ls->k3 (never the reference's arrays).
 */
#include <math.h>

#include "lawparts.h"

/* dJ/da_i into ls->J_i: J(q, e_i) in the position rows, 0 in the orientation rows. */
static void dJ_da(const rc_robot *d, const double *q, int64_t i, const rc_law_scratch *ls)
{
    const int64_t n = d->n, m = d->m_pos + 3 * d->orient;
    double *e = ls->k1;
    rc_fill(e, d->pk, 0.0);
    e[i] = 1.0;
    rc_jacobian(d, q, e, ls->J_i, ls->robot);
    for (int64_t r = d->m_pos; r < m; r++)
        for (int64_t j = 0; j < n; j++)
            ls->J_i[r * n + j] = 0.0;
}

/* d/da_i of |det J| = |det J| tr(J^-1 dJ/da_i), for a square task. */
static double square_gradient(const rc_robot *d, const double *q, double *grad,
                              const rc_law_scratch *ls)
{
    const int64_t n = d->n;
    double LU[RC_MAX_TASK * RC_MAX_TASK], column[RC_MAX_TASK], x[RC_MAX_TASK];
    int64_t piv[RC_MAX_TASK];
    const double det = rc_lu_factor(n, ls->J_p, LU, piv);
    if (det == 0.0)
        return 0.0;
    for (int64_t i = 0; i < d->pk; i++) {
        dJ_da(d, q, i, ls);
        double tr = 0.0;
        for (int64_t j = 0; j < n; j++) {
            for (int64_t r = 0; r < n; r++)
                column[r] = ls->J_i[r * n + j];
            rc_lu_solve(n, LU, piv, column, x);
            tr += x[j];
        }
        grad[i] = fabs(det) * tr;
    }
    return fabs(det);
}

/* d/da_i of w = sqrt(det(J J^T)) = w tr((J J^T)^-1 dJ/da_i J^T), otherwise. */
static double gram_gradient(const rc_robot *d, const double *q, double *grad,
                            const rc_law_scratch *ls)
{
    const int64_t n = d->n, m = d->m_pos + 3 * d->orient;
    double A[RC_MAX_TASK * RC_MAX_TASK], L[RC_MAX_TASK * RC_MAX_TASK];
    double B[RC_MAX_TASK * RC_MAX_TASK], column[RC_MAX_TASK], x[RC_MAX_TASK];
    rc_mat_mat_t(m, n, m, ls->J_p, ls->J_p, A);
    if (!rc_cholesky(m, A, L))
        return 0.0;
    double w = 1.0;
    for (int64_t r = 0; r < m; r++)
        w *= L[r * m + r];
    for (int64_t i = 0; i < d->pk; i++) {
        dJ_da(d, q, i, ls);
        rc_mat_mat_t(m, n, m, ls->J_i, ls->J_p, B);
        double tr = 0.0;
        for (int64_t j = 0; j < m; j++) {
            for (int64_t r = 0; r < m; r++)
                column[r] = B[r * m + j];
            rc_cholesky_solve(m, L, column, x);
            tr += x[j];
        }
        grad[i] = w * tr;
    }
    return w;
}

double rc_abs_det_and_gradient(const rc_robot *d, const double *q, const double *a,
                               double *grad, const rc_law_scratch *ls)
{
    rc_jacobian(d, q, a, ls->J_p, ls->robot);
    rc_fill(grad, d->pk, 0.0);
    if (d->m_pos + 3 * d->orient == d->n)
        return square_gradient(d, q, grad, ls);
    return gram_gradient(d, q, grad, ls);
}

/* out = minimum(maximum(x, lower), upper); whether an entry changed (any(out != x)). */
static int clip(const rc_law *p, int64_t count, const double *x, double *out)
{
    int changed = 0;
    for (int64_t i = 0; i < count; i++) {
        out[i] = rc_np_minimum(rc_np_maximum(x[i], p->lower[i]), p->upper[i]);
        changed |= out[i] != x[i];
    }
    return changed;
}

static double sum_of_products(int64_t count, const double *a, const double *b)
{
    double acc = 0.0;
    for (int64_t i = 0; i < count; i++)
        acc += a[i] * b[i];
    return acc;
}

int64_t rc_restore(const rc_robot *d, const rc_law *p, const double *q, const double *a,
                   double *out, const rc_law_scratch *ls)
{
    const int64_t pk = d->pk;
    if (!p->projection) {
        rc_copy(out, a, pk);
        return 0;
    }
    double *g = ls->k2, *moved = ls->k3;
    int64_t flag = clip(p, pk, a, out) ? RC_PROJECTED_BOX : 0;
    for (int iteration = 0; iteration < 8; iteration++) {
        const double det = rc_abs_det_and_gradient(d, q, out, g, ls);
        if (det >= p->det_floor)
            break;
        const double gg = sum_of_products(pk, g, g);
        if (gg == 0.0)
            break;
        flag |= RC_PROJECTED_DET;
        const double step = (1.0001 * p->det_floor - det) / gg;
        for (int64_t i = 0; i < pk; i++)
            moved[i] = out[i] + step * g[i];
        clip(p, pk, moved, out);
    }
    return flag;
}

int64_t rc_project_rate(const rc_robot *d, const rc_law *p, const double *q, const double *a,
                        const double *rate, double h, double *next, const rc_law_scratch *ls)
{
    const int64_t pk = d->pk;
    double *g = ls->k2, *nxt = ls->k3;
    for (int64_t i = 0; i < pk; i++)
        nxt[i] = a[i] + h * rate[i];
    if (!p->projection) {
        rc_copy(next, nxt, pk);
        return 0;
    }
    int64_t flag = 0;
    const double det = rc_abs_det_and_gradient(d, q, a, g, ls);
    const double along = sum_of_products(pk, g, rate);
    if (det < 1.05 * p->det_floor && along < 0.0) {
        const double gg = sum_of_products(pk, g, g);
        if (gg > 0.0) {
            const double share = along / gg;
            for (int64_t i = 0; i < pk; i++)
                nxt[i] = a[i] + h * (rate[i] - share * g[i]);
            flag |= RC_PROJECTED_DET;
        }
    }
    if (clip(p, pk, nxt, next))
        flag |= RC_PROJECTED_BOX;
    return flag;
}
