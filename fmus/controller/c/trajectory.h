/* The desired task-space trajectories of controller/trajectories.py in C: r(t) = [x_d (nx),
 * xd_d (m), xdd_d (m)], the position components moving (m, m/s, m/s2) and, for a task with
 * an orientation, the held quaternion (w, x, y, z) with zero angular velocity and
 * acceleration; analytic derivatives, in the same operation order. Sizes: robot_data.h. */
#ifndef TRAJECTORY_H
#define TRAJECTORY_H

#include "robot_data.h"

/* x_d = center + radius [cos(omega t + phase), sin(omega t + phase)] in the plane of the
 * first two task coordinates; the others stay at center. */
typedef struct {
    double center[RC_M_POS], radius, omega, phase;
    double orientation[4];
} Circle;

/* Minimum-jerk move from start to goal over [t0, t0 + duration], then hold:
 * x_d = start + (goal - start) p(tau), p = 10 tau^3 - 15 tau^4 + 6 tau^5. */
typedef struct {
    double start[RC_M_POS], goal[RC_M_POS], duration, t0;
    double orientation[4];
} PointToPoint;

void circle_sample(const Circle *c, double t, double r[]);
void point_to_point_sample(const PointToPoint *p, double t, double r[]);

#endif
