/* Planar2RME equations: exactly the bundled plant's. */
#include "../Planar2R/model.c"
#include "../Planar2R/planar2r.c" /* the robot library the plant model calls */
