/* VendorArm: the bundled plant's arm as another vendor might package it (FMI 3.0 test model).
 *
 * Other names, degrees and millimetres, an encoder zero offset on axis 2, fixed link
 * geometry and payload mount (30 deg, as the bundled arm's). The equations are the bundled
 * plant's (fmus/Planar2R/model.c, reached through the build's -I fmus/common), run on an
 * embedded Planar2RData; model.c converts units. */
#ifndef VENDOR_ARM_CONFIG_H
#define VENDOR_ARM_CONFIG_H

#include <stdint.h>

#include "modelDescription.h"

/* The bundled plant's ModelData, under another name */
#define ModelData Planar2RData
#include "../Planar2R/config.h"
#undef ModelData
#undef MODEL_IDENTIFIER
#undef MODEL_EXCHANGE
#undef SOLVER_STEP
#undef CHECK_PARAMETERS /* the payload's inertia is one number here, checked > 0 on set */

#define MODEL_IDENTIFIER VendorArm
#define CO_SIMULATION

#define SOLVER_STEP(m) ((m)->integrator_step)

typedef struct {
    /* inputs */
    double axis_1_torque, axis_2_torque, axis_1_speedCmd, axis_2_speedCmd;
    /* outputs (angles, speeds and servo integrals are the continuous states) */
    double axis_1_angle, axis_2_angle, axis_1_speed, axis_2_speed;
    double tcp_x, tcp_y, tcp_vx, tcp_vy;
    /* parameters */
    double payload_mass, payload_length, payload_inertia;
    double axis_1_angle0, axis_2_angle0, axis_1_speed0, axis_2_speed0;
    int32_t drive_mode;
    double drive_kv, drive_ki, integrator_step;
    /* locals */
    double der_axis_1_speed, der_axis_2_speed;
    double axis_1_speedErrorIntegral, axis_2_speedErrorIntegral;
    double der_axis_1_speedErrorIntegral, der_axis_2_speedErrorIntegral;
    /* not variables: the bundled plant's equations run on this */
    Planar2RData arm;
} ModelData;

#endif
