/* SleepAt05s equations: the bundled plant's until FAULT_TIME; in the step that starts there
 * they sleep forever (pause() returns only for a signal that is caught; none is). */
#include <unistd.h>

#include "model.h"

#define calculateDerivatives planar2rDerivatives
#include "../Planar2R/model.c"
#undef calculateDerivatives

void calculateDerivatives(ModelData *m, double time) {
    planar2rDerivatives(m, time);
    if (time > FAULT_TIME + 1e-9) {
        for (;;) pause();
    }
}
