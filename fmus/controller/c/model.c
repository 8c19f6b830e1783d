/* The controller FMU's equations: the law of config.h as a sampled system, on robocosim's C
 * laws (laws.h: the twins of the numba kernels, equal to the bit) and the robot's tables
 * (robot_data.c: ROBOT).
 *
 * Outputs at t_k (calculateOutputs, whenever an input changed): the reference r(t_k), the
 * law's command u_k, the diagnostics and the next estimates theta_{k+1}, all from the inputs
 * y_k just set and the estimates theta_k. doStep(t_k, h) then makes theta_{k+1} the state
 * (updateDiscreteStates): the command read right after the inputs are set is the one for
 * [t_k, t_k + h], and it depends directly on those inputs. */
#include <float.h>
#include <math.h>

#include "model.h"

/* -DBL_MAX and DBL_MAX stand for an unbounded side of the projection's box. */
static double bound(double value) {
    return value == -DBL_MAX ? -INFINITY : value == DBL_MAX ? INFINITY : value;
}

void initialize(ModelData *m) {
    for (int i = 0; i < LAW_NTHETA; i++) m->theta[i] = m->theta_start[i];
    for (int i = 0; i < RC_PK; i++) {
        m->lower[i] = bound(m->projection_lower[i]);
        m->upper[i] = bound(m->projection_upper[i]);
    }
}

/* The law's parameters as laws.h takes them, pointing into m. */
static rc_law law_of(const ModelData *m) {
    const LawGains *g = &m->gains;
    return (rc_law){
        .law = LAW_CODE, .p_d = LAW_P_D, .K = g->K, .K_null = g->K_null, .lambda_c = g->lambda_c,
        .alpha = g->alpha, .beta = g->beta, .Gamma_d = g->Gamma_d, .Gamma_k = g->Gamma_k,
        .projection = g->projection.enabled, .lower = m->lower, .upper = m->upper,
        .det_floor = g->projection.det_floor, .posture = g->null_space.kind,
        .k_null = g->null_space.gain, .q_posture = g->null_space.posture,
        .floor = g->null_space.floor, .damping = g->null_space.damping};
}

void calculateDerivatives(ModelData *m, double time) {
    (void)m;
    (void)time;
}

void calculateOutputs(ModelData *m, double time) {
#if defined(TRAJECTORY_CIRCLE)
    circle_sample(&m->circle, time, m->r);
#elif defined(TRAJECTORY_POINT_TO_POINT)
    point_to_point_sample(&m->point_to_point, time, m->r);
#else
    (void)time; /* TRAJECTORY_INPUTS: r is set by the importer */
#endif
    const rc_law law = law_of(m);
    m->status = (int32_t)rc_law_step(&ROBOT, &law, m->theta, m->y, m->r, m->sample_period,
                                     m->u, m->theta_next, m->diag, m->work);
    m->projected = (int32_t)m->diag[LAW_NDIAG - 1];
}

const char *updateDiscreteStates(ModelData *m, double time, double h) {
    (void)time;
    (void)h; /* the law's Euler step is sample_period, and h equals it (SOLVER_STEP) */
    if (m->status == RC_SINGULAR)
        return "the law cannot act: J_hat is near-singular (status 2)";
    if (m->status != RC_OK)
        return "the law's command or next estimates are not finite (status 1, diverged)";
    for (int i = 0; i < LAW_NTHETA; i++) m->theta[i] = m->theta_next[i];
    return NULL;
}
