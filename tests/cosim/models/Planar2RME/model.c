/* Planar2RME equations: exactly the bundled plant's. */
#include "../Planar2R/model.c"
