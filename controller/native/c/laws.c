/* The six laws: the twins of controller/laws/kernels/{controller1, controller2,
 * estimated_inertia, transpose_jacobian, kinematic}.py and of update.py and the step ends of
 * common.py; the workspace layout; the struct's layout for the binding. */
#include <math.h>
#include <stddef.h>

#include "laws.h"
#include "lawparts.h"

int64_t rc_law_carve(const rc_robot *d, double *work, rc_law_scratch *ls)
{
    const int64_t n = d->n, m = d->m_pos + 3 * d->orient, pk = d->pk, pd = d->pd;
    rc_scratch robot;
    const int64_t robot_size = rc_layout(d, NULL, &robot);
    double **arrays[] = {&ls->ahat_k, &ls->ahat_k_dot, &ls->J, &ls->J_dot, &ls->J_a,
                         &ls->qr_d, &ls->qr_dd, &ls->s, &ls->nu, &ls->nu_dot, &ls->n1, &ls->n2,
                         &ls->n3, &ls->n4, &ls->n5, &ls->Y_k, &ls->Y_d, &ls->k1, &ls->k2,
                         &ls->k3, &ls->k4, &ls->k5, &ls->d1, &ls->d2, &ls->J_p, &ls->J_i, &ls->K_l, &ls->J_k};
    const int64_t sizes[] = {pk, pk, m * n, m * n, m * n, n, n, n, n, n, n, n, n, n, n, m * pk,
                             n * pd, pk, pk, pk, pk, pk, pd, pd, m * n, m * n, n * n, m * n};
    int64_t offset = robot_size;
    if (work != NULL)
        ls->robot = work;
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        if (work != NULL)
            *arrays[k] = work + offset;
        offset += sizes[k];
    }
    return offset;
}

RC_API int64_t rc_law_workspace_size(const rc_robot *d)
{
    rc_law_scratch ls;
    return rc_law_carve(d, NULL, &ls);
}

/* diag = [dx, dx', s, det, projected] (common.py, write_diagnostics) */
static void write_diagnostics(const rc_robot *d, double *diag, const rc_reference *ref,
                              const double *s, int64_t projected)
{
    const int64_t n = d->n, m = d->m_pos + 3 * d->orient;
    rc_copy(diag, ref->dx, m);
    rc_copy(diag + m, ref->dx_dot, m);
    rc_copy(diag + 2 * m, s, n);
    diag[2 * m + n] = ref->det;
    diag[2 * m + n + 1] = (double)projected;
}

/* A step refused for a near-singular J_hat: u = nan, estimates kept (common.py). */
static int64_t singular_step(const rc_robot *d, const rc_law *p, const double *theta, double *u,
                             double *theta_next, double *diag, const rc_reference *ref,
                             const rc_law_scratch *ls)
{
    rc_fill(u, d->n, NAN);
    rc_copy(theta_next, theta, p->p_d + d->pk);
    write_diagnostics(d, diag, ref, ls->s, ref->restored);
    return RC_SINGULAR;
}

/* OK if u and theta_next are finite, NONFINITE otherwise (common.py, finite_status). */
static int64_t finite_status(const rc_robot *d, const rc_law *p, const double *u,
                             const double *theta_next)
{
    for (int64_t i = 0; i < d->n; i++)
        if (!isfinite(u[i]))
            return RC_NONFINITE;
    for (int64_t i = 0; i < p->p_d + d->pk; i++)
        if (!isfinite(theta_next[i]))
            return RC_NONFINITE;
    return RC_OK;
}

/* theta_{k+1} = [ahat_d - h Gamma_d Y_d^T s, projected ahat_k + h ahat_k'] (update.py). */
static int64_t finish_torque(const rc_robot *d, const rc_law *p, const rc_reference *ref,
                             const double *ahat_d, const double *Yd, double h, const double *u,
                             double *theta_next, double *diag, const rc_law_scratch *ls)
{
    const int64_t n = d->n, pd = p->p_d;
    rc_mat_t_vec(n, pd, Yd, ls->s, ls->d1);
    rc_mat_vec(pd, pd, p->Gamma_d, ls->d1, ls->d2);
    for (int64_t i = 0; i < pd; i++)
        theta_next[i] = ahat_d[i] - h * ls->d2[i];                     /* (12), (22) */
    const int64_t projected = rc_project_rate(d, p, ref->q, ref->ahat_k, ls->ahat_k_dot, h,
                                              theta_next + pd, ls);
    write_diagnostics(d, diag, ref, ls->s, ref->restored | projected);
    return finite_status(d, p, u, theta_next);
}

