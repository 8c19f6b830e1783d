/* The six laws of the paper in C: the twins of controller/laws/kernels/ (equal to the bit).
 *
 * A law step maps (theta_k, y_k, r_k, h) to (u_k, theta_{k+1}, diag_k, status) on a robot
 * of n joints and a task of m = m_pos + 3 orient components (controller/laws/base.py):
 *
 *     y     = [q (n), qd (n), x (nx), xd (m)]        nx = m_pos + 4 orient
 *     r     = [x_d (nx), xd_d (m), xdd_d (m)]
 *     theta = [ahat_d (p_d), ahat_k (pk)]            p_d = 0 for the kinematic schemes
 *     diag  = [dx (m), dx' (m), s (n), det J_hat, projected]
 *
 * Sizes come from the rc_robot at run time. Every function writes its results into the
 * caller's buffers (every entry) and its intermediate values into the caller's workspace of
 * rc_law_workspace_size(d) doubles; there is no allocation and no static state. Outputs must
 * not overlap the inputs or each other.
 */
#ifndef RC_LAWS_H
#define RC_LAWS_H

#include <stdint.h>

#include "robot.h"

/* Step status codes (controller/laws/base.py). */
enum { RC_OK = 0, RC_NONFINITE = 1, RC_SINGULAR = 2 };
/* Bits of the "projected" diagnostic. */
enum { RC_PROJECTED_BOX = 1, RC_PROJECTED_DET = 2 };
/* The null-space term of a redundant arm (controller.laws.base.Redundancy.posture). */
enum { RC_NULL_DAMPING = 0, RC_NULL_POSTURE = 1 };
/* The laws (controller/laws/catalog.py). */
enum {
    RC_CONTROLLER1 = 0,
    RC_CONTROLLER2 = 1,
    RC_ESTIMATED_INERTIA = 2,
    RC_TRANSPOSE_JACOBIAN = 3,
    RC_VELOCITY_CONTROLLER1 = 4,
    RC_VELOCITY_CONTROLLER2 = 5,
    RC_LAWS = 6
};
/* The largest task: 3 positions and 3 orientation rows. */
#define RC_MAX_TASK 6

/* A law's parameters: its kind and every gain of the catalog (each law reads its own).
 * Matrices are row-major; a pointer a law does not read may be NULL. */
typedef struct rc_law {
    int64_t law;              /* RC_CONTROLLER1 ... */
    int64_t p_d;              /* ahat_d entries in theta: d->pd, or 0 (kinematic schemes) */
    const double *K;          /* (n,n) N.m.s/rad; (m,m) N.s/m for transpose_jacobian */
    const double *K_null;     /* (n,n) N.m.s/rad, transpose_jacobian on a redundant arm */
    double lambda_c;          /* 1/s, estimated_inertia (21) */
    double alpha;             /* 1/s, (6) or (a8) */
    double beta;              /* weight of dx' in (13) */
    const double *Gamma_d;    /* (p_d,p_d) */
    const double *Gamma_k;    /* (pk,pk) */
    /* Remark 4's projection (controller.laws.base.Projection) */
    int64_t projection;       /* 0 off, 1 on */
    const double *lower;      /* (pk,), -inf: no bound */
    const double *upper;      /* (pk,), inf: no bound */
    double det_floor;
    /* the null-space term of a redundant arm (controller.laws.base.Redundancy); read only
     * when m != n */
    int64_t posture;          /* RC_NULL_DAMPING or RC_NULL_POSTURE */
    double k_null;            /* 1/s */
    const double *q_posture;  /* (n,) */
    double floor;             /* where the pseudo-inverse starts to be damped */
    double damping;           /* its largest damping relative to |J| */
} rc_law;

/* sizeof(rc_law) then the offset of each field in order, into out (capacity entries);
 * returns how many entries the layout has. */
RC_API int64_t rc_law_layout(int64_t *out, int64_t capacity);
/* Doubles of workspace any law needs for d (the robot kernels' included). */
RC_API int64_t rc_law_workspace_size(const rc_robot *d);

/* One step of the law p->law; returns its status (an unknown law: RC_NONFINITE, every
 * output nan but "projected", 0). */
RC_API int64_t rc_law_step(const rc_robot *d, const rc_law *p, const double *theta,
                           const double *y, const double *r, double h, double *u,
                           double *theta_next, double *diag, double *work);

/* The laws one by one (controller/laws/kernels/<law>.py), with rc_law_step's arguments. */
RC_API int64_t rc_controller1(const rc_robot *d, const rc_law *p, const double *theta,
                              const double *y, const double *r, double h, double *u,
                              double *theta_next, double *diag, double *work);
RC_API int64_t rc_controller2(const rc_robot *d, const rc_law *p, const double *theta,
                              const double *y, const double *r, double h, double *u,
                              double *theta_next, double *diag, double *work);
RC_API int64_t rc_estimated_inertia(const rc_robot *d, const rc_law *p, const double *theta,
                                    const double *y, const double *r, double h, double *u,
                                    double *theta_next, double *diag, double *work);
RC_API int64_t rc_transpose_jacobian(const rc_robot *d, const rc_law *p, const double *theta,
                                     const double *y, const double *r, double h, double *u,
                                     double *theta_next, double *diag, double *work);
RC_API int64_t rc_velocity_controller1(const rc_robot *d, const rc_law *p, const double *theta,
                                       const double *y, const double *r, double h, double *u,
                                       double *theta_next, double *diag, double *work);
RC_API int64_t rc_velocity_controller2(const rc_robot *d, const rc_law *p, const double *theta,
                                       const double *y, const double *r, double h, double *u,
                                       double *theta_next, double *diag, double *work);

#endif
