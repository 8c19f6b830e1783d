/* The joint reference of every law, in two families: the twin of
 * controller/laws/kernels/reference.py and of the pieces of common.py it uses.
 *
 * Results go to ref and to the reference's arrays of the scratch: ls->ahat_k, ls->ahat_k_dot,
 * ls->J (J_hat), ls->qr_d, ls->qr_dd, ls->s; ls->J_dot holds J_hat' when computed.
 */
#include <math.h>

#include "lawparts.h"

/* The rotation vector of R(qa) R(qb)^T from unit quaternions (w, x, y, z) (common.py). */
static void rotation_error(const double *qa, const double *qb, double *out)
{
    double w = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3];
    double v[3];
    v[0] = -qa[0] * qb[1] + qa[1] * qb[0] - qa[2] * qb[3] + qa[3] * qb[2];
    v[1] = -qa[0] * qb[2] + qa[1] * qb[3] + qa[2] * qb[0] - qa[3] * qb[1];
    v[2] = -qa[0] * qb[3] - qa[1] * qb[2] + qa[2] * qb[1] + qa[3] * qb[0];
    if (w < 0.0) {
        w = -w;
        for (int c = 0; c < 3; c++)
            v[c] = -v[c];
    }
    const double norm = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double factor = norm > 0.0 ? 2.0 * atan2(norm, w) / norm : 2.0 / w;
    for (int c = 0; c < 3; c++)
        out[c] = factor * v[c];
}

/* dx = x - x_d (positions; the rotation vector of R R_d^T), dx' = xd - xd_d (common.py). */
static void task_error(const rc_robot *d, const double *x, const double *xd, const double *x_d,
                       const double *xd_d, rc_reference *ref)
{
    const int64_t mp = d->m_pos, m = d->m_pos + 3 * d->orient;
    for (int64_t i = 0; i < mp; i++)
        ref->dx[i] = x[i] - x_d[i];
    if (d->orient)
        rotation_error(x + mp, x_d + mp, ref->dx + mp);
    for (int64_t i = 0; i < m; i++)
        ref->dx_dot[i] = xd[i] - xd_d[i];
}

/* ahat_k' = Gamma_k Y_k(q, v)^T e into ls->ahat_k_dot (common.py, kinematic_rate). */
static void kinematic_rate(const rc_robot *d, const rc_law *p, const double *q, const double *v,
                           const double *e, const rc_law_scratch *ls)
{
    const int64_t m = d->m_pos + 3 * d->orient;
    rc_Y_k(d, q, v, ls->Y_k, ls->robot);
    rc_mat_t_vec(m, d->pk, ls->Y_k, e, ls->k4);
    rc_mat_vec(d->pk, d->pk, p->Gamma_k, ls->k4, ls->ahat_k_dot);
}

/* J_hat' = dJ/dt(q, qd, ahat_k) + J(q, ahat_k') in the position rows, into ls->J_dot. */
static void jacobian_hat_dot(const rc_robot *d, const double *q, const double *qd,
                             const rc_law_scratch *ls)
{
    const int64_t n = d->n;
    rc_jacobian_dot(d, q, qd, ls->ahat_k, ls->J_dot, ls->robot);
    rc_jacobian(d, q, ls->ahat_k_dot, ls->J_a, ls->robot);
    for (int64_t r = 0; r < d->m_pos; r++)
        for (int64_t j = 0; j < n; j++)
            ls->J_dot[r * n + j] += ls->J_a[r * n + j];
}

/* The start of both references: q, qd, the restored estimate, the errors. */
static void begin(const rc_robot *d, const rc_law *p, const double *ahat_k_in, const double *y,
                  const double *r, rc_reference *ref, const rc_law_scratch *ls)
{
    const int64_t n = d->n, nx = d->m_pos + 4 * d->orient;
    ref->q = y;
    ref->qd = y + n;
    ref->restored = rc_restore(d, p, ref->q, ahat_k_in, ls->ahat_k, ls);
    ref->ahat_k = ls->ahat_k;
    task_error(d, y + 2 * n, y + 2 * n + nx, r, r + nx, ref);
    ref->singular = 0;
}

/* A near-singular J_hat: the rate, qr_d, qr_dd and s are nan (reference.py, _singular). */
static void singular(const rc_robot *d, double det, rc_reference *ref, const rc_law_scratch *ls)
{
    ref->det = det;
    ref->singular = 1;
    rc_fill(ls->ahat_k_dot, d->pk, NAN);
    rc_fill(ls->qr_d, d->n, NAN);
    rc_fill(ls->qr_dd, d->n, NAN);
    rc_fill(ls->s, d->n, NAN);
}

/* s = qd - qr_d (8) */
static void sliding(const rc_robot *d, rc_reference *ref, const rc_law_scratch *ls)
{
    for (int64_t i = 0; i < d->n; i++)
        ls->s[i] = ref->qd[i] - ls->qr_d[i];
}

