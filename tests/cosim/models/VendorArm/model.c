/* VendorArm equations: unit conversion around the bundled plant's (the generated Planar2R
 * model folder's model.c).
 *
 * angle_1 = q1 [deg], angle_2 = q2 - 90 deg [deg], speeds in deg/s, tool tip in mm and
 * mm/s, torques in N.mm. The link geometry is fixed (the bundled arm's); the payload (tool),
 * a uniform rod, is a parameter in vendor units. */
#include <math.h>

#include "model.h"
#include "arm_indices.h"

#define ModelData Planar2RData
#define initialize planar2rInitialize
#define calculateDerivatives planar2rDerivatives
#define calculateOutputs planar2rOutputs
#include "../Planar2R/model.c"
#undef ModelData
#undef initialize
#undef calculateDerivatives
#undef calculateOutputs

#define DEG (3.141592653589793 / 180.0)
#define AXIS2_ZERO_DEG 90.0

/* The vendor's state and inputs, in SI, on the embedded arm. */
static void toArm(ModelData *m) {
    Planar2RData *a = &m->arm;
    a->q[0] = m->axis_1_angle * DEG;
    a->q[1] = (m->axis_2_angle + AXIS2_ZERO_DEG) * DEG;
    a->qd[0] = m->axis_1_speed * DEG;
    a->qd[1] = m->axis_2_speed * DEG;
    a->servo_integral[0] = m->axis_1_speedErrorIntegral * DEG;
    a->servo_integral[1] = m->axis_2_speedErrorIntegral * DEG;
    a->tau[0] = m->axis_1_torque / 1000.0;
    a->tau[1] = m->axis_2_torque / 1000.0;
    a->qd_cmd[0] = m->axis_1_speedCmd * DEG;
    a->qd_cmd[1] = m->axis_2_speedCmd * DEG;
}

void initialize(ModelData *m) {
    Planar2RData *a = &m->arm;
    /* the bundled arm's parameters, then the payload's from the vendor's parameters (the
     * indices come from the bundled plant's table: arm_indices.h, written by the tests) */
    for (int k = 0; k < RC_NPHYS; k++) a->physical[k] = PHYSICAL_DEFAULTS[k];
    a->physical[ARM_TOOL_MASS] = m->payload_mass;
    a->physical[ARM_TOOL_LENGTH] = m->payload_length / 1000.0;
    a->physical[ARM_TOOL_COM] = 0.5 * a->physical[ARM_TOOL_LENGTH];
    a->physical[ARM_TOOL_INERTIA] = m->payload_inertia;
    a->physical[ARM_TOOL_IYY] = m->payload_inertia;
    a->damping[0] = a->damping[1] = 0.0;
    a->q_start[0] = a->q_start[1] = a->qd_start[0] = a->qd_start[1] = 0.0;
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
    m->der_axis_1_speed = m->arm.der_qd[0] / DEG;
    m->der_axis_2_speed = m->arm.der_qd[1] / DEG;
    m->der_axis_1_speedErrorIntegral = m->arm.der_servo_integral[0] / DEG;
    m->der_axis_2_speedErrorIntegral = m->arm.der_servo_integral[1] / DEG;
}

void calculateOutputs(ModelData *m, double time) {
    toArm(m);
    planar2rOutputs(&m->arm, time);
    m->tcp_x = 1000.0 * m->arm.x[0];
    m->tcp_y = 1000.0 * m->arm.x[1];
    m->tcp_vx = 1000.0 * m->arm.xd[0];
    m->tcp_vy = 1000.0 * m->arm.xd[1];
}
