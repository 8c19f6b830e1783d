/* Gain: y_i = k u_i, two channels of direct feedthrough (test model): an actuator between the
 * controller and the plant of an SSP system, or two of them in an algebraic loop. */
#ifndef GAIN_CONFIG_H
#define GAIN_CONFIG_H

#include "modelDescription.h"

#define MODEL_IDENTIFIER Gain
#define CO_SIMULATION

#define SOLVER_STEP(m) ((m)->solver_step)

typedef struct {
    double u1, u2, y1, y2, k, solver_step;
} ModelData;

#endif
