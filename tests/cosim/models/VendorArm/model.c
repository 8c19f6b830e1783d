/* VendorArm equations: unit conversion around the bundled plant's (fmus/Planar2R/model.c).
 *
 * angle_1 = q1 [deg], angle_2 = q2 - 90 deg [deg], speeds in deg/s, tool tip in mm and
 * mm/s, torques in N.mm. The link geometry is fixed (the bundled arm's); the payload (tool),
 * a uniform rod, is a parameter in vendor units. */
#include <math.h>

#include "model.h"

#define ModelData Planar2RData
#define initialize planar2rInitialize
#define calculateDerivatives planar2rDerivatives
#define calculateOutputs planar2rOutputs
#include "../Planar2R/model.c"
#include "../Planar2R/planar2r.c" /* the robot library the plant model calls */
#undef ModelData
#undef initialize
#undef calculateDerivatives
#undef calculateOutputs

#define DEG (3.141592653589793 / 180.0)
#define AXIS2_ZERO_DEG 90.0

/* The vendor's state and inputs, in SI, on the embedded arm. */
static void toArm(ModelData *m) {
    Planar2RData *a = &m->arm;
    a->q1 = m->axis_1_angle * DEG;
    a->q2 = (m->axis_2_angle + AXIS2_ZERO_DEG) * DEG;
    a->qd1 = m->axis_1_speed * DEG;
    a->qd2 = m->axis_2_speed * DEG;
    a->servo_integral1 = m->axis_1_speedErrorIntegral * DEG;
    a->servo_integral2 = m->axis_2_speedErrorIntegral * DEG;
    a->tau1 = m->axis_1_torque / 1000.0;
    a->tau2 = m->axis_2_torque / 1000.0;
    a->qd1_cmd = m->axis_1_speedCmd * DEG;
    a->qd2_cmd = m->axis_2_speedCmd * DEG;
}

void initialize(ModelData *m) {
    Planar2RData *a = &m->arm;
    a->l1 = 2.0, a->l2 = 2.0, a->m1 = 1.0, a->m2 = 0.75, a->lc1 = 1.0, a->lc2 = 1.0;
    a->I1 = a->m1 * a->l1 * a->l1 / 12.0;
    a->I2 = a->m2 * a->l2 * a->l2 / 12.0;
    a->link1_ixx = a->link2_ixx = a->tool_ixx = 0.001;
    a->link1_iyy = a->I1;
    a->link2_iyy = a->I2;
    a->damping1 = a->damping2 = 0.0;
    a->tool_mass = m->payload_mass;
    a->tool_length = m->payload_length / 1000.0;
    a->tool_com = 0.5 * a->tool_length;
    a->tool_inertia = a->tool_iyy = m->payload_inertia;
    a->input_mode = m->drive_mode;
    a->servo_kv = m->drive_kv;
    a->servo_ki = m->drive_ki;
    planar2rInitialize(a);
    m->axis_1_angle = m->axis_1_angle0;
    m->axis_2_angle = m->axis_2_angle0;
    m->axis_1_speed = m->axis_1_speed0;
    m->axis_2_speed = m->axis_2_speed0;
    m->axis_1_speedErrorIntegral = m->axis_2_speedErrorIntegral = 0.0;
}

void calculateDerivatives(ModelData *m, double time) {
    toArm(m);
    planar2rDerivatives(&m->arm, time);
    m->der_axis_1_speed = m->arm.der_qd1 / DEG;
    m->der_axis_2_speed = m->arm.der_qd2 / DEG;
    m->der_axis_1_speedErrorIntegral = m->arm.der_servo_integral1 / DEG;
    m->der_axis_2_speedErrorIntegral = m->arm.der_servo_integral2 / DEG;
}

void calculateOutputs(ModelData *m, double time) {
    toArm(m);
    planar2rOutputs(&m->arm, time);
    m->tcp_x = 1000.0 * m->arm.x1;
    m->tcp_y = 1000.0 * m->arm.x2;
    m->tcp_vx = 1000.0 * m->arm.xd1;
    m->tcp_vy = 1000.0 * m->arm.xd2;
}
