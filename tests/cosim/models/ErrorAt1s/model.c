/* ErrorAt1s equations: the bundled plant's until FAULT_TIME; in the step that starts there
 * the derivatives become NaN after a logged error, so the shared glue's doStep returns
 * Error (the state is no longer finite). */
#include <math.h>
#include <stddef.h>

#include "model.h"

#define calculateDerivatives planar2rDerivatives
#include "../Planar2R/model.c"
#undef calculateDerivatives

void calculateDerivatives(ModelData *m, double time) {
    planar2rDerivatives(m, time);
    if (time > FAULT_TIME + 1e-9) {
        const ModelInstance *comp =
            (const ModelInstance *)((const char *)m - offsetof(ModelInstance, modelData));
        logError(comp, "injected fault: the drive reports an overcurrent at t = %g s", time);
        m->der_qd[0] = m->der_qd[1] = NAN;
    }
}
