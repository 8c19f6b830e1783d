/* Decay equations: x(0) = x0, x' = -rate x. */
#include "model.h"

void initialize(ModelData *m) { m->x = m->x0; }

void calculateDerivatives(ModelData *m, double time) {
    (void)time;
    m->der_x = -m->rate * m->x;
}

void calculateOutputs(ModelData *m, double time) {
    (void)m;
    (void)time;
}
