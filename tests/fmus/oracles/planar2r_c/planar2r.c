/* planar2r's kinematics, regressors and dynamics (see planar2r.h). STAND-IN, by hand.
 *
 * Each expression is written in the order of controller/robots/planar2r.py, so that both
 * give the same bits: a_k = [l1, l2 + lt cos q0, lt sin q0], a_d = [A3, A4, A1, A2],
 * x = a1 [c1, s1] + a2 [c12, s12] + a3 [-s12, c12]. */
#include <math.h>

#include "planar2r.h"

void planar2r_fkine(const double q[], const double a_k[], double x[]) {
    const double q12 = q[0] + q[1];
    const double c1 = cos(q[0]), s1 = sin(q[0]), c12 = cos(q12), s12 = sin(q12);
    x[0] = a_k[0] * c1 + a_k[1] * c12 - a_k[2] * s12;
    x[1] = a_k[0] * s1 + a_k[1] * s12 + a_k[2] * c12;
}

void planar2r_jacobian(const double q[], const double a_k[], double J[]) {
    const double q12 = q[0] + q[1];
    const double c1 = cos(q[0]), s1 = sin(q[0]), c12 = cos(q12), s12 = sin(q12);
    J[1] = -a_k[1] * s12 - a_k[2] * c12;
    J[3] = a_k[1] * c12 - a_k[2] * s12;
    J[0] = -a_k[0] * s1 + J[1];
    J[2] = a_k[0] * c1 + J[3];
}

void planar2r_jacobian_dot(const double q[], const double qd[], const double a_k[],
                           double Jd[]) {
    const double q12 = q[0] + q[1], w12 = qd[0] + qd[1];
    const double c1 = cos(q[0]), s1 = sin(q[0]), c12 = cos(q12), s12 = sin(q12);
    Jd[1] = (-a_k[1] * c12 + a_k[2] * s12) * w12;
    Jd[3] = (-a_k[1] * s12 - a_k[2] * c12) * w12;
    Jd[0] = -a_k[0] * c1 * qd[0] + Jd[1];
    Jd[2] = -a_k[0] * s1 * qd[0] + Jd[3];
}

/* J(q) xi = Y_k(q, xi) a_k (eq. 3); Y is 2 x 3. */
void planar2r_Y_k(const double q[], const double xi[], double Y[]) {
    const double q12 = q[0] + q[1], xi12 = xi[0] + xi[1];
    const double c1 = cos(q[0]), s1 = sin(q[0]), c12 = cos(q12), s12 = sin(q12);
    Y[0] = -s1 * xi[0];
    Y[1] = -s12 * xi12;
    Y[2] = -c12 * xi12;
    Y[3] = c1 * xi[0];
    Y[4] = c12 * xi12;
    Y[5] = -s12 * xi12;
}

/* M(q) zd + C(q, qd) z = Y_d(q, qd, z, zd) a_d (eq. 4); Y is 2 x 4. */
void planar2r_Y_d(const double q[], const double qd[], const double z[], const double zd[],
                  double Y[]) {
    const double c2 = cos(q[1]), s2 = sin(q[1]), w12 = qd[0] + qd[1];
    Y[0] = 2.0 * c2 * zd[0] + c2 * zd[1] - s2 * qd[1] * z[0] - s2 * w12 * z[1];
    Y[1] = 2.0 * s2 * zd[0] + s2 * zd[1] + c2 * qd[1] * z[0] + c2 * w12 * z[1];
    Y[2] = zd[0];
    Y[3] = zd[1];
    Y[4] = c2 * zd[0] + s2 * qd[0] * z[0];
    Y[5] = s2 * zd[0] - c2 * qd[0] * z[0];
    Y[6] = 0.0;
    Y[7] = zd[0] + zd[1];
}

void planar2r_inertia(const double q[], const double a_d[], double M[]) {
    const double c2 = cos(q[1]), s2 = sin(q[1]);
    M[3] = a_d[3];
    M[1] = M[2] = a_d[3] + a_d[0] * c2 + a_d[1] * s2;
    M[0] = a_d[2] + 2.0 * (a_d[0] * c2 + a_d[1] * s2);
}

/* The Christoffel choice: dM/dt - 2C is skew-symmetric. */
void planar2r_coriolis(const double q[], const double qd[], const double a_d[], double C[]) {
    const double h = a_d[0] * sin(q[1]) - a_d[1] * cos(q[1]);
    C[0] = -h * qd[1];
    C[1] = -h * (qd[0] + qd[1]);
    C[2] = h * qd[0];
    C[3] = 0.0;
}

/* The arm moves in a horizontal plane: g = 0. */
void planar2r_gravity(const double q[], const double a_d[], double g[]) {
    (void)q;
    (void)a_d;
    g[0] = g[1] = 0.0;
}

void planar2r_parameters(const double p[], double a_d[], double a_k[]) {
    const double l1 = p[0], l2 = p[1], m1 = p[2], m2 = p[3], lc1 = p[4], lc2 = p[5];
    const double I1 = p[6], I2 = p[7], lt = p[8], mt = p[9], q0 = p[10], It = p[11];
    const double px = l2 + 0.5 * lt * cos(q0), py = 0.5 * lt * sin(q0);
    const double A2 = I2 + m2 * pow(lc2, 2.0) + It + mt * (pow(px, 2.0) + pow(py, 2.0));
    const double A1 = I1 + m1 * pow(lc1, 2.0) + (m2 + mt) * pow(l1, 2.0) + A2;
    a_d[0] = l1 * (m2 * lc2 + mt * px);
    a_d[1] = -l1 * mt * py;
    a_d[2] = A1;
    a_d[3] = A2;
    a_k[0] = l1;
    a_k[1] = l2 + lt * cos(q0);
    a_k[2] = lt * sin(q0);
}
