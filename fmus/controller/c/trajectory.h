/* The desired task-space trajectories of controller/trajectories.py: r(t) = [x_d, xd_d, xdd_d]
 * (m, m/s, m/s2), with analytic derivatives, in the same operation order. */
#ifndef TRAJECTORY_H
#define TRAJECTORY_H

#include "robot.h"

/* x_d = center + radius [cos(omega t + phase), sin(omega t + phase)] in the plane of the
 * first two task coordinates; the others stay at center. */
typedef struct {
    double center[ROBOT_N], radius, omega, phase;
} Circle;

/* Minimum-jerk move from start to goal over [t0, t0 + duration], then hold:
 * x_d = start + (goal - start) p(tau), p = 10 tau^3 - 15 tau^4 + 6 tau^5. */
typedef struct {
    double start[ROBOT_N], goal[ROBOT_N], duration, t0;
} PointToPoint;

void circle_sample(const Circle *c, double t, double r[]);
void point_to_point_sample(const PointToPoint *p, double t, double r[]);

#endif
