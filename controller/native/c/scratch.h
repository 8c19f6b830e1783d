/* The kernels' workspace: one layout of the caller's doubles, carved into the arrays the
 * reference allocates (numpy), for every kernel. Internal to the library. */
#ifndef RC_SCRATCH_H
#define RC_SCRATCH_H

#include <stddef.h>

#include "robot.h"

typedef struct rc_scratch {
    double *R, *a, *S, *P;         /* poses */
    double *W1, *W2, *Wd;          /* angular velocities for qd and z; angular accelerations */
    double *V, *A;                 /* rates and accelerations of P */
    double *Y;                     /* a regressor before T^-1 */
    double *Yb;                    /* a regressor (after T^-1) that a kernel reduces */
    double *ab;                    /* a_k in the derived basis */
    double *zero, *unit, *column;  /* (n,) each */
} rc_scratch;

static inline int64_t rc_max(int64_t a, int64_t b)
{
    return a > b ? a : b;
}

/* The doubles the layout takes; with work non-NULL, sc's arrays point into it. */
static inline int64_t rc_layout(const rc_robot *d, double *work, rc_scratch *sc)
{
    const int64_t nP = d->nf * (d->L + 1) * 3, nf3 = d->nf * 3;
    const int64_t m = d->m_pos + 3 * d->orient;
    double **arrays[] = {&sc->R, &sc->a, &sc->S, &sc->P, &sc->W1, &sc->W2, &sc->Wd,
                         &sc->V, &sc->A, &sc->Y, &sc->Yb, &sc->ab, &sc->zero, &sc->unit,
                         &sc->column};
    const int64_t sizes[] = {d->nf * 9, nf3, d->ns * 3, nP, nf3, nf3, nf3, nP, nP,
                             rc_max(d->n * d->pd, m * d->pk), d->n * d->pd, d->pk, d->n,
                             d->n, d->n};
    int64_t offset = 0;
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        if (work != NULL)
            *arrays[k] = work + offset;
        offset += sizes[k];
    }
    return offset;
}

static inline rc_scratch rc_carve(const rc_robot *d, double *work)
{
    rc_scratch sc;
    rc_layout(d, work, &sc);
    return sc;
}

static inline void rc_fill(double *x, int64_t count, double value)
{
    for (int64_t k = 0; k < count; k++)
        x[k] = value;
}

static inline void rc_copy(double *to, const double *from, int64_t count)
{
    for (int64_t k = 0; k < count; k++)
        to[k] = from[k];
}

#endif
