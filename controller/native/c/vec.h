/* 3-vector and 3x3 helpers of the kernels, each in the order of operations of
 * controller/robots/kernels/vec.py, so that C and the numba reference give the same bits.
 *
 * Matrices are row-major double[9]. Every helper computes into locals before it stores, so
 * an output may alias an input.
 */
#ifndef RC_VEC_H
#define RC_VEC_H

#include <stdint.h>

static inline void rc_cross(const double *a, const double *b, double *out)
{
    const double o0 = a[1] * b[2] - a[2] * b[1];
    const double o1 = a[2] * b[0] - a[0] * b[2];
    const double o2 = a[0] * b[1] - a[1] * b[0];
    out[0] = o0;
    out[1] = o1;
    out[2] = o2;
}

static inline double rc_dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* R v */
static inline void rc_matvec(const double *R, const double *v, double *out)
{
    double o[3];
    for (int i = 0; i < 3; i++)
        o[i] = R[3 * i + 0] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
    for (int i = 0; i < 3; i++)
        out[i] = o[i];
}

/* R^T v */
static inline void rc_rmatvec(const double *R, const double *v, double *out)
{
    double o[3];
    for (int i = 0; i < 3; i++)
        o[i] = R[0 + i] * v[0] + R[3 + i] * v[1] + R[6 + i] * v[2];
    for (int i = 0; i < 3; i++)
        out[i] = o[i];
}

/* A B */
static inline void rc_matmul(const double *A, const double *B, double *out)
{
    double o[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            o[3 * i + j] = A[3 * i + 0] * B[0 + j] + A[3 * i + 1] * B[3 + j]
                           + A[3 * i + 2] * B[6 + j];
    for (int k = 0; k < 9; k++)
        out[k] = o[k];
}

/* Rotation by the angle of cosine c and sine s about the unit axis k (Rodrigues:
 * c I + s [k]x + (1 - c) k k^T). */
static inline void rc_axis_rotation(const double *k, double c, double s, double *R)
{
    const double t = 1.0 - c;
    R[0] = c + t * k[0] * k[0];
    R[1] = t * k[0] * k[1] - s * k[2];
    R[2] = t * k[0] * k[2] + s * k[1];
    R[3] = t * k[1] * k[0] + s * k[2];
    R[4] = c + t * k[1] * k[1];
    R[5] = t * k[1] * k[2] - s * k[0];
    R[6] = t * k[2] * k[0] - s * k[1];
    R[7] = t * k[2] * k[1] + s * k[0];
    R[8] = c + t * k[2] * k[2];
}

/* E_e v for the symmetric unit matrix E_e of inertia entry e (xx, xy, xz, yy, yz, zz). */
static inline void rc_symmetric_product(int64_t e, const double *v, double *out)
{
    double o[3] = {0.0, 0.0, 0.0};
    if (e == 0) {
        o[0] = v[0];
    } else if (e == 1) {
        o[0] = v[1];
        o[1] = v[0];
    } else if (e == 2) {
        o[0] = v[2];
        o[2] = v[0];
    } else if (e == 3) {
        o[1] = v[1];
    } else if (e == 4) {
        o[1] = v[2];
        o[2] = v[1];
    } else {
        o[2] = v[2];
    }
    for (int c = 0; c < 3; c++)
        out[c] = o[c];
}

/* (w1 x (w2 x u) + w2 x (w1 x u)) / 2: the symmetric part of w x (w x u) in (w1, w2). */
static inline void rc_bilinear_cross2(const double *w1, const double *w2, const double *u,
                                      double *out)
{
    double a[3], b[3];
    rc_cross(w2, u, a);
    rc_cross(w1, a, a);
    rc_cross(w1, u, b);
    rc_cross(w2, b, b);
    for (int c = 0; c < 3; c++)
        out[c] = 0.5 * (a[c] + b[c]);
}

#endif
