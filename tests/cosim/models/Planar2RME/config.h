/* Planar2RME: the bundled plant with its Model Exchange interface only (test model).
 *
 * Same ModelData and equations as fmus/Planar2R (reached through the build's
 * -I fmus/common); the test fixture copies fmus/Planar2R/variables.toml beside this file. */
#ifndef PLANAR2R_ME_CONFIG_H
#define PLANAR2R_ME_CONFIG_H

#include "../Planar2R/config.h"
#undef MODEL_IDENTIFIER
#undef CO_SIMULATION

#define MODEL_IDENTIFIER Planar2RME
#define MODEL_EXCHANGE

#endif
