/* StallThenCrash equations: the bundled plant's; the step that starts at STALL_TIME sleeps
 * STALL_SECONDS once, and the step that starts at FAULT_TIME writes through NULL (SIGSEGV). */
#include <time.h>

#include "model.h"

#define calculateDerivatives planar2rDerivatives
#include "../Planar2R/model.c"
#undef calculateDerivatives

static int *volatile nowhere = 0;
static int stalled = 0;

void calculateDerivatives(ModelData *m, double time) {
    planar2rDerivatives(m, time);
    if (time > STALL_TIME + 1e-9 && !stalled) {
        struct timespec pause = {0, (long)(STALL_SECONDS * 1e9)};
        stalled = 1;
        nanosleep(&pause, NULL);
    }
    if (time > FAULT_TIME + 1e-9) *nowhere = 1;
}
