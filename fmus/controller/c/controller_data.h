/* The controller FMU's ModelData: every variable of its generated table is a field (or an
 * element of an array field) here. config.h (generated for each export) selects the law and
 * the trajectory, then includes this file:
 *   LAW_CODE         the law of laws.h (RC_CONTROLLER1, ...)
 *   LAW_P_D          the dynamic estimates in theta (RC_PD, or 0 for the kinematic schemes)
 *   LAW_K_SIZE       the size of K (RC_N, or RC_M for the transpose-Jacobian baseline)
 *   LAW_CHECKS_K, LAW_CHECKS_GAMMA_D, LAW_CHECKS_K_NULL   the matrix gains the law has
 *                    (besides Gamma_k)
 *   TRAJECTORY_CIRCLE, TRAJECTORY_POINT_TO_POINT or TRAJECTORY_INPUTS
 * The robot's sizes (RC_N, RC_M, RC_NX, RC_PK, RC_PD, RC_WORK) come from robot_data.h. */
#ifndef CONTROLLER_DATA_H
#define CONTROLLER_DATA_H

#include <stdint.h>

#include "laws.h"
#include "robot_data.h"
#include "trajectory.h"

#define LAW_NY (2 * RC_N + RC_NX + RC_M)
#define LAW_NR (RC_NX + 2 * RC_M)
#define LAW_NDIAG (2 * RC_M + RC_N + 2)
#define LAW_NTHETA (LAW_P_D + RC_PK)
#define LAW_AT_LEAST_1(size) ((size) > 0 ? (size) : 1)

/* The communication step is a whole number of sample periods, one law step each. */
#define SOLVER_STEP(m) ((m)->sample_period)

/* The gains of every law (each law has its own; row-major matrices). */
typedef struct {
    double K[LAW_K_SIZE * LAW_K_SIZE];         /* joint (N.m.s/rad) or task (N.s/m) gain */
    double K_null[RC_N * RC_N];                /* N.m.s/rad, the transpose-Jacobian law's
                                                  null-space damping (0 unless redundant) */
    double lambda_c;                           /* 1/s, estimated-inertia feedback (21) */
    double alpha;                              /* 1/s */
    double beta;                               /* weight of dx' in (13), in [0, 1] */
    double Gamma_d[LAW_AT_LEAST_1(RC_PD * RC_PD)];
    double Gamma_k[RC_PK * RC_PK];
    struct {
        int32_t enabled;                       /* Remark 4's projection: 0 off, 1 on */
        double det_floor;
    } projection;
    struct {                                   /* a redundant arm's null-space term */
        int32_t kind;                          /* 0 damping, 1 posture */
        double gain;                           /* 1/s, posture */
        double posture[RC_N];
        double floor, damping;                 /* of the damped pseudo-inverse */
    } null_space;
} LawGains;

typedef struct {
    double y[LAW_NY];                   /* inputs: q, qd, x, xd */
    double r[LAW_NR];                   /* x_d, xd_d, xdd_d: inputs, or outputs of the
                                         * trajectory computed inside */
    double u[RC_N];                     /* outputs: the command u_k (tau or qd_cmd) */
    double theta[LAW_NTHETA];           /* outputs: the estimates theta_k (ahat_d, ahat_k) */
    double diag[LAW_NDIAG];             /* outputs: dx, dx', s, det J_hat, projected */
    int32_t projected, status;          /* outputs: projection bits, law status */
    LawGains gains;                     /* parameters (the projection's box: below) */
    double projection_lower[RC_PK];     /* parameters; -DBL_MAX and DBL_MAX: no bound */
    double projection_upper[RC_PK];
    double theta_start[LAW_NTHETA];     /* parameters: theta_0 */
    Circle circle;                      /* parameters of the trajectory */
    PointToPoint point_to_point;
    double sample_period;               /* parameter: h (s) */
    /* not variables */
    double theta_next[LAW_NTHETA];      /* theta_{k+1} from the last law step */
    double lower[RC_PK], upper[RC_PK];  /* the box, +-inf for +-DBL_MAX (initialize) */
    double work[RC_WORK];               /* the laws' workspace */
} ModelData;

#endif
