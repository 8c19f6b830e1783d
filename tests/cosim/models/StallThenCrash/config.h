/* StallThenCrash: the bundled plant, whose step at t = 0.25 s takes STALL_SECONDS of wall
 * time (once per loaded binary) and whose step from t = 0.5 s dereferences NULL (test model:
 * rows older than the master's flush period must be on disk when the process dies).
 *
 * Same ModelData and equations as fmus/Planar2R (reached through the build's
 * -I fmus/common); the test fixture copies fmus/Planar2R/variables.toml beside this file. */
#ifndef STALL_THEN_CRASH_CONFIG_H
#define STALL_THEN_CRASH_CONFIG_H

#include "../Planar2R/config.h"
#undef MODEL_IDENTIFIER
#undef MODEL_EXCHANGE

#define MODEL_IDENTIFIER StallThenCrash
#define CO_SIMULATION

/* The communication point whose step stalls (s), for how long (s), and the one that crashes. */
#define STALL_TIME 0.25
#define STALL_SECONDS 0.3
#define FAULT_TIME 0.5

#endif
