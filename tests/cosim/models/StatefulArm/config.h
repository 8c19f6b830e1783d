/* StatefulArm: the bundled plant with a global variable shared by all its instances (test
 * model of a non-reentrant vendor binary).
 *
 * Same ModelData and equations as fmus/Planar2R (reached through the build's
 * -I fmus/common); the test fixture copies fmus/Planar2R/variables.toml beside this file. */
#ifndef STATEFUL_ARM_CONFIG_H
#define STATEFUL_ARM_CONFIG_H

#include "../Planar2R/config.h"
#undef MODEL_IDENTIFIER
#undef MODEL_EXCHANGE

#define MODEL_IDENTIFIER StatefulArm
#define CO_SIMULATION

#endif
