/* SlowStepAt05s: the bundled plant, whose step from t = 0.5 s takes SLOW_SECONDS longer
 * (once: it sleeps that long in its first derivative call after 0.5 s); a test model for
 * the overruns of paced runs.
 *
 * Same ModelData and equations as fmus/Planar2R (reached through the build's
 * -I fmus/common); the test fixture copies fmus/Planar2R/variables.toml beside this file. */
#ifndef SLOW_STEP_AT_05S_CONFIG_H
#define SLOW_STEP_AT_05S_CONFIG_H

#include "../Planar2R/config.h"
#undef MODEL_IDENTIFIER
#undef MODEL_EXCHANGE

#define MODEL_IDENTIFIER SlowStepAt05s
#define CO_SIMULATION

/* The communication point whose step is slow (s), and by how much (s). */
#define FAULT_TIME 0.5
#define SLOW_SECONDS 0.02

#endif
