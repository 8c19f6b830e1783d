/* Decay: x' = -rate x, a Model-Exchange-only test model for the generic glue and build. */
#ifndef CONFIG_H
#define CONFIG_H

#include "modelDescription.h"

#define MODEL_IDENTIFIER Decay
#define MODEL_EXCHANGE

typedef struct {
    double rate, x0, x, der_x;
} ModelData;

#endif
