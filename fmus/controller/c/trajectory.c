/* Trajectory samples r(t) = [x_d, xd_d, xdd_d]; see trajectory.h. */
#include <math.h>

#include "trajectory.h"

#define N RC_M_POS

/* Position rows p = [x_d, xd_d, xdd_d] (3 N) into r, with the held orientation inserted
 * (trajectories.py, with_orientation). */
static void with_orientation(const double p[], const double orientation[4], double r[]) {
    for (int i = 0; i < N; i++) {
        r[i] = p[i];
        r[RC_NX + i] = p[N + i];
        r[RC_NX + RC_M + i] = p[2 * N + i];
    }
    for (int c = 0; c < 4 * RC_ORIENT; c++) r[N + c] = orientation[c];
    for (int c = 0; c < 3 * RC_ORIENT; c++) r[RC_NX + N + c] = r[RC_NX + RC_M + N + c] = 0.0;
}

void circle_sample(const Circle *c, double t, double r[]) {
    const double rho = c->radius, w = c->omega;
    const double angle = w * t + c->phase;
    const double ca = cos(angle), sa = sin(angle);
    double p[3 * N];
    for (int i = 0; i < N; i++) {
        p[i] = c->center[i];
        p[N + i] = p[2 * N + i] = 0.0;
    }
    p[0] = p[0] + rho * ca;
    p[1] = p[1] + rho * sa;
    p[N] = -rho * w * sa;
    p[N + 1] = rho * w * ca;
    p[2 * N] = -rho * w * w * ca;
    p[2 * N + 1] = -rho * w * w * sa;
    with_orientation(p, c->orientation, r);
}

void point_to_point_sample(const PointToPoint *p, double t, double r[]) {
    const double T = p->duration;
    double tau = (t - p->t0) / T;
    tau = tau < 0.0 ? 0.0 : (tau > 1.0 ? 1.0 : tau);
    const int moving = t > p->t0 && t < p->t0 + T;
    const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * (tau * tau));
    const double ds = moving ? 30.0 * (tau * tau) * ((1.0 - tau) * (1.0 - tau)) / T : 0.0;
    const double dds = moving ? 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (T * T) : 0.0;
    double q[3 * N];
    for (int i = 0; i < N; i++) {
        const double delta = p->goal[i] - p->start[i];
        q[i] = p->start[i] + s * delta;
        q[N + i] = ds * delta;
        q[2 * N + i] = dds * delta;
    }
    with_orientation(q, p->orientation, r);
}
