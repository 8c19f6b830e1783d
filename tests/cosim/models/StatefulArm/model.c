/* StatefulArm equations: the bundled plant's, except that every initialisation moves the
 * start of joint 1 by 1 mrad further than the one before, in whichever instance it happens:
 * a count kept in a global variable, the bug this model exists to exhibit. */
#include "model.h"

#define initialize planar2rInitialize
#include "../Planar2R/model.c"
#undef initialize

static unsigned long initialisations = 0;

void initialize(ModelData *m) {
    planar2rInitialize(m);
    m->q[0] += 1e-3 * (double)initialisations++;
}
