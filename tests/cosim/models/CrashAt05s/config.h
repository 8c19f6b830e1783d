/* CrashAt05s: the bundled plant, which dereferences NULL in the step from t = 0.5 s (test model).
 *
 * Same ModelData and equations as fmus/Planar2R (reached through the build's
 * -I fmus/common); the test fixture copies fmus/Planar2R/variables.toml beside this file. */
#ifndef CRASH_AT_05S_CONFIG_H
#define CRASH_AT_05S_CONFIG_H

#include "../Planar2R/config.h"
#undef MODEL_IDENTIFIER
#undef MODEL_EXCHANGE

#define MODEL_IDENTIFIER CrashAt05s
#define CO_SIMULATION

/* The communication point whose step crashes (s). */
#define FAULT_TIME 0.5

#endif
