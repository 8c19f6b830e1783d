/* Trajectory samples r(t) = [x_d, xd_d, xdd_d]; see trajectory.h. */
#include <math.h>

#include "trajectory.h"

#define N ROBOT_N

void circle_sample(const Circle *c, double t, double r[]) {
    const double rho = c->radius, w = c->omega;
    const double angle = w * t + c->phase;
    const double ca = cos(angle), sa = sin(angle);
    for (int i = 0; i < N; i++) {
        r[i] = c->center[i];
        r[N + i] = r[2 * N + i] = 0.0;
    }
    r[0] = r[0] + rho * ca;
    r[1] = r[1] + rho * sa;
    r[N] = -rho * w * sa;
    r[N + 1] = rho * w * ca;
    r[2 * N] = -rho * w * w * ca;
    r[2 * N + 1] = -rho * w * w * sa;
}

void point_to_point_sample(const PointToPoint *p, double t, double r[]) {
    const double T = p->duration;
    double tau = (t - p->t0) / T;
    tau = tau < 0.0 ? 0.0 : (tau > 1.0 ? 1.0 : tau);
    const int moving = t > p->t0 && t < p->t0 + T;
    const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * (tau * tau));
    const double ds = moving ? 30.0 * (tau * tau) * ((1.0 - tau) * (1.0 - tau)) / T : 0.0;
    const double dds = moving ? 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (T * T) : 0.0;
    for (int i = 0; i < N; i++) {
        const double delta = p->goal[i] - p->start[i];
        r[i] = p->start[i] + s * delta;
        r[N + i] = ds * delta;
        r[2 * N + i] = dds * delta;
    }
}