/* e = (beta / alpha) dx' + dx, the error of (13). */
static void weighted_error(int64_t m, const rc_law *p, const rc_reference *ref, double *e)
{
    const double ratio = p->beta / p->alpha;
    for (int64_t i = 0; i < m; i++)
        e[i] = ratio * ref->dx_dot[i] + ref->dx[i];
}

static void inverse_square(const rc_robot *d, const rc_law *p, const double *r, int rate_on_qd,
                           int acceleration, rc_reference *ref, const rc_law_scratch *ls)
{
    const int64_t n = d->n, m = n, nx = d->m_pos + 4 * d->orient;
    const double *xd_d = r + nx, *xdd_d = r + nx + m;
    double LU[RC_MAX_TASK * RC_MAX_TASK], b[RC_MAX_TASK], e[RC_MAX_TASK], Jq[RC_MAX_TASK];
    int64_t piv[RC_MAX_TASK];
    rc_jacobian(d, ref->q, ref->ahat_k, ls->J, ls->robot);
    const double det = rc_lu_factor(m, ls->J, LU, piv);
    if (rc_is_near_singular(m, n, ls->J, det)) {
        singular(d, det, ref, ls);
        return;
    }
    ref->det = det;
    for (int64_t i = 0; i < m; i++)
        b[i] = xd_d[i] - p->alpha * ref->dx[i];
    rc_lu_solve(m, LU, piv, b, ls->qr_d);                              /* (6) */
    weighted_error(m, p, ref, e);
    kinematic_rate(d, p, ref->q, rate_on_qd ? ref->qd : ls->qr_d, e, ls);  /* (13) */
    if (acceleration) {
        jacobian_hat_dot(d, ref->q, ref->qd, ls);
        rc_mat_vec(m, n, ls->J_dot, ls->qr_d, Jq);
        for (int64_t i = 0; i < m; i++)
            b[i] = (xdd_d[i] - p->alpha * ref->dx_dot[i]) - Jq[i];
        rc_lu_solve(m, LU, piv, b, ls->qr_dd);                         /* (7) */
    } else {
        rc_fill(ls->qr_dd, n, NAN);
    }
    sliding(d, ref, ls);
}

static void inverse_redundant(const rc_robot *d, const rc_law *p, const double *r,
                              int rate_on_qd, int acceleration, rc_reference *ref,
                              const rc_law_scratch *ls)
{
    const int64_t n = d->n, m = d->m_pos + 3 * d->orient, nx = d->m_pos + 4 * d->orient;
    const double *xd_d = r + nx, *xdd_d = r + nx + m;
    double b[RC_MAX_TASK], e[RC_MAX_TASK], g[RC_MAX_TASK];
    rc_factored F;
    rc_jacobian(d, ref->q, ref->ahat_k, ls->J, ls->robot);
    rc_factor(m, n, ls->J, p, &F);
    if (F.singular) {
        singular(d, F.w, ref, ls);
        return;
    }
    ref->det = F.w;
    rc_null_motion(n, p, ref->q, ref->qd, ls->nu, ls->nu_dot);
    for (int64_t i = 0; i < m; i++)
        b[i] = xd_d[i] - p->alpha * ref->dx[i];
    rc_redundant_velocity(m, n, &F, b, ls->nu, ls->qr_d, g, ls->n3);
    weighted_error(m, p, ref, e);
    kinematic_rate(d, p, ref->q, rate_on_qd ? ref->qd : ls->qr_d, e, ls);
    if (acceleration) {
        jacobian_hat_dot(d, ref->q, ref->qd, ls);
        for (int64_t i = 0; i < m; i++)
            b[i] = xdd_d[i] - p->alpha * ref->dx_dot[i];
        rc_redundant_acceleration(m, n, &F, ls->J_dot, g, b, ls->nu, ls->nu_dot, ls->qr_dd,
                                  ls);
    } else {
        rc_fill(ls->qr_dd, n, NAN);
    }
    sliding(d, ref, ls);
}

void rc_inverse_reference(const rc_robot *d, const rc_law *p, const double *ahat_k_in,
                          const double *y, const double *r, int rate_on_qd, int acceleration,
                          rc_reference *ref, const rc_law_scratch *ls)
{
    begin(d, p, ahat_k_in, y, r, ref, ls);
    if (d->m_pos + 3 * d->orient == d->n)
        inverse_square(d, p, r, rate_on_qd, acceleration, ref, ls);
    else
        inverse_redundant(d, p, r, rate_on_qd, acceleration, ref, ls);
}

