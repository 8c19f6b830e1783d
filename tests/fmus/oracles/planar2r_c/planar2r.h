/* planar2r: the paper's planar 2-DOF arm with a tool (controller/robots/planar2r.py), as a C
 * library with the API every robot's library has: the kinematics f, J, dJ/dt, the regressors
 * Y_k (eq. 3) and Y_d (eq. 4), M, C, g and the map from physical parameters to (a_d, a_k).
 * Matrices are row-major. Units: rad, rad/s, m, kg, N.m.
 *
 * STAND-IN: written by hand until the library generated from the robot's description takes
 * its place (fmus/controller/robot_library.py says which library an export uses). */
#ifndef PLANAR2R_H
#define PLANAR2R_H

#define ROBOT_N  2   /* joints = task components */
#define ROBOT_NK 3   /* kinematic parameters a_k */
#define ROBOT_ND 4   /* dynamic parameters a_d = [A3, A4, A1, A2] */
#define ROBOT_NP 12  /* physical parameters, in the order of planar2r_parameters */

void planar2r_fkine(const double q[], const double a_k[], double x[]);
void planar2r_jacobian(const double q[], const double a_k[], double J[]);
void planar2r_jacobian_dot(const double q[], const double qd[], const double a_k[],
                           double Jd[]);
void planar2r_Y_k(const double q[], const double xi[], double Y[]);
void planar2r_Y_d(const double q[], const double qd[], const double z[], const double zd[],
                  double Y[]);
void planar2r_inertia(const double q[], const double a_d[], double M[]);
void planar2r_coriolis(const double q[], const double qd[], const double a_d[], double C[]);
void planar2r_gravity(const double q[], const double a_d[], double g[]);
/* physical = [l1, l2, m1, m2, lc1, lc2, I1, I2, tool_length, tool_mass, tool_angle,
 *             tool_inertia] */
void planar2r_parameters(const double physical[], double a_d[], double a_k[]);

#define robot_fkine planar2r_fkine
#define robot_jacobian planar2r_jacobian
#define robot_jacobian_dot planar2r_jacobian_dot
#define robot_Y_k planar2r_Y_k
#define robot_Y_d planar2r_Y_d
#define robot_inertia planar2r_inertia
#define robot_coriolis planar2r_coriolis
#define robot_gravity planar2r_gravity
#define robot_parameters planar2r_parameters

#endif
