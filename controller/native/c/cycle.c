/* One communication step on the controller side: the twin of cosim/master/cycle.py. */
#include <math.h>

#include "cycle.h"
#include "scratch.h"

RC_API int64_t rc_cycle(const rc_robot *d, const rc_law *p, const double *conv, double *theta,
                        double *theta_next, const double *y_raw, double *u_raw, double *row,
                        double h, double *work)
{
    const int64_t n = d->n, mp = d->m_pos;
    const int64_t m = mp + 3 * d->orient, nx = mp + 4 * d->orient;
    const int64_t ny = 2 * n + nx + m, nr = nx + 2 * m, nd = 2 * m + n + 2;
    const int64_t count = p->p_d + d->pk;
    const int64_t cy = 2, cr = cy + ny, cu = cr + nr, ct = cu + n, cd = ct + count;
    const int64_t cs = cd + nd;
    const double *y_scale = conv, *y_offset = conv + ny;
    const double *u_scale = conv + 2 * ny, *u_offset = conv + 2 * ny + n;
    const int64_t k = 2 * ny + 2 * n;
    const double max_err = conv[k], max_speed = conv[k + 1], max_u = conv[k + 2];
    double *y = row + cy, *u = row + cu, *diag = row + cd;
    int64_t status = 0;
    for (int64_t i = 0; i < ny; i++) {
        y[i] = y_raw[i] * y_scale[i] + y_offset[i];
        if (!isfinite(y[i]))
            status = RC_NONFINITE_OUTPUT;
    }
    rc_copy(row + ct, theta, count);
    if (status == 0) {
        status = rc_law_step(d, p, theta, y, row + cr, h, u, theta_next, diag, work);
    } else {
        rc_fill(u, n, NAN);
        rc_fill(diag, nd, NAN);
        diag[nd - 1] = 0.0; /* "projected" is an integer column */
    }
    if (status == 0) {
        double err = 0.0;
        for (int64_t i = 0; i < mp; i++)
            err += diag[i] * diag[i];
        for (int64_t i = 0; i < n; i++) {
            if (fabs(y[n + i]) > max_speed)
                status = RC_JOINT_SPEED_LIMIT;
            else if (fabs(u[i]) > max_u && status == 0)
                status = RC_COMMAND_LIMIT;
        }
        if (sqrt(err) > max_err)
            status = RC_TASK_ERROR_LIMIT;
    }
    row[cs] = (double)status;
    if (status == 0) {
        for (int64_t i = 0; i < n; i++)
            u_raw[i] = (u[i] - u_offset[i]) / u_scale[i];
        rc_copy(theta, theta_next, count);
    }
    return status;
}