/* qr_dd of the mixed reference, square: J^-1 (xdd_d - J' J^-1 xd_d) - alpha (J'^T dx + J^T dx'). */
static void mixed_square_acceleration(const rc_robot *d, const rc_law *p, const double *LU,
                                      const int64_t *piv, const double *xd_d,
                                      const double *xdd_d, const rc_reference *ref,
                                      const rc_law_scratch *ls)
{
    const int64_t n = d->n, m = n;
    double inv_xd[RC_MAX_TASK], b[RC_MAX_TASK], Jx[RC_MAX_TASK], first[RC_MAX_TASK];
    rc_lu_solve(m, LU, piv, xd_d, inv_xd);
    rc_mat_vec(m, n, ls->J_dot, inv_xd, Jx);
    for (int64_t i = 0; i < m; i++)
        b[i] = xdd_d[i] - Jx[i];
    rc_lu_solve(m, LU, piv, b, first);
    rc_mat_t_vec(m, n, ls->J_dot, ref->dx, ls->n1);
    rc_mat_t_vec(m, n, ls->J, ref->dx_dot, ls->n2);
    for (int64_t j = 0; j < n; j++)
        ls->qr_dd[j] = first[j] - p->alpha * (ls->n1[j] + ls->n2[j]);
}

static void mixed_square(const rc_robot *d, const rc_law *p, const double *r, int acceleration,
                         rc_reference *ref, const rc_law_scratch *ls)
{
    const int64_t n = d->n, m = n, nx = d->m_pos + 4 * d->orient;
    const double *xd_d = r + nx, *xdd_d = r + nx + m;
    double LU[RC_MAX_TASK * RC_MAX_TASK], inv_xd[RC_MAX_TASK];
    int64_t piv[RC_MAX_TASK];
    rc_jacobian(d, ref->q, ref->ahat_k, ls->J, ls->robot);
    const double det = rc_lu_factor(m, ls->J, LU, piv);
    if (rc_is_near_singular(m, n, ls->J, det)) {
        singular(d, det, ref, ls);
        return;
    }
    ref->det = det;
    rc_lu_solve(m, LU, piv, xd_d, inv_xd);
    rc_mat_t_vec(m, n, ls->J, ref->dx, ls->n1);
    for (int64_t j = 0; j < n; j++)
        ls->qr_d[j] = inv_xd[j] - p->alpha * ls->n1[j];                /* (a8) */
    kinematic_rate(d, p, ref->q, ref->qd, ref->dx, ls);                /* (a10) */
    if (acceleration) {
        jacobian_hat_dot(d, ref->q, ref->qd, ls);
        mixed_square_acceleration(d, p, LU, piv, xd_d, xdd_d, ref, ls);
    } else {
        rc_fill(ls->qr_dd, n, NAN);
    }
    sliding(d, ref, ls);
}

static void mixed_redundant(const rc_robot *d, const rc_law *p, const double *r,
                            int acceleration, rc_reference *ref, const rc_law_scratch *ls)
{
    const int64_t n = d->n, m = d->m_pos + 3 * d->orient, nx = d->m_pos + 4 * d->orient;
    const double *xd_d = r + nx, *xdd_d = r + nx + m;
    double g[RC_MAX_TASK];
    rc_factored F;
    rc_jacobian(d, ref->q, ref->ahat_k, ls->J, ls->robot);
    rc_factor(m, n, ls->J, p, &F);
    if (F.singular) {
        singular(d, F.w, ref, ls);
        return;
    }
    ref->det = F.w;
    rc_null_motion(n, p, ref->q, ref->qd, ls->nu, ls->nu_dot);
    rc_redundant_velocity(m, n, &F, xd_d, ls->nu, ls->qr_d, g, ls->n3);
    rc_mat_t_vec(m, n, ls->J, ref->dx, ls->n1);
    for (int64_t j = 0; j < n; j++)
        ls->qr_d[j] -= p->alpha * ls->n1[j];
    kinematic_rate(d, p, ref->q, ref->qd, ref->dx, ls);
    if (acceleration) {
        jacobian_hat_dot(d, ref->q, ref->qd, ls);
        rc_redundant_acceleration(m, n, &F, ls->J_dot, g, xdd_d, ls->nu, ls->nu_dot,
                                  ls->qr_dd, ls);
        rc_mat_t_vec(m, n, ls->J_dot, ref->dx, ls->n1);
        rc_mat_t_vec(m, n, ls->J, ref->dx_dot, ls->n2);
        for (int64_t j = 0; j < n; j++)
            ls->qr_dd[j] -= p->alpha * (ls->n1[j] + ls->n2[j]);
    } else {
        rc_fill(ls->qr_dd, n, NAN);
    }
    sliding(d, ref, ls);
}

void rc_mixed_reference(const rc_robot *d, const rc_law *p, const double *ahat_k_in,
                        const double *y, const double *r, int acceleration, rc_reference *ref,
                        const rc_law_scratch *ls)
{
    begin(d, p, ahat_k_in, y, r, ref, ls);
    if (d->m_pos + 3 * d->orient == d->n)
        mixed_square(d, p, r, acceleration, ref, ls);
    else
        mixed_redundant(d, p, r, acceleration, ref, ls);
}
