/* Planar2RHand: the bundled plant as it was written by hand before it was generated from
 * its description (test oracle and benchmark reference; docs/plant.md). */
#ifndef CONFIG_H
#define CONFIG_H

#include <stdint.h>

/* generated from variables.toml: INSTANTIATION_TOKEN, the ValueReference enum (vr_tau1, ...),
 * MODEL_VARIABLES and MODEL_STATES */
#include "modelDescription.h"

#define MODEL_IDENTIFIER Planar2RHand
#define CO_SIMULATION
#define MODEL_EXCHANGE

/* The fixed RK4 step inside doStep (s): a parameter of this model. */
#define SOLVER_STEP(m) ((m)->solver_step)

typedef struct {
    /* inputs */
    double tau1, tau2, qd1_cmd, qd2_cmd;
    /* outputs: the joint state (also continuous states) and the tool tip */
    double q1, q2, qd1, qd2, x1, x2, xd1, xd2;
    /* parameters */
    double l1, l2, m1, m2, lc1, lc2, I1, I2;
    double tool_length, tool_mass, tool_angle, tool_inertia;
    double damping1, damping2;
    double q1_start, q2_start, qd1_start, qd2_start;
    int32_t input_mode;
    double servo_kv, servo_ki, solver_step;
    /* locals: the other continuous states and the derivatives that are not states */
    double der_qd1, der_qd2;
    double servo_integral1, servo_integral2, der_servo_integral1, der_servo_integral2;
    /* not variables: set by initialize() from the parameters */
    double a_d[4]; /* [A3, A4, A1, A2], the paper's order */
    double a_k[3]; /* [l1, l2 + lt cos q0, lt sin q0] */
} ModelData;

#endif
