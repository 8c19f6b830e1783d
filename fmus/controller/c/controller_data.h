/* The controller FMU's ModelData: every variable of its generated table is a field (or an
 * element of an array field) here. config.h (generated for each export) selects the law and
 * the trajectory, then includes this file:
 *   LAW_STEP         the law's step function of law.h, e.g. controller1_step
 *   LAW_NTHETA       the number of estimates (ROBOT_ND + ROBOT_NK, or ROBOT_NK)
 *   LAW_CHECKS_K, LAW_CHECKS_GAMMA_D   the matrix gains the law has (besides Gamma_k)
 *   TRAJECTORY_CIRCLE, TRAJECTORY_POINT_TO_POINT or TRAJECTORY_INPUTS */
#ifndef CONTROLLER_DATA_H
#define CONTROLLER_DATA_H

#include <stdint.h>

#include "law.h"
#include "trajectory.h"

/* The communication step is a whole number of sample periods, one law step each. */
#define SOLVER_STEP(m) ((m)->sample_period)

typedef struct {
    double y[LAW_NY];                   /* inputs: q, qd, x, xd */
    double r[LAW_NR];                   /* x_d, xd_d, xdd_d: inputs, or outputs of the
                                         * trajectory computed inside */
    double u[ROBOT_N];                  /* outputs: the command u_k (tau or qd_cmd) */
    double theta[LAW_NTHETA_MAX];       /* outputs: the estimates theta_k (ahat_d, ahat_k) */
    double diag[LAW_NDIAG];             /* outputs: dx, dx', s, det J_hat, projected */
    int32_t projected, status;          /* outputs: projection bits, law status */
    LawGains gains;                     /* parameters (the projection's box: below) */
    double projection_lower[ROBOT_NK];  /* parameters; -DBL_MAX and DBL_MAX: no bound */
    double projection_upper[ROBOT_NK];
    double theta_start[LAW_NTHETA_MAX]; /* parameters: theta_0 */
    Circle circle;                      /* parameters of the trajectory */
    PointToPoint point_to_point;
    double sample_period;               /* parameter: h (s) */
    double theta_next[LAW_NTHETA_MAX];  /* not a variable: theta_{k+1} from the last step */
} ModelData;

#endif
