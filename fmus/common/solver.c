/* Co-Simulation for every model: doStep holds the inputs and advances the model in steps of
 * SOLVER_STEP (config.h, needed only with CO_SIMULATION): fixed-step RK4 over the model's
 * calculateDerivatives, or, for a model whose config.h defines DISCRETE_STEP (a sampled
 * controller), one call of its updateDiscreteStates per step from the outputs at the step's
 * start. */
#include <math.h>

#include "model.h"

#ifdef CO_SIMULATION

/* A communication point this close to the FMU's time (in solver steps) is the same point. */
#define TIME_TOLERANCE 1e-6

#define STATE_ARRAY (N_STATES > 0 ? N_STATES : 1)

/* The number of solver steps in a communication step of size h, or -1 after logging why
 * the communication point or the step size is refused. */
static double stepCount(ModelInstance *comp, const char *function, double t, double h,
                        double dt) {
    double n = h / dt;
    if (!isfinite(t) || fabs(t - comp->time) > TIME_TOLERANCE * dt) {
        logError(comp, "%s: unexpected communication point %.15g s: expected %.15g s, the end "
                 "of the previous step", function, t, comp->time);
    } else if (!(h > 0) || !isfinite(h)) {
        logError(comp, "%s: communication step size %g s: expected a positive value",
                 function, h);
    } else if (fabs(n - round(n)) > TIME_TOLERANCE || round(n) < 1) {
        logError(comp, "%s: communication step size %.15g s is not an integer multiple of the "
                 "solver step %.15g s: expected n * %.15g s, e.g. %.15g s", function, h, dt, dt,
                 fmax(1.0, round(n)) * dt);
    } else {
        return round(n);
    }
    return -1;
}

#ifdef DISCRETE_STEP

/* One sample of a discrete model: its outputs at t from the inputs held, then the update of
 * its discrete states to t + h. False (logged) when the model refuses the update. */
static bool discreteStep(ModelInstance *comp, const char *function, double t, double h) {
    updateValues(comp);
    const char *problem = updateDiscreteStates(&comp->modelData, t, h);
    comp->isDirtyValues = true;
    if (!problem) return true;
    logError(comp, "%s: %s at t = %.15g s", function, problem, t);
    return false;
}

Status doStep(ModelInstance *comp, const char *function, double currentCommunicationPoint,
              double communicationStepSize) {
    if (!allowedIn(comp, function, NULL, StepMode)) return Error;
    const double dt = SOLVER_STEP(&comp->modelData);
    double n = stepCount(comp, function, currentCommunicationPoint, communicationStepSize, dt);
    if (n < 0) return Error;
    for (uint64_t i = 0; i < (uint64_t)n; i++) {
        if (!discreteStep(comp, function, comp->time, dt)) return Error;
        comp->nSteps++;
        comp->time = comp->startTime + (double)comp->nSteps * dt;
    }
    comp->isDirtyValues = true;
    return OK;
}

#else /* fixed-step RK4 */

/* One classical RK4 step of size h from time t, inputs held:
 * x1 = x0 + h/6 (k1 + 2 k2 + 2 k3 + k4). fmus/twin.py does the same arithmetic. */
static void rk4Step(ModelInstance *comp, double t, double h) {
    static const double stage[4] = {0.0, 0.5, 0.5, 1.0}, weight[4] = {1.0, 2.0, 2.0, 1.0};
    ModelData *m = &comp->modelData;
    double x0[STATE_ARRAY], x[STATE_ARRAY], k[STATE_ARRAY], sum[STATE_ARRAY];
    readStates(comp, x0);
    for (int s = 0; s < 4; s++) {
        if (s > 0) {
            for (int i = 0; i < N_STATES; i++) x[i] = x0[i] + (stage[s] * h) * k[i];
            writeStates(comp, x);
        }
        calculateDerivatives(m, t + stage[s] * h);
        readDerivatives(comp, k);
        for (int i = 0; i < N_STATES; i++) sum[i] = s == 0 ? k[i] : sum[i] + weight[s] * k[i];
    }
    for (int i = 0; i < N_STATES; i++) x[i] = x0[i] + (h / 6.0) * sum[i];
    writeStates(comp, x);
}

static bool statesFinite(const ModelInstance *comp) {
    double x[STATE_ARRAY];
    readStates(comp, x);
    for (int i = 0; i < N_STATES; i++)
        if (!isfinite(x[i])) return false;
    return true;
}

Status doStep(ModelInstance *comp, const char *function, double currentCommunicationPoint,
              double communicationStepSize) {
    if (!allowedIn(comp, function, NULL, StepMode)) return Error;
    const double dt = SOLVER_STEP(&comp->modelData);
    double n = stepCount(comp, function, currentCommunicationPoint, communicationStepSize, dt);
    if (n < 0) return Error;
    for (uint64_t i = 0; i < (uint64_t)n; i++) {
        rk4Step(comp, comp->time, dt);
        comp->nSteps++;
        comp->time = comp->startTime + (double)comp->nSteps * dt;
        if (!statesFinite(comp)) {
            comp->isDirtyValues = true;
            logError(comp, "%s: the state is no longer finite at t = %.15g s (diverged)",
                     function, comp->time);
            return Error;
        }
    }
    comp->isDirtyValues = true;
    return OK;
}

#endif /* DISCRETE_STEP */

#else /* a Model Exchange only FMU: no instance is ever in StepMode */

Status doStep(ModelInstance *comp, const char *function, double currentCommunicationPoint,
              double communicationStepSize) {
    (void)currentCommunicationPoint;
    (void)communicationStepSize;
    return comp ? unsupported(comp, function) : Error;
}

#endif
