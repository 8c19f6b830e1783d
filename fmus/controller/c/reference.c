/* The joint reference every law builds before it acts (controller/laws/reference.py,
 * controller/laws/common.py), in two families:
 *   inverse:  qr_d = J_hat^-1 (xd_d - alpha dx)                                   (6)
 *             qr_dd = J_hat^-1 (xdd_d - alpha dx' - J_hat' qr_d)                  (7)
 *             ahat_k' = Gamma_k Y_k^T(q, v) [(beta/alpha) dx' + dx], v = qr_d     (13)
 *                       (v = qd for the transpose-Jacobian baseline)
 *   mixed:    qr_d = J_hat^-1 xd_d - alpha J_hat^T dx                             (a8)
 *             qr_dd = its time derivative
 *             ahat_k' = Gamma_k Y_k^T(q, qd) dx                                   (a10)
 * with s = qd - qr_d (8) and the analytic J_hat' = dJ/dt(q, qd, ahat_k) + J(q, ahat_k'). */
#include <math.h>

#include "law.h"

#define N ROBOT_N
#define NK ROBOT_NK

/* The parts of a reference that exist before J_hat is known: the errors and the estimate
 * inside the admissible set; then J_hat, its factors and the singularity verdict. */
static void begin(const LawGains *g, const double ahat_k[], const double y[],
                  const double r[], Reference *ref) {
    const double *x = y + 2 * N, *xd = y + 3 * N, *x_d = r, *xd_d = r + N;
    ref->q = y;
    ref->qd = y + N;
    ref->restored = restore_estimate(&g->projection, ref->q, ahat_k, ref->ahat_k);
    for (int i = 0; i < N; i++) {
        ref->dx[i] = x[i] - x_d[i];
        ref->dx_dot[i] = xd[i] - xd_d[i];
    }
    robot_jacobian(ref->q, ref->ahat_k, ref->J_hat);
    ref->det_J_hat = lu_factor(ref->J_hat, ref->LU, ref->piv);
    ref->singular = is_near_singular(ref->J_hat, ref->det_J_hat);
    if (!ref->singular) return;
    for (int i = 0; i < NK; i++) ref->ahat_k_dot[i] = NAN;
    for (int i = 0; i < N; i++) ref->qr_d[i] = ref->qr_dd[i] = ref->s[i] = NAN;
}

/* ahat_k' = Gamma_k Y_k(q, v)^T e */
static void kinematic_rate(const LawGains *g, const double q[], const double v[],
                           const double e[], double rate[]) {
    double Yk[N * NK], Yt_e[NK];
    robot_Y_k(q, v, Yk);
    rmatvec(N, NK, Yk, e, Yt_e);
    matvec(NK, NK, g->Gamma_k, Yt_e, rate);
}

/* J_hat' = dJ/dt at fixed ahat_k + J(q, ahat_k'): the second term is the estimates' motion. */
static void jacobian_hat_dot(const Reference *ref, double J_hat_dot[]) {
    double Jd[N * N], Ja[N * N];
    robot_jacobian_dot(ref->q, ref->qd, ref->ahat_k, Jd);
    robot_jacobian(ref->q, ref->ahat_k_dot, Ja);
    for (int i = 0; i < N * N; i++) J_hat_dot[i] = Jd[i] + Ja[i];
}

static void sliding_vector(Reference *ref) {
    for (int i = 0; i < N; i++) ref->s[i] = ref->qd[i] - ref->qr_d[i];
}

void inverse_reference(const LawGains *g, const double ahat_k[], const double y[],
                       const double r[], bool rate_on_qd, bool acceleration, Reference *ref) {
    const double *xd_d = r + N, *xdd_d = r + 2 * N;
    double xr_d[N], e[N], J_hat_dot[N * N], Jq[N], xr_dd[N];
    begin(g, ahat_k, y, r, ref);
    if (ref->singular) return;
    for (int i = 0; i < N; i++) xr_d[i] = xd_d[i] - g->alpha * ref->dx[i];
    lu_solve(ref->LU, ref->piv, xr_d, ref->qr_d);                                  /* (6) */
    const double ratio = g->beta / g->alpha;
    for (int i = 0; i < N; i++) e[i] = ratio * ref->dx_dot[i] + ref->dx[i];
    kinematic_rate(g, ref->q, rate_on_qd ? ref->qd : ref->qr_d, e, ref->ahat_k_dot); /* (13) */
    if (acceleration) {
        jacobian_hat_dot(ref, J_hat_dot);
        for (int i = 0; i < N; i++) xr_dd[i] = xdd_d[i] - g->alpha * ref->dx_dot[i];
        matvec(N, N, J_hat_dot, ref->qr_d, Jq);
        for (int i = 0; i < N; i++) xr_dd[i] = xr_dd[i] - Jq[i];
        lu_solve(ref->LU, ref->piv, xr_dd, ref->qr_dd);                            /* (7) */
    } else {
        for (int i = 0; i < N; i++) ref->qr_dd[i] = NAN;
    }
    sliding_vector(ref);                                                           /* (8) */
}

/* d/dt (a8) = J_hat^-1 (xdd_d - J_hat' J_hat^-1 xd_d) - alpha (J_hat'^T dx + J_hat^T dx') */
static void mixed_acceleration(const Reference *ref, double alpha, const double xd_d[],
                               const double xdd_d[], double qr_dd[]) {
    double J_hat_dot[N * N], inv_xd[N], Jv[N], b[N], first[N], a1[N], a2[N];
    jacobian_hat_dot(ref, J_hat_dot);
    lu_solve(ref->LU, ref->piv, xd_d, inv_xd);
    matvec(N, N, J_hat_dot, inv_xd, Jv);
    for (int i = 0; i < N; i++) b[i] = xdd_d[i] - Jv[i];
    lu_solve(ref->LU, ref->piv, b, first);
    rmatvec(N, N, J_hat_dot, ref->dx, a1);
    rmatvec(N, N, ref->J_hat, ref->dx_dot, a2);
    for (int i = 0; i < N; i++) qr_dd[i] = first[i] - alpha * (a1[i] + a2[i]);
}

void mixed_reference(const LawGains *g, const double ahat_k[], const double y[],
                     const double r[], bool acceleration, Reference *ref) {
    const double *xd_d = r + N, *xdd_d = r + 2 * N;
    double inv_xd[N], Jt_dx[N];
    begin(g, ahat_k, y, r, ref);
    if (ref->singular) return;
    lu_solve(ref->LU, ref->piv, xd_d, inv_xd);
    rmatvec(N, N, ref->J_hat, ref->dx, Jt_dx);
    for (int i = 0; i < N; i++) ref->qr_d[i] = inv_xd[i] - g->alpha * Jt_dx[i];    /* (a8) */
    kinematic_rate(g, ref->q, ref->qd, ref->dx, ref->ahat_k_dot);                  /* (a10) */
    if (acceleration) {
        mixed_acceleration(ref, g->alpha, xd_d, xdd_d, ref->qr_dd);
    } else {
        for (int i = 0; i < N; i++) ref->qr_dd[i] = NAN;
    }
    sliding_vector(ref);                                                           /* (8) */
}
