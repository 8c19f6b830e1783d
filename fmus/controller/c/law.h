/* The paper's control laws in C, for any robot whose library "robot.h" provides the generic
 * robot_* functions and the sizes ROBOT_N, ROBOT_NK, ROBOT_ND.
 *
 * One law step maps (theta_k, y_k, r_k, h) to (u_k, theta_{k+1}, diag_k, status), with
 *     y = [q, qd, x, xd]            (4 ROBOT_N: rad, rad/s, m, m/s)
 *     r = [x_d, xd_d, xdd_d]        (3 ROBOT_N: m, m/s, m/s2)
 *     theta = [ahat_d, ahat_k]      (torque laws) or ahat_k (the kinematic schemes)
 *     diag = [dx, dx', s, det J_hat, projected bits]   (3 ROBOT_N + 2)
 * exactly as controller/laws (the numba kernels), operation by operation, so that both give
 * the same numbers. The adaptation is one forward-Euler step of size h. Nothing here knows
 * about FMI. */
#ifndef LAW_H
#define LAW_H

#include <stdbool.h>
#include <stdint.h>

#include "robot.h"

#define LAW_NY (4 * ROBOT_N)
#define LAW_NR (3 * ROBOT_N)
#define LAW_NDIAG (3 * ROBOT_N + 2)
#define LAW_NTHETA_MAX (ROBOT_ND + ROBOT_NK)

/* Step status codes (controller/laws/base.py). */
enum { LAW_OK = 0, LAW_NONFINITE = 1, LAW_SINGULAR = 2 };
/* Bits of the `projected` diagnostic. */
enum { PROJECTED_BOX = 1, PROJECTED_DET = 2 };

/* Remark 4's projection of ahat_k: the box [lower, upper] and |det J(q, ahat_k)| >= det_floor. */
typedef struct {
    int32_t enabled;                           /* 0 or 1 */
    double lower[ROBOT_NK], upper[ROBOT_NK];
    double det_floor;
} Projection;

/* The gains of every law; each law reads the ones it has (row-major matrices). */
typedef struct {
    double K[ROBOT_N * ROBOT_N];               /* joint (N.m.s/rad) or task (N.s/m) gain */
    double lambda_c;                           /* 1/s, estimated-inertia feedback (21) */
    double alpha;                              /* 1/s */
    double beta;                               /* weight of dx' in (13), in [0, 1] */
    double Gamma_d[ROBOT_ND * ROBOT_ND];
    double Gamma_k[ROBOT_NK * ROBOT_NK];
    Projection projection;
} LawGains;

/* The joint reference of one step (controller/laws/reference.py, Reference). */
typedef struct {
    const double *q, *qd;
    double dx[ROBOT_N], dx_dot[ROBOT_N];
    double ahat_k[ROBOT_NK], ahat_k_dot[ROBOT_NK];
    double J_hat[ROBOT_N * ROBOT_N], LU[ROBOT_N * ROBOT_N];
    int piv[ROBOT_N];
    double det_J_hat;
    double qr_d[ROBOT_N], qr_dd[ROBOT_N], s[ROBOT_N];
    int restored;
    bool singular;
} Reference;

/* linalg.c: LU with partial pivoting and small products (controller/laws/linalg.py) */
double lu_factor(const double A[], double LU[], int piv[]);
void lu_solve(const double LU[], const int piv[], const double b[], double x[]);
bool is_near_singular(const double A[], double det);
void matvec(int m, int n, const double A[], const double x[], double out[]);
void rmatvec(int m, int n, const double A[], const double x[], double out[]);

/* projection.c: Remark 4 (controller/laws/projection.py) */
double abs_det_and_gradient(const double q[], const double a[], double grad[]);
int restore_estimate(const Projection *proj, const double q[], const double a[], double out[]);
int project_rate(const Projection *proj, const double q[], const double a[],
                 const double rate[], double h, double next[]);

/* reference.c: the two families of joint reference (eqs. 6-8, 13 and a8, a10) */
void inverse_reference(const LawGains *g, const double ahat_k[], const double y[],
                       const double r[], bool rate_on_qd, bool acceleration, Reference *ref);
void mixed_reference(const LawGains *g, const double ahat_k[], const double y[],
                     const double r[], bool acceleration, Reference *ref);

/* laws.c: the six laws; each returns its status */
int controller1_step(const LawGains *g, const double theta[], const double y[],
                     const double r[], double h, double u[], double theta_next[],
                     double diag[]);
int controller2_step(const LawGains *g, const double theta[], const double y[],
                     const double r[], double h, double u[], double theta_next[],
                     double diag[]);
int estimated_inertia_step(const LawGains *g, const double theta[], const double y[],
                           const double r[], double h, double u[], double theta_next[],
                           double diag[]);
int transpose_jacobian_step(const LawGains *g, const double theta[], const double y[],
                            const double r[], double h, double u[], double theta_next[],
                            double diag[]);
int velocity_controller1_step(const LawGains *g, const double theta[], const double y[],
                              const double r[], double h, double u[], double theta_next[],
                              double diag[]);
int velocity_controller2_step(const LawGains *g, const double theta[], const double y[],
                              const double r[], double h, double u[], double theta_next[],
                              double diag[]);

#endif
