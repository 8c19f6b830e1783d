/* The master's per-step cycle and a block of closed-loop steps with the plant FMU in this
 * process: the twins of cosim/master/cycle.py and of the loop of cosim/master/loop.py
 * (_Loop.block), equal to the bit.
 *
 * A record row is [step, t, y (ny), r (nr), u (n), theta (p), diag (nd), status] with
 * ny = 2n + nx + m, nr = nx + 2m, nd = 2m + n + 2 and p = p_d + pk (cosim/master/layout.py).
 * conv holds a run's constants: [y_scale (ny), y_offset (ny), u_scale (n), u_offset (n),
 * the largest |dx| over the position rows, the largest |qd_i|, the largest |u_i|].
 */
#ifndef RC_CYCLE_H
#define RC_CYCLE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "laws.h"
#include "robot.h"

/* The master's verdicts after the law's statuses (cosim/master/layout.py). */
enum {
    RC_TASK_ERROR_LIMIT = 3,
    RC_NONFINITE_OUTPUT = 4,
    RC_JOINT_SPEED_LIMIT = 5,
    RC_COMMAND_LIMIT = 6
};

/* Run the law on one row (t and r already filled): y_raw (FMU units) to SI into the row,
 * theta_k into the row, the law, the divergence limits, the status; on status 0 the command
 * in FMU units into u_raw and theta advanced to theta_{k+1}. Returns the status. work:
 * rc_law_workspace_size(d) doubles. */
RC_API int64_t rc_cycle(const rc_robot *d, const rc_law *p, const double *conv, double *theta,
                        double *theta_next, const double *y_raw, double *u_raw, double *row,
                        double h, double *work);

/* The FMI functions of a Co-Simulation FMU (fmi2Functions.h, fmi3Functions.h). */
typedef int (*rc_fmi2_get_real)(void *instance, const unsigned int *vr, size_t nvr,
                                double *value);
typedef int (*rc_fmi2_set_real)(void *instance, const unsigned int *vr, size_t nvr,
                                const double *value);
typedef int (*rc_fmi2_do_step)(void *instance, double t, double h, int no_prior_state);
typedef int (*rc_fmi3_get_float64)(void *instance, const uint32_t *vr, size_t nvr,
                                   double *values, size_t n_values);
typedef int (*rc_fmi3_set_float64)(void *instance, const uint32_t *vr, size_t nvr,
                                   const double *values, size_t n_values);
typedef int (*rc_fmi3_do_step)(void *instance, double t, double h, bool no_prior_state,
                               bool *event_handling_needed, bool *terminate_simulation,
                               bool *early_return, double *last_successful_time);

/* One instance of a Co-Simulation FMU, initialised, as the block calls it: the FMI 2.0
 * functions or the FMI 3.0 ones (the others NULL), the value references of the port map's
 * outputs (y, ny of them) and inputs (u, n), and the buffers they are read into and written
 * from (FMU units). */
typedef struct rc_fmu {
    int64_t fmi3;
    void *instance;
    rc_fmi2_get_real fmi2GetReal;
    rc_fmi2_set_real fmi2SetReal;
    rc_fmi2_do_step fmi2DoStep;
    rc_fmi3_get_float64 fmi3GetFloat64;
    rc_fmi3_set_float64 fmi3SetFloat64;
    rc_fmi3_do_step fmi3DoStep;
    const uint32_t *outputs;
    int64_t n_outputs;
    const uint32_t *inputs;
    int64_t n_inputs;
    double *y;
    double *u;
    bool *event_handling_needed, *terminate_simulation, *early_return; /* FMI 3.0 */
    double *last_successful_time;                                       /* FMI 3.0 */
} rc_fmu;

/* Which FMI call ended a block (rc_block.failed). */
enum {
    RC_CALL_NONE = 0,
    RC_CALL_GET = 1,       /* fmi2GetReal or fmi3GetFloat64 returned worse than Warning */
    RC_CALL_SET = 2,       /* fmi2SetReal or fmi3SetFloat64 */
    RC_CALL_DO_STEP = 3,   /* fmi2DoStep or fmi3DoStep */
    RC_CALL_TERMINATE = 4  /* fmi3DoStep asked to terminate the simulation */
};

/* A block of rows: what the caller asks, then what happened. */
typedef struct rc_block {
    int64_t rows;          /* rows of the buffer to run at most (prefilled: step, t, r) */
    int64_t columns;       /* doubles per row of the buffer: the record row's, or more
                            * (columns of the caller's own after it, left alone) */
    int64_t k0;            /* the step number k of row 0 */
    int64_t last_row;      /* the run's last step number: no doStep after its row */
    double t0, h;          /* t_k = t0 + k h (s) */
    double deadline;       /* CLOCK_MONOTONIC (s): return after the first step past it */
    int64_t *cursor;       /* set to 3 k + (0 get, 1 set, 2 doStep) before each FMI call */
    int64_t done;          /* out: rows recorded */
    int64_t steps;         /* out: doSteps completed */
    int64_t status;        /* out: the cycle's status of the last row done */
    int64_t failed;        /* out: RC_CALL_* */
    int64_t fmi_status;    /* out: the FMI status of the failed call */
    int64_t row;           /* out: the row of the failed call */
} rc_block;

/* Loop over rows: read y, rc_cycle, write u, doStep(t_k, h); stop after a nonzero cycle
 * status (no write, no step), the row of last_row (no step), a failed FMI call, b->rows
 * rows or the deadline. theta holds theta_k of the first row on entry, of the next row on
 * return. */
RC_API void rc_run_block(const rc_robot *d, const rc_law *p, const double *conv,
                         const rc_fmu *fmu, double *theta, double *theta_next, double *rows,
                         double *work, rc_block *b);

/* sizeof then the offset of each field, for rc_fmu and rc_block (as rc_robot_layout). */
RC_API int64_t rc_fmu_layout(int64_t *out, int64_t capacity);
RC_API int64_t rc_block_layout(int64_t *out, int64_t capacity);

#endif