/* theta_{k+1} = projected ahat_k + h ahat_k' (update.py, the kinematic schemes). */
static int64_t finish_kinematic(const rc_robot *d, const rc_law *p, const rc_reference *ref,
                                double h, const double *u, double *theta_next, double *diag,
                                const rc_law_scratch *ls)
{
    const int64_t projected = rc_project_rate(d, p, ref->q, ref->ahat_k, ls->ahat_k_dot, h,
                                              theta_next, ls);
    write_diagnostics(d, diag, ref, ls->s, ref->restored | projected);
    return finite_status(d, p, u, theta_next);
}

/* tau = -K s + Y_d ahat_d (11), on the regressor Yd. */
static void feedback_torque(const rc_robot *d, const rc_law *p, const double *Yd,
                            const double *ahat_d, double *u, const rc_law_scratch *ls)
{
    const int64_t n = d->n;
    rc_mat_vec(n, n, p->K, ls->s, ls->n1);
    rc_mat_vec(n, p->p_d, Yd, ahat_d, ls->n2);
    for (int64_t i = 0; i < n; i++)
        u[i] = -ls->n1[i] + ls->n2[i];
}

RC_API int64_t rc_controller1(const rc_robot *d, const rc_law *p, const double *theta,
                              const double *y, const double *r, double h, double *u,
                              double *theta_next, double *diag, double *work)
{
    rc_law_scratch ls;
    rc_reference ref;
    rc_law_carve(d, work, &ls);
    rc_inverse_reference(d, p, theta + p->p_d, y, r, 0, 1, &ref, &ls);
    if (ref.singular)
        return singular_step(d, p, theta, u, theta_next, diag, &ref, &ls);
    rc_Y_d(d, ref.q, ref.qd, ls.qr_d, ls.qr_dd, ls.Y_d, ls.robot);
    feedback_torque(d, p, ls.Y_d, theta, u, &ls);                      /* (11) */
    return finish_torque(d, p, &ref, theta, ls.Y_d, h, u, theta_next, diag, &ls);
}

RC_API int64_t rc_controller2(const rc_robot *d, const rc_law *p, const double *theta,
                              const double *y, const double *r, double h, double *u,
                              double *theta_next, double *diag, double *work)
{
    rc_law_scratch ls;
    rc_reference ref;
    rc_law_carve(d, work, &ls);
    rc_mixed_reference(d, p, theta + p->p_d, y, r, 1, &ref, &ls);
    if (ref.singular)
        return singular_step(d, p, theta, u, theta_next, diag, &ref, &ls);
    rc_Y_d(d, ref.q, ref.qd, ls.qr_d, ls.qr_dd, ls.Y_d, ls.robot);
    feedback_torque(d, p, ls.Y_d, theta, u, &ls);                      /* (11) */
    return finish_torque(d, p, &ref, theta, ls.Y_d, h, u, theta_next, diag, &ls);
}

RC_API int64_t rc_estimated_inertia(const rc_robot *d, const rc_law *p, const double *theta,
                                    const double *y, const double *r, double h, double *u,
                                    double *theta_next, double *diag, double *work)
{
    rc_law_scratch ls;
    rc_reference ref;
    rc_law_carve(d, work, &ls);
    rc_inverse_reference(d, p, theta + p->p_d, y, r, 0, 1, &ref, &ls);
    if (ref.singular)
        return singular_step(d, p, theta, u, theta_next, diag, &ref, &ls);
    for (int64_t i = 0; i < d->n; i++)
        ls.n3[i] = ls.qr_dd[i] - p->lambda_c * ls.s[i];
    rc_Y_d(d, ref.q, ref.qd, ls.qr_d, ls.n3, ls.Y_d, ls.robot);
    rc_mat_vec(d->n, p->p_d, ls.Y_d, theta, u);                        /* (11) with (21) */
    return finish_torque(d, p, &ref, theta, ls.Y_d, h, u, theta_next, diag, &ls);
}

