/* The plant of a derived robot, for any robot: its tables are robot_data.c (ROBOT).
 *
 *     M(q) qdd + C(q, qd) qd + g(q) = tau - diag(damping) qd
 *
 * with M and the bias C qd + g from the robot's Newton-Euler recursion on its true
 * parameters (controller/native/c/plant.c: rc_mass_matrix, rc_bias), solved by a Cholesky
 * factorisation of M. In velocity-servo mode (input_mode = 1) the FMU closes its own joint
 * loop with its true model: tau = M(q) [servo_kv (qd_cmd - qd) + servo_ki integral] + C qd + g.
 * The outputs are what a task-space sensor reads (rc_sensor): the task's position
 * components of the tip, its orientation as a unit quaternion and its angular velocity when
 * the task has one, and their rates. fmus/twin.py does the same arithmetic in the same order.
 */
#include <math.h>
#include <stdio.h>

#include "model.h"

/* x = M^-1 b for M symmetric positive definite: M = L L^T (Cholesky), then two triangular
 * solves. A non-positive pivot gives nan, which doStep reports as divergence. */
static void solveSpd(const double M[], const double b[], double x[]) {
    double L[RC_N * RC_N], y[RC_N];
    for (int i = 0; i < RC_N; i++) {
        for (int j = 0; j <= i; j++) {
            double s = M[i * RC_N + j];
            for (int k = 0; k < j; k++) s -= L[i * RC_N + k] * L[j * RC_N + k];
            L[i * RC_N + j] = i == j ? sqrt(s) : s / L[j * RC_N + j];
        }
    }
    for (int i = 0; i < RC_N; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++) s -= L[i * RC_N + k] * y[k];
        y[i] = s / L[i * RC_N + i];
    }
    for (int i = RC_N - 1; i >= 0; i--) {
        double s = y[i];
        for (int k = i + 1; k < RC_N; k++) s -= L[k * RC_N + i] * x[k];
        x[i] = s / L[i * RC_N + i];
    }
}

/* A symmetric 3 x 3 tensor is positive definite: its leading principal minors. */
static bool positiveDefinite(const double e[6]) {
    const double xx = e[0], xy = e[1], xz = e[2], yy = e[3], yz = e[4], zz = e[5];
    const double minor2 = xx * yy - xy * xy;
    const double det = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) +
                       xz * (xy * yz - yy * xz);
    return xx > 0.0 && minor2 > 0.0 && det > 0.0;
}

/* Each body's inertia about its centre of mass is positive definite, or zero (a point
 * mass). */
bool checkParameters(const ModelData *m, char *message, size_t size) {
    for (int b = 0; b < RC_NB; b++) {
        double e[6];
        bool any = false;
        for (int k = 0; k < 6; k++) {
            const int64_t index = ROBOT.body_inertia[b * 6 + k];
            e[k] = index >= 0 ? m->physical[index] : 0.0;
            any = any || index >= 0;
        }
        if (any && !positiveDefinite(e)) {
            snprintf(message, size, "link %s: the inertia tensor (ixx ixy ixz iyy iyz izz = "
                     "%g %g %g %g %g %g) is not positive definite; expected one (or none: a "
                     "point mass)", BODY_NAMES[b], e[0], e[1], e[2], e[3], e[4], e[5]);
            return false;
        }
    }
    return true;
}

void initialize(ModelData *m) {
    rc_mu_values(&ROBOT, m->physical, m->mu);
    rc_body_parameters(&ROBOT, m->physical, m->body);
    for (int i = 0; i < RC_N; i++) {
        m->q[i] = m->q_start[i];
        m->qd[i] = m->qd_start[i];
        m->servo_integral[i] = 0.0;
    }
}

void calculateDerivatives(ModelData *m, double time) {
    (void)time;
    double M[RC_N * RC_N], bias[RC_N], tau[RC_N], rhs[RC_N], qdd[RC_N];
    rc_mass_matrix(&ROBOT, m->mu, m->body, m->q, M, m->work);
    rc_bias(&ROBOT, m->mu, m->body, m->q, m->qd, bias, m->work);
    for (int i = 0; i < RC_N; i++) {
        if (m->input_mode == 1) {
            double s = 0.0;
            for (int j = 0; j < RC_N; j++)
                s += M[i * RC_N + j] * (m->servo_kv * (m->qd_cmd[j] - m->qd[j]) +
                                        m->servo_ki * m->servo_integral[j]);
            tau[i] = s + bias[i];
            m->der_servo_integral[i] = m->qd_cmd[i] - m->qd[i];
        } else {
            tau[i] = m->tau[i];
            m->der_servo_integral[i] = 0.0;
        }
        rhs[i] = tau[i] - bias[i] - m->damping[i] * m->qd[i];
    }
    solveSpd(M, rhs, qdd);
    for (int i = 0; i < RC_N; i++) m->der_qd[i] = qdd[i];
}

/* What the task-space sensor reads, from the true kinematics. */
void calculateOutputs(ModelData *m, double time) {
    (void)time;
    rc_sensor(&ROBOT, m->mu, m->q, m->qd, m->x, m->xd, m->work);
}
