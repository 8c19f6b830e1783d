/* A block of closed-loop steps on a Co-Simulation FMU in this process: the twin of the loop
 * of cosim/master/loop.py (_Loop.block) and of the calls of cosim/fmu/slave.py (CoSimPlant:
 * read, write, step), each FMI call through the FMU's own function pointer.
 *
 *     for each row k:  y = get(outputs)          (a status worse than Warning fails)
 *                      status = rc_cycle(...)    (nonzero: the verdict, nothing sent)
 *                      k = last_row: stop        (the last row has no step after it)
 *                      set(inputs, u)
 *                      doStep(t0 + k h, h)       (FMI 3.0: terminateSimulation fails too)
 *                      past the deadline: stop
 */
#include <stddef.h>
#include <time.h>

#include "cycle.h"

#define RC_WARNING 1

static double monotonic_seconds(void)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)now.tv_sec + 1e-9 * (double)now.tv_nsec;
}

static int get_outputs(const rc_fmu *f)
{
    const size_t count = (size_t)f->n_outputs;
    if (f->fmi3)
        return f->fmi3GetFloat64(f->instance, f->outputs, count, f->y, count);
    return f->fmi2GetReal(f->instance, f->outputs, count, f->y);
}

static int set_inputs(const rc_fmu *f)
{
    const size_t count = (size_t)f->n_inputs;
    if (f->fmi3)
        return f->fmi3SetFloat64(f->instance, f->inputs, count, f->u, count);
    return f->fmi2SetReal(f->instance, f->inputs, count, f->u);
}

/* doStep; RC_CALL_NONE, or the call that failed with its status in *status. */
static int64_t do_step(const rc_fmu *f, double t, double h, int *status)
{
    if (!f->fmi3) {
        *status = f->fmi2DoStep(f->instance, t, h, 1);
        return *status > RC_WARNING ? RC_CALL_DO_STEP : RC_CALL_NONE;
    }
    *status = f->fmi3DoStep(f->instance, t, h, true, f->event_handling_needed,
                            f->terminate_simulation, f->early_return,
                            f->last_successful_time);
    if (*status <= RC_WARNING && *f->terminate_simulation)
        return RC_CALL_TERMINATE;
    return *status > RC_WARNING ? RC_CALL_DO_STEP : RC_CALL_NONE;
}

static void failed(rc_block *b, int64_t call, int status, int64_t row)
{
    b->failed = call;
    b->fmi_status = status;
    b->row = row;
}

RC_API void rc_run_block(const rc_robot *d, const rc_law *p, const double *conv,
                         const rc_fmu *fmu, double *theta, double *theta_next, double *rows,
                         double *work, rc_block *b)
{
    const int64_t width = b->columns;
    (void)d;
    b->done = b->steps = b->status = 0;
    b->failed = RC_CALL_NONE;
    b->fmi_status = 0;
    b->row = -1;
    for (int64_t row = 0; row < b->rows; row++) {
        const int64_t k = b->k0 + row;
        int status;
        *b->cursor = 3 * k;
        status = get_outputs(fmu);
        if (status > RC_WARNING) {
            failed(b, RC_CALL_GET, status, row);
            return;
        }
        b->status = rc_cycle(d, p, conv, theta, theta_next, fmu->y, fmu->u, rows + row * width,
                             b->h, work);
        b->done = row + 1;
        if (b->status != 0 || k == b->last_row)
            return;
        *b->cursor = 3 * k + 1;
        status = set_inputs(fmu);
        if (status > RC_WARNING) {
            failed(b, RC_CALL_SET, status, row);
            return;
        }
        *b->cursor = 3 * k + 2;
        const int64_t call = do_step(fmu, b->t0 + (double)k * b->h, b->h, &status);
        if (call != RC_CALL_NONE) {
            failed(b, call, status, row);
            return;
        }
        b->steps++;
        if (monotonic_seconds() > b->deadline)
            return;
    }
}

#define RC_FMU_FIELDS(X)                                                                   \
    X(fmi3) X(instance) X(fmi2GetReal) X(fmi2SetReal) X(fmi2DoStep) X(fmi3GetFloat64)      \
    X(fmi3SetFloat64) X(fmi3DoStep) X(outputs) X(n_outputs) X(inputs) X(n_inputs) X(y) X(u)  \
    X(event_handling_needed) X(terminate_simulation) X(early_return) X(last_successful_time)
#define RC_BLOCK_FIELDS(X)                                                                 \
    X(rows) X(columns) X(k0) X(last_row) X(t0) X(h) X(deadline) X(cursor) X(done) X(steps)  \
    X(status) X(failed) X(fmi_status) X(row)

static int64_t copy_layout(const int64_t *layout, int64_t count, int64_t *out,
                           int64_t capacity)
{
    for (int64_t k = 0; k < count && k < capacity; k++)
        out[k] = layout[k];
    return count;
}

#define RC_FMU_OFFSET(field) (int64_t)offsetof(rc_fmu, field),
#define RC_BLOCK_OFFSET(field) (int64_t)offsetof(rc_block, field),

RC_API int64_t rc_fmu_layout(int64_t *out, int64_t capacity)
{
    const int64_t layout[] = {(int64_t)sizeof(rc_fmu), RC_FMU_FIELDS(RC_FMU_OFFSET)};
    return copy_layout(layout, (int64_t)(sizeof layout / sizeof layout[0]), out, capacity);
}

RC_API int64_t rc_block_layout(int64_t *out, int64_t capacity)
{
    const int64_t layout[] = {(int64_t)sizeof(rc_block), RC_BLOCK_FIELDS(RC_BLOCK_OFFSET)};
    return copy_layout(layout, (int64_t)(sizeof layout / sizeof layout[0]), out, capacity);
}
