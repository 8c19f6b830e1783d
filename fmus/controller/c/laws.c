/* The six laws of the paper (the modules of controller/laws), each one step over a joint
 * reference:
 *   controller1          tau = -K s + Y_d(q, qd, qr_d, qr_dd) ahat_d                 (11)
 *   controller2          the same with the mixed reference (a8), (a10)
 *   estimated_inertia    tau = Y_d(q, qd, qr_d, qr_dd - lambda_c s) ahat_d           (21)
 *   transpose_jacobian   tau = -J_hat^T K J_hat s + Y_d ahat_d (Cheah et al. 2006)
 *   velocity_controller1 qd_cmd = qr_d of (6), ahat_k by (13)                 (Remark 3)
 *   velocity_controller2 qd_cmd = qr_d of (a8), ahat_k by (a10)               (Remark 3)
 * The torque laws adapt ahat_d' = -Gamma_d Y_d^T s (12), (22) with their own regressor. */
#include <math.h>

#include "law.h"

#define N ROBOT_N
#define NK ROBOT_NK
#define ND ROBOT_ND

static void write_diagnostics(const Reference *ref, int projected, double diag[]) {
    for (int i = 0; i < N; i++) {
        diag[i] = ref->dx[i];
        diag[N + i] = ref->dx_dot[i];
        diag[2 * N + i] = ref->s[i];
    }
    diag[3 * N] = ref->det_J_hat;
    diag[3 * N + 1] = (double)projected;
}

static int finite_status(const double u[], const double theta_next[], int n_theta) {
    for (int i = 0; i < N; i++)
        if (!isfinite(u[i])) return LAW_NONFINITE;
    for (int i = 0; i < n_theta; i++)
        if (!isfinite(theta_next[i])) return LAW_NONFINITE;
    return LAW_OK;
}

/* A step refused because J_hat is near-singular: u = nan, the estimates kept. */
static int singular_step(const Reference *ref, const double theta[], int n_theta, double u[],
                         double theta_next[], double diag[]) {
    for (int i = 0; i < N; i++) u[i] = NAN;
    for (int i = 0; i < n_theta; i++) theta_next[i] = theta[i];
    write_diagnostics(ref, ref->restored, diag);
    return LAW_SINGULAR;
}

/* theta_{k+1} = [ahat_d - h Gamma_d Y_d^T s, projected ahat_k + h ahat_k'] (12), (13). */
static int finish_torque(const LawGains *g, const Reference *ref, const double ahat_d[],
                         const double Yd[], double h, const double u[], double theta_next[],
                         double diag[]) {
    double Yt_s[ND], rate[ND];
    rmatvec(N, ND, Yd, ref->s, Yt_s);
    matvec(ND, ND, g->Gamma_d, Yt_s, rate);
    for (int i = 0; i < ND; i++) theta_next[i] = ahat_d[i] - h * rate[i];
    const int projected = project_rate(&g->projection, ref->q, ref->ahat_k, ref->ahat_k_dot,
                                       h, theta_next + ND);
    write_diagnostics(ref, ref->restored | projected, diag);
    return finite_status(u, theta_next, ND + NK);
}

static int finish_kinematic(const LawGains *g, const Reference *ref, double h, const double u[],
                            double theta_next[], double diag[]) {
    const int projected = project_rate(&g->projection, ref->q, ref->ahat_k, ref->ahat_k_dot,
                                       h, theta_next);
    write_diagnostics(ref, ref->restored | projected, diag);
    return finite_status(u, theta_next, NK);
}

/* u = -K s + Y_d ahat_d (11), with the reference already built. */
static int feedback_plus_regressor(const LawGains *g, const Reference *ref,
                                   const double theta[], double h, double u[],
                                   double theta_next[], double diag[]) {
    double Yd[N * ND], Ks[N], Ya[N];
    robot_Y_d(ref->q, ref->qd, ref->qr_d, ref->qr_dd, Yd);
    matvec(N, N, g->K, ref->s, Ks);
    matvec(N, ND, Yd, theta, Ya);
    for (int i = 0; i < N; i++) u[i] = -Ks[i] + Ya[i];
    return finish_torque(g, ref, theta, Yd, h, u, theta_next, diag);
}

