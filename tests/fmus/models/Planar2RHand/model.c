/* Planar2RHand equations (docs/plant.md), written by hand:
 * M(q) qdd + C(q, qd) qd = tau - diag(damping) qd, with a_d and a_k in the paper's bases
 * (tests/controller/robots/oracles/planar2r.py does the same arithmetic). */
#include <math.h>

#include "model.h"

void initialize(ModelData *m) {
    const double lt = m->tool_length, q0 = m->tool_angle, mt = m->tool_mass;
    const double px = m->l2 + 0.5 * lt * cos(q0), py = 0.5 * lt * sin(q0);
    const double A2 = m->I2 + m->m2 * (m->lc2 * m->lc2) + m->tool_inertia +
                      mt * (px * px + py * py);
    m->a_d[0] = m->l1 * (m->m2 * m->lc2 + mt * px);
    m->a_d[1] = -m->l1 * mt * py;
    m->a_d[2] = m->I1 + m->m1 * (m->lc1 * m->lc1) + (m->m2 + mt) * (m->l1 * m->l1) + A2;
    m->a_d[3] = A2;
    m->a_k[0] = m->l1;
    m->a_k[1] = m->l2 + lt * cos(q0);
    m->a_k[2] = lt * sin(q0);
    m->q1 = m->q1_start;
    m->q2 = m->q2_start;
    m->qd1 = m->qd1_start;
    m->qd2 = m->qd2_start;
    m->servo_integral1 = m->servo_integral2 = 0.0;
}

/* Joint torques of the velocity servo (input_mode = 1):
 * tau = M(q) [servo_kv (qd_cmd - qd) + servo_ki integral(qd_cmd - qd)] + C(q, qd) qd. */
static void servoTorque(const ModelData *m, const double M[3], const double Cqd[2],
                        double tau[2]) {
    const double v1 = m->servo_kv * (m->qd1_cmd - m->qd1) + m->servo_ki * m->servo_integral1;
    const double v2 = m->servo_kv * (m->qd2_cmd - m->qd2) + m->servo_ki * m->servo_integral2;
    tau[0] = (M[0] * v1 + M[1] * v2) + Cqd[0];
    tau[1] = (M[1] * v1 + M[2] * v2) + Cqd[1];
}

void calculateDerivatives(ModelData *m, double time) {
    (void)time;
    const double *ad = m->a_d;
    const double c2 = cos(m->q2), s2 = sin(m->q2);
    /* M = [[M[0], M[1]], [M[1], M[2]]] */
    const double M[3] = {ad[2] + 2.0 * (ad[0] * c2 + ad[1] * s2),
                         ad[3] + ad[0] * c2 + ad[1] * s2, ad[3]};
    /* C(q, qd) = [[-h qd2, -h (qd1 + qd2)], [h qd1, 0]] times qd */
    const double h = ad[0] * s2 - ad[1] * c2;
    const double Cqd[2] = {(-h * m->qd2) * m->qd1 + (-h * (m->qd1 + m->qd2)) * m->qd2,
                           (h * m->qd1) * m->qd1 + 0.0 * m->qd2};
    double tau[2] = {m->tau1, m->tau2};
    if (m->input_mode == 1) {
        servoTorque(m, M, Cqd, tau);
        m->der_servo_integral1 = m->qd1_cmd - m->qd1;
        m->der_servo_integral2 = m->qd2_cmd - m->qd2;
    } else {
        m->der_servo_integral1 = m->der_servo_integral2 = 0.0;
    }
    const double r1 = tau[0] - Cqd[0] - m->damping1 * m->qd1;
    const double r2 = tau[1] - Cqd[1] - m->damping2 * m->qd2;
    const double det = M[0] * M[2] - M[1] * M[1];
    m->der_qd1 = (M[2] * r1 - M[1] * r2) / det;
    m->der_qd2 = (M[0] * r2 - M[1] * r1) / det;
}

/* The tool tip from the true kinematics: x = f(q), xd = J(q) qd. */
void calculateOutputs(ModelData *m, double time) {
    (void)time;
    const double *ak = m->a_k;
    const double q12 = m->q1 + m->q2;
    const double c1 = cos(m->q1), s1 = sin(m->q1), c12 = cos(q12), s12 = sin(q12);
    const double J01 = -ak[1] * s12 - ak[2] * c12, J11 = ak[1] * c12 - ak[2] * s12;
    const double J00 = -ak[0] * s1 + J01, J10 = ak[0] * c1 + J11;
    m->x1 = ak[0] * c1 + ak[1] * c12 - ak[2] * s12;
    m->x2 = ak[0] * s1 + ak[1] * s12 + ak[2] * c12;
    m->xd1 = J00 * m->qd1 + J01 * m->qd2;
    m->xd2 = J10 * m->qd1 + J11 * m->qd2;
}
