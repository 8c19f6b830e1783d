/* SpinAt05s equations: the bundled plant's until FAULT_TIME; in the step that starts there
 * they loop forever on the CPU (a volatile counter, so the loop is not optimised away). */
#include "model.h"

#define calculateDerivatives planar2rDerivatives
#include "../Planar2R/model.c"
#undef calculateDerivatives

static volatile unsigned long spins = 0;

void calculateDerivatives(ModelData *m, double time) {
    planar2rDerivatives(m, time);
    if (time > FAULT_TIME + 1e-9) {
        for (;;) spins++;
    }
}
