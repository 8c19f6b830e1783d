/* Timing loops of benchmarks/native.py: a kernel called through its address, as compiled
 * code calls it (prototypes of controller/native/c/robot.h), count times in a row. q[0] is
 * nudged before each call so that nothing can be hoisted; the first output entry is summed
 * into *sink so that nothing can be dropped. Returns the seconds per call. */
#include <stdint.h>
#include <time.h>

#include "robot.h"

#define BENCH_API __attribute__((visibility("default")))

typedef void (*Y_d_fn)(const rc_robot *, const double *, const double *, const double *,
                       const double *, double *, double *);
typedef void (*jacobian_fn)(const rc_robot *, const double *, const double *, double *,
                            double *);

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

BENCH_API double bench_Y_d(Y_d_fn Y_d, const rc_robot *d, double *q, const double *qd,
                           const double *z, const double *zd, double *Y, double *work,
                           int64_t count, double *sink)
{
    double acc = 0.0;
    const double start = seconds();
    for (int64_t k = 0; k < count; k++) {
        q[0] += 1e-9;
        Y_d(d, q, qd, z, zd, Y, work);
        acc += Y[0];
    }
    const double elapsed = seconds() - start;
    *sink = acc;
    return elapsed / (double)count;
}

BENCH_API double bench_jacobian(jacobian_fn jacobian, const rc_robot *d, double *q,
                                const double *a_k, double *J, double *work, int64_t count,
                                double *sink)
{
    double acc = 0.0;
    const double start = seconds();
    for (int64_t k = 0; k < count; k++) {
        q[0] += 1e-9;
        jacobian(d, q, a_k, J, work);
        acc += J[0];
    }
    const double elapsed = seconds() - start;
    *sink = acc;
    return elapsed / (double)count;
}

/* fmi2DoStep through its address, count steps from t0 + k0 h on (t_k from the counter). */
typedef int (*do_step_fn)(void *, double, double, int);

BENCH_API double bench_do_step(do_step_fn do_step, void *instance, double t0, double h,
                               int64_t k0, int64_t count, int64_t *status)
{
    const double start = seconds();
    *status = 0;
    for (int64_t k = 0; k < count; k++) {
        const int st = do_step(instance, t0 + (double)(k0 + k) * h, h, 1);
        if (st > 1) {
            *status = st;
            break;
        }
    }
    return (seconds() - start) / (double)count;
}

/* A law step of controller/native/c/laws.h through its address; y[0] (q_1) is nudged. */
typedef int64_t (*law_fn)(const rc_robot *, const void *, const double *, const double *,
                          const double *, double, double *, double *, double *, double *);

BENCH_API double bench_law(law_fn law, const rc_robot *d, const void *p, const double *theta,
                           double *y, const double *r, double h, double *u, double *theta_next,
                           double *diag, double *work, int64_t count, double *sink)
{
    double acc = 0.0;
    const double start = seconds();
    for (int64_t k = 0; k < count; k++) {
        y[0] += 1e-9;
        acc += (double)law(d, p, theta, y, r, h, u, theta_next, diag, work) + u[0];
    }
    const double elapsed = seconds() - start;
    *sink = acc;
    return elapsed / (double)count;
}