RC_API int64_t rc_transpose_jacobian(const rc_robot *d, const rc_law *p, const double *theta,
                                     const double *y, const double *r, double h, double *u,
                                     double *theta_next, double *diag, double *work)
{
    const int64_t n = d->n, m = d->m_pos + 3 * d->orient;
    double Js[RC_MAX_TASK], KJs[RC_MAX_TASK];
    rc_law_scratch ls;
    rc_reference ref;
    rc_law_carve(d, work, &ls);
    rc_inverse_reference(d, p, theta + p->p_d, y, r, 1, 1, &ref, &ls);
    if (ref.singular)
        return singular_step(d, p, theta, u, theta_next, diag, &ref, &ls);
    rc_Y_d(d, ref.q, ref.qd, ls.qr_d, ls.qr_dd, ls.Y_d, ls.robot);
    rc_mat_vec(m, n, ls.J, ls.s, Js);
    rc_mat_vec(m, m, p->K, Js, KJs);
    rc_mat_t_vec(m, n, ls.J, KJs, ls.n1);
    rc_mat_vec(n, p->p_d, ls.Y_d, theta, ls.n2);
    if (m == n || rc_is_zero(n * n, p->K_null)) {
        for (int64_t i = 0; i < n; i++)
            u[i] = -ls.n1[i] + ls.n2[i];             /* -J_hat^T K J_hat s + Y_d ahat_d */
        return finish_torque(d, p, &ref, theta, ls.Y_d, h, u, theta_next, diag, &ls);
    }
    rc_null_damping(m, n, ls.J, p->K_null, ls.s, ls.n3, &ls);  /* the redundant arm's D s */
    for (int64_t i = 0; i < n; i++)
        u[i] = -ls.n1[i] - ls.n3[i] + ls.n2[i];
    return finish_torque(d, p, &ref, theta, ls.Y_d, h, u, theta_next, diag, &ls);
}

RC_API int64_t rc_velocity_controller1(const rc_robot *d, const rc_law *p, const double *theta,
                                       const double *y, const double *r, double h, double *u,
                                       double *theta_next, double *diag, double *work)
{
    rc_law_scratch ls;
    rc_reference ref;
    rc_law_carve(d, work, &ls);
    rc_inverse_reference(d, p, theta, y, r, 0, 0, &ref, &ls);
    if (ref.singular)
        return singular_step(d, p, theta, u, theta_next, diag, &ref, &ls);
    rc_copy(u, ls.qr_d, d->n);                                         /* qd_cmd = qr_d (6) */
    return finish_kinematic(d, p, &ref, h, u, theta_next, diag, &ls);
}

RC_API int64_t rc_velocity_controller2(const rc_robot *d, const rc_law *p, const double *theta,
                                       const double *y, const double *r, double h, double *u,
                                       double *theta_next, double *diag, double *work)
{
    rc_law_scratch ls;
    rc_reference ref;
    rc_law_carve(d, work, &ls);
    rc_mixed_reference(d, p, theta, y, r, 0, &ref, &ls);
    if (ref.singular)
        return singular_step(d, p, theta, u, theta_next, diag, &ref, &ls);
    rc_copy(u, ls.qr_d, d->n);                                         /* qd_cmd = qr_d (a8) */
    return finish_kinematic(d, p, &ref, h, u, theta_next, diag, &ls);
}

typedef int64_t (*rc_law_function)(const rc_robot *, const rc_law *, const double *,
                                   const double *, const double *, double, double *, double *,
                                   double *, double *);

RC_API int64_t rc_law_step(const rc_robot *d, const rc_law *p, const double *theta,
                           const double *y, const double *r, double h, double *u,
                           double *theta_next, double *diag, double *work)
{
    static const rc_law_function laws[RC_LAWS] = {
        rc_controller1, rc_controller2, rc_estimated_inertia, rc_transpose_jacobian,
        rc_velocity_controller1, rc_velocity_controller2};
    if (p->law >= 0 && p->law < RC_LAWS)
        return laws[p->law](d, p, theta, y, r, h, u, theta_next, diag, work);
    const int64_t m = d->m_pos + 3 * d->orient;
    rc_fill(u, d->n, NAN);
    rc_fill(theta_next, p->p_d + d->pk, NAN);
    rc_fill(diag, 2 * m + d->n + 2, NAN);
    diag[2 * m + d->n + 1] = 0.0; /* "projected" is an integer column */
    return RC_NONFINITE;
}

#define RC_LAW_FIELDS(X)                                                                   \
    X(law) X(p_d) X(K) X(K_null) X(lambda_c) X(alpha) X(beta) X(Gamma_d) X(Gamma_k) X(projection)    \
    X(lower) X(upper) X(det_floor) X(posture) X(k_null) X(q_posture) X(floor) X(damping)

#define RC_LAW_OFFSET(field) (int64_t)offsetof(rc_law, field),

RC_API int64_t rc_law_layout(int64_t *out, int64_t capacity)
{
    const int64_t layout[] = {(int64_t)sizeof(rc_law), RC_LAW_FIELDS(RC_LAW_OFFSET)};
    const int64_t count = (int64_t)(sizeof layout / sizeof layout[0]);
    for (int64_t k = 0; k < count && k < capacity; k++)
        out[k] = layout[k];
    return count;
}
