/* SlowStepAt05s equations: the bundled plant's; the first derivative call after FAULT_TIME
 * sleeps SLOW_SECONDS, once per loaded binary. */
#include <time.h>

#include "model.h"

#define calculateDerivatives planar2rDerivatives
#include "../Planar2R/model.c"
#undef calculateDerivatives

static int slept = 0;

void calculateDerivatives(ModelData *m, double time) {
    planar2rDerivatives(m, time);
    if (time > FAULT_TIME + 1e-9 && !slept) {
        struct timespec pause = {0, (long)(SLOW_SECONDS * 1e9)};
        slept = 1;
        while (nanosleep(&pause, &pause) != 0) {
        }
    }
}
