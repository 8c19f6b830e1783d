/* CrashAt05s equations: the bundled plant's until FAULT_TIME; in the step that starts there
 * they write through a NULL pointer, as a buggy vendor binary might (SIGSEGV). */
#include "model.h"

#define calculateDerivatives planar2rDerivatives
#include "../Planar2R/model.c"
#undef calculateDerivatives

static int *volatile nowhere = 0;

void calculateDerivatives(ModelData *m, double time) {
    planar2rDerivatives(m, time);
    if (time > FAULT_TIME + 1e-9) *nowhere = 1;
}