int controller1_step(const LawGains *g, const double theta[], const double y[],
                     const double r[], double h, double u[], double theta_next[],
                     double diag[]) {
    Reference ref;
    inverse_reference(g, theta + ND, y, r, false, true, &ref);
    if (ref.singular) return singular_step(&ref, theta, ND + NK, u, theta_next, diag);
    return feedback_plus_regressor(g, &ref, theta, h, u, theta_next, diag);
}

int controller2_step(const LawGains *g, const double theta[], const double y[],
                     const double r[], double h, double u[], double theta_next[],
                     double diag[]) {
    Reference ref;
    mixed_reference(g, theta + ND, y, r, true, &ref);
    if (ref.singular) return singular_step(&ref, theta, ND + NK, u, theta_next, diag);
    return feedback_plus_regressor(g, &ref, theta, h, u, theta_next, diag);
}

int estimated_inertia_step(const LawGains *g, const double theta[], const double y[],
                           const double r[], double h, double u[], double theta_next[],
                           double diag[]) {
    Reference ref;
    double qr_dd_star[N], Yd_star[N * ND];
    inverse_reference(g, theta + ND, y, r, false, true, &ref);
    if (ref.singular) return singular_step(&ref, theta, ND + NK, u, theta_next, diag);
    for (int i = 0; i < N; i++) qr_dd_star[i] = ref.qr_dd[i] - g->lambda_c * ref.s[i];
    robot_Y_d(ref.q, ref.qd, ref.qr_d, qr_dd_star, Yd_star);
    matvec(N, ND, Yd_star, theta, u);                                    /* (11) with (21) */
    return finish_torque(g, &ref, theta, Yd_star, h, u, theta_next, diag);      /* (22) */
}

int transpose_jacobian_step(const LawGains *g, const double theta[], const double y[],
                            const double r[], double h, double u[], double theta_next[],
                            double diag[]) {
    Reference ref;
    double Yd[N * ND], Js[N], KJs[N], JtKJs[N], Ya[N];
    inverse_reference(g, theta + ND, y, r, true, true, &ref);
    if (ref.singular) return singular_step(&ref, theta, ND + NK, u, theta_next, diag);
    robot_Y_d(ref.q, ref.qd, ref.qr_d, ref.qr_dd, Yd);
    matvec(N, N, ref.J_hat, ref.s, Js);
    matvec(N, N, g->K, Js, KJs);
    rmatvec(N, N, ref.J_hat, KJs, JtKJs);
    matvec(N, ND, Yd, theta, Ya);
    for (int i = 0; i < N; i++) u[i] = -JtKJs[i] + Ya[i];
    return finish_torque(g, &ref, theta, Yd, h, u, theta_next, diag);
}

int velocity_controller1_step(const LawGains *g, const double theta[], const double y[],
                              const double r[], double h, double u[], double theta_next[],
                              double diag[]) {
    Reference ref;
    inverse_reference(g, theta, y, r, false, false, &ref);
    if (ref.singular) return singular_step(&ref, theta, NK, u, theta_next, diag);
    for (int i = 0; i < N; i++) u[i] = ref.qr_d[i];
    return finish_kinematic(g, &ref, h, u, theta_next, diag);
}

int velocity_controller2_step(const LawGains *g, const double theta[], const double y[],
                              const double r[], double h, double u[], double theta_next[],
                              double diag[]) {
    Reference ref;
    mixed_reference(g, theta, y, r, false, &ref);
    if (ref.singular) return singular_step(&ref, theta, NK, u, theta_next, diag);
    for (int i = 0; i < N; i++) u[i] = ref.qr_d[i];
    return finish_kinematic(g, &ref, h, u, theta_next, diag);
}
