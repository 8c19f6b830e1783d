/* Gain: y = k u, no state. */
#include "model.h"

void initialize(ModelData *m) { (void)m; }

void calculateDerivatives(ModelData *m, double time) {
    (void)m;
    (void)time;
}

void calculateOutputs(ModelData *m, double time) {
    (void)time;
    m->y1 = m->k * m->u1;
    m->y2 = m->k * m->u2;
}
