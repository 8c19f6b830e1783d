/* ErrorAt1s: the bundled plant, whose doStep returns an error from t = 1 s on (test model).
 *
 * Same ModelData and equations as fmus/Planar2R (reached through the build's
 * -I fmus/common); the test fixture copies fmus/Planar2R/variables.toml beside this file. */
#ifndef ERROR_AT_1S_CONFIG_H
#define ERROR_AT_1S_CONFIG_H

#include "../Planar2R/config.h"
#undef MODEL_IDENTIFIER
#undef MODEL_EXCHANGE

#define MODEL_IDENTIFIER ErrorAt1s
#define CO_SIMULATION

/* The first communication point whose step fails (s). */
#define FAULT_TIME 1.0

#endif
