/* The joint reference of a redundant arm: the twin of controller/laws/kernels/redundancy.py
 * (the damped right pseudo-inverse and the null-space term; equations in its docstring). */
#include <math.h>

#include "lawparts.h"

#define SINGULAR_RATIO 1e-12

void rc_factor(int64_t m, int64_t n, const double *J, const rc_law *p, rc_factored *F)
{
    double A[RC_MAX_TASK * RC_MAX_TASK], L0[RC_MAX_TASK * RC_MAX_TASK];
    rc_mat_mat_t(m, n, m, J, J, A);
    const int ok = rc_cholesky(m, A, L0);
    double rows = 1.0, det = 1.0;
    for (int64_t i = 0; i < m; i++) {
        rows *= A[i * m + i];
        det *= ok ? L0[i * m + i] * L0[i * m + i] : 0.0;
    }
    const double ratio = ok && rows > 0.0 ? sqrt(det / rows) : 0.0;
    F->J = J;
    F->w = ok ? sqrt(det) : 0.0;
    rc_copy(F->L, L0, m * m);
    F->singular = 0;
    if (!(ratio > SINGULAR_RATIO)) {
        F->singular = 1;
        return;
    }
    if (ratio >= p->floor)
        return;
    double trace = 0.0;
    for (int64_t i = 0; i < m; i++)
        trace += A[i * m + i];
    const double scale = p->damping * (1.0 - ratio / p->floor);
    const double lam2 = scale * scale * trace / (double)m;
    for (int64_t i = 0; i < m; i++)
        A[i * m + i] += lam2;
    F->singular = !rc_cholesky(m, A, F->L);
}

void rc_null_motion(int64_t n, const rc_law *p, const double *q, const double *qd, double *nu,
                    double *nu_dot)
{
    rc_fill(nu, n, 0.0);
    rc_fill(nu_dot, n, 0.0);
    if (p->posture != RC_NULL_POSTURE)
        return;
    for (int64_t i = 0; i < n; i++) {
        nu[i] = -p->k_null * (q[i] - p->q_posture[i]);
        nu_dot[i] = -p->k_null * qd[i];
    }
}

void rc_redundant_velocity(int64_t m, int64_t n, const rc_factored *F, const double *xr_d,
                           const double *nu, double *qr_d, double *g, double *tmp_n)
{
    double Jnu[RC_MAX_TASK], rhs[RC_MAX_TASK];
    rc_mat_vec(m, n, F->J, nu, Jnu);
    for (int64_t i = 0; i < m; i++)
        rhs[i] = xr_d[i] - Jnu[i];
    rc_cholesky_solve(m, F->L, rhs, g);
    rc_mat_t_vec(m, n, F->J, g, tmp_n);
    for (int64_t j = 0; j < n; j++)
        qr_d[j] = tmp_n[j] + nu[j];
}

void rc_redundant_acceleration(int64_t m, int64_t n, const rc_factored *F,
                               const double *J_dot, const double *g, const double *xr_d_dot,
                               const double *nu, const double *nu_dot, double *out,
                               const rc_law_scratch *ls)
{
    double Jt_g[RC_MAX_TASK], Jdt_g[RC_MAX_TASK], Jd_nu[RC_MAX_TASK], J_nud[RC_MAX_TASK];
    double rhs[RC_MAX_TASK], solved[RC_MAX_TASK];
    double *n1 = ls->n1, *n2 = ls->n2;
    rc_mat_t_vec(m, n, J_dot, g, n1);
    rc_mat_vec(m, n, F->J, n1, Jt_g);            /* J J'^T g */
    rc_mat_t_vec(m, n, F->J, g, n2);
    rc_mat_vec(m, n, J_dot, n2, Jdt_g);          /* J' J^T g */
    rc_mat_vec(m, n, J_dot, nu, Jd_nu);
    rc_mat_vec(m, n, F->J, nu_dot, J_nud);
    for (int64_t i = 0; i < m; i++)
        rhs[i] = xr_d_dot[i] - Jd_nu[i] - J_nud[i] - (Jdt_g[i] + Jt_g[i]);
    rc_cholesky_solve(m, F->L, rhs, solved);
    rc_mat_t_vec(m, n, J_dot, g, n1);
    rc_mat_t_vec(m, n, F->J, solved, n2);
    for (int64_t j = 0; j < n; j++)
        out[j] = n1[j] + n2[j] + nu_dot[j];
}

int rc_is_zero(int64_t count, const double *A)
{
    for (int64_t k = 0; k < count; k++)
        if (A[k] != 0.0)
            return 0;
    return 1;
}

void rc_null_damping(int64_t m, int64_t n, const double *J, const double *K_null,
                     const double *s, double *out, const rc_law_scratch *ls)
{
    double A[RC_MAX_TASK * RC_MAX_TASK], La[RC_MAX_TASK * RC_MAX_TASK];
    double Js[RC_MAX_TASK], g[RC_MAX_TASK];
    if (!rc_cholesky(n, K_null, ls->K_l)) {
        rc_fill(out, n, NAN);
        return;
    }
    for (int64_t i = 0; i < m; i++)                               /* X = J K_null^-1 */
        rc_cholesky_solve_work(n, ls->K_l, J + i * n, ls->J_k + i * n, ls->n4);
    rc_mat_mat_t(m, n, m, J, ls->J_k, A);                         /* J K_null^-1 J^T */
    if (!rc_cholesky(m, A, La)) {
        rc_fill(out, n, NAN);
        return;
    }
    rc_mat_vec(m, n, J, s, Js);
    rc_cholesky_solve(m, La, Js, g);
    rc_mat_vec(n, n, K_null, s, ls->n4);
    rc_mat_t_vec(m, n, J, g, ls->n5);
    for (int64_t j = 0; j < n; j++)
        out[j] = ls->n4[j] - ls->n5[j];
}
