/* SpinAt05s: the bundled plant, whose step from t = 0.5 s never returns: it spins on the CPU
 * until a signal ends the process (test model for the per-call timeout of isolated FMUs).
 *
 * Same ModelData and equations as fmus/Planar2R (reached through the build's
 * -I fmus/common); the test fixture copies fmus/Planar2R/variables.toml beside this file. */
#ifndef SPIN_AT_05S_CONFIG_H
#define SPIN_AT_05S_CONFIG_H

#include "../Planar2R/config.h"
#undef MODEL_IDENTIFIER
#undef MODEL_EXCHANGE

#define MODEL_IDENTIFIER SpinAt05s
#define CO_SIMULATION

/* The communication point whose step never returns (s). */
#define FAULT_TIME 0.5

#endif
