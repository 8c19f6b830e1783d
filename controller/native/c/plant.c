/* The robot with known parameters: the twin of controller/robots/kernels/plant.py (body
 * parameters, RNEA, M, the bias, the sensor), loop for loop and operation for operation.
 *
 * The mass matrix takes the poses once for its n RNEA evaluations, where the reference
 * takes them anew in each: the same numbers, computed the same way.
 */
#include <math.h>

#include "robot.h"
#include "scratch.h"
#include "vec.h"

#define PJ(d, X, f, j) ((X) + 3 * ((f) * ((d)->L + 1) + (j)))

/* (row, column) of inertia entry e: xx, xy, xz, yy, yz, zz. */
static const int PAIRS[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};

static void transpose(const double *R, double *out)
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            out[3 * r + c] = R[3 * c + r];
}

RC_API void rc_body_parameters(const rc_robot *d, const double *physical, double *body)
{
    for (int64_t b = 0; b < d->nb; b++) {
        double *out = body + 10 * b;
        const double m = physical[d->body_mass[b]];
        double c[3] = {0.0, 0.0, 0.0}, Ic[9] = {0.0}, RinT[9], left[9], rotated[9];
        for (int k = 0; k < 3; k++)
            if (d->body_com[3 * b + k] >= 0)
                c[k] = physical[d->body_com[3 * b + k]];
        for (int e = 0; e < 6; e++) {
            const int64_t index = d->body_inertia[6 * b + e];
            if (index >= 0) {
                Ic[3 * PAIRS[e][0] + PAIRS[e][1]] = physical[index];
                Ic[3 * PAIRS[e][1] + PAIRS[e][0]] = physical[index];
            }
        }
        const double *Rin = d->body_Rin + 9 * b;
        transpose(Rin, RinT);
        rc_matmul(Rin, Ic, left);
        rc_matmul(left, RinT, rotated);
        const double cc = rc_dot(c, c);
        out[0] = m;
        for (int k = 0; k < 3; k++)
            out[1 + k] = m * c[k];
        for (int e = 0; e < 6; e++) {
            const int r = PAIRS[e][0], s = PAIRS[e][1];
            const double shift = m * ((r == s ? cc : 0.0) - c[r] * c[s]);
            out[4 + e] = rotated[3 * r + s] + shift;
        }
    }
}

RC_API void rc_mu_values(const rc_robot *d, const double *physical, double *mu)
{
    mu[0] = 1.0;
    for (int64_t j = 0; j < d->L; j++)
        mu[j + 1] = physical[d->length_index[j]];
}

/* sum_j mu[j] X[f, j]. */
static void combine(const rc_robot *d, const double *X, int64_t f, const double *mu,
                    double *out)
{
    out[0] = out[1] = out[2] = 0.0;
    for (int64_t j = 0; j < d->L + 1; j++) {
        const double *Xj = PJ(d, X, f, j);
        for (int c = 0; c < 3; c++)
            out[c] += mu[j] * Xj[c];
    }
}

static void add(const double *u, const double *v, double *out)
{
    for (int c = 0; c < 3; c++)
        out[c] = u[c] + v[c];
}

/* One body's force and moment about its origin (world frame). */
static void body_wrench(const rc_robot *d, const double *mu, const double *body, int64_t b,
                        const rc_scratch *sc, double *force, double *moment)
{
    const int64_t f = d->body_frame[b];
    const double *Rf = sc->R + 9 * f, *W = sc->W1 + 3 * f, *Wd = sc->Wd + 3 * f;
    const double m = body[10 * b];
    double h[3], I_local[9], RfT[9], left[9], Iw[9], acc[3], t[3], u[3];
    rc_matvec(Rf, body + 10 * b + 1, h);
    for (int e = 0; e < 6; e++) {
        I_local[3 * PAIRS[e][0] + PAIRS[e][1]] = body[10 * b + 4 + e];
        I_local[3 * PAIRS[e][1] + PAIRS[e][0]] = body[10 * b + 4 + e];
    }
    transpose(Rf, RfT);
    rc_matmul(Rf, I_local, left);
    rc_matmul(left, RfT, Iw);
    combine(d, sc->A, f, mu, acc);
    rc_cross(Wd, h, t);
    rc_cross(W, h, u);
    rc_cross(W, u, u);
    for (int c = 0; c < 3; c++)
        force[c] = m * acc[c] + t[c] + u[c];
    rc_matvec(Iw, Wd, t);
    rc_matvec(Iw, W, u);
    rc_cross(W, u, u);
    add(t, u, moment);
    rc_cross(h, acc, t);
    add(moment, t, moment);
}

/* tau at the poses already in sc (the rest of the reference's rnea). */
static void rnea_at(const rc_robot *d, const double *mu, const double *body, const double *q,
                    const double *v, const double *qdd, int gravity, const rc_scratch *sc,
                    double *tau)
{
    const int64_t n = d->n;
    /* each frame's position at these lengths, combined once (the rates of P, sc->V, are
     * not used here): the same numbers as combining it anew at every use */
    double *position = sc->V;
    for (int64_t f = 0; f < d->nf; f++)
        combine(d, sc->P, f, mu, position + 3 * f);
    rc_angular_velocities(d, sc->a, v, sc->W1);
    rc_accelerations(d, q, v, v, qdd, sc->a, sc->S, sc->W1, sc->W1, gravity, sc->Wd, sc->A);
    rc_fill(tau, n, 0.0);
    for (int64_t b = 0; b < d->nb; b++) {
        const int64_t f = d->body_frame[b];
        double force[3], moment[3];
        const double *pf = position + 3 * f;
        body_wrench(d, mu, body, b, sc, force, moment);
        for (int64_t i = 0; i < n; i++) {
            if (d->path_joint[f * n + i] == 0)
                continue;
            const int64_t fi = d->joint_frame[i];
            if (d->frame_kind[fi] == RC_REVOLUTE) {
                double arm[3], t[3];
                const double *pi = position + 3 * fi;
                for (int c = 0; c < 3; c++)
                    arm[c] = pf[c] - pi[c];
                rc_cross(arm, force, t);
                add(moment, t, t);
                tau[i] += rc_dot(sc->a + 3 * fi, t);
            } else {
                const int64_t slot = d->joint_slot[i];
                tau[i] += mu[d->slot_param[slot]] * rc_dot(sc->S + 3 * slot, force);
            }
        }
    }
}

RC_API void rc_rnea(const rc_robot *d, const double *mu, const double *body, const double *q,
                    const double *v, const double *qdd, int gravity, double *tau,
                    double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    rc_poses(d, q, sc.R, sc.a, sc.S, sc.P);
    rnea_at(d, mu, body, q, v, qdd, gravity, &sc, tau);
}

RC_API void rc_mass_matrix(const rc_robot *d, const double *mu, const double *body,
                           const double *q, double *M, double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    const int64_t n = d->n;
    rc_poses(d, q, sc.R, sc.a, sc.S, sc.P);
    rc_fill(sc.zero, n, 0.0);
    for (int64_t k = 0; k < n; k++) {
        rc_fill(sc.unit, n, 0.0);
        sc.unit[k] = 1.0;
        rnea_at(d, mu, body, q, sc.zero, sc.unit, 0, &sc, sc.column);
        for (int64_t i = 0; i < n; i++)
            M[i * n + k] = sc.column[i];
    }
    for (int64_t i = 0; i < n; i++)  /* the lower triangle mirrored: exactly symmetric */
        for (int64_t k = i + 1; k < n; k++)
            M[i * n + k] = M[k * n + i];
}

RC_API void rc_bias(const rc_robot *d, const double *mu, const double *body, const double *q,
                    const double *qd, double *h, double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    rc_poses(d, q, sc.R, sc.a, sc.S, sc.P);
    rc_fill(sc.zero, d->n, 0.0);
    rnea_at(d, mu, body, q, qd, sc.zero, 1, &sc, h);
}

RC_API void rc_quaternion(const double *R, double *out)
{
    const double tr = R[0] + R[4] + R[8];
    if (tr > 0.0) {
        const double s = 2.0 * sqrt(1.0 + tr);
        out[0] = 0.25 * s;
        out[1] = (R[7] - R[5]) / s;
        out[2] = (R[2] - R[6]) / s;
        out[3] = (R[3] - R[1]) / s;
    } else if (R[0] > R[4] && R[0] > R[8]) {
        const double s = 2.0 * sqrt(1.0 + R[0] - R[4] - R[8]);
        out[0] = (R[7] - R[5]) / s;
        out[1] = 0.25 * s;
        out[2] = (R[1] + R[3]) / s;
        out[3] = (R[2] + R[6]) / s;
    } else if (R[4] > R[8]) {
        const double s = 2.0 * sqrt(1.0 + R[4] - R[0] - R[8]);
        out[0] = (R[2] - R[6]) / s;
        out[1] = (R[1] + R[3]) / s;
        out[2] = 0.25 * s;
        out[3] = (R[5] + R[7]) / s;
    } else {
        const double s = 2.0 * sqrt(1.0 + R[8] - R[0] - R[4]);
        out[0] = (R[3] - R[1]) / s;
        out[1] = (R[2] + R[6]) / s;
        out[2] = (R[5] + R[7]) / s;
        out[3] = 0.25 * s;
    }
    if (out[0] < 0.0)
        for (int k = 0; k < 4; k++)
            out[k] = -out[k];
}

RC_API void rc_sensor(const rc_robot *d, const double *mu, const double *q, const double *qd,
                      double *x, double *xd, double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    rc_poses(d, q, sc.R, sc.a, sc.S, sc.P);
    rc_angular_velocities(d, sc.a, qd, sc.W1);
    rc_velocities(d, q, sc.S, sc.W1, qd, sc.V);
    double p[3], v[3];
    combine(d, sc.P, d->tip, mu, p);
    combine(d, sc.V, d->tip, mu, v);
    for (int64_t r = 0; r < d->m_pos; r++) {
        x[r] = p[d->task_rows[r]];
        xd[r] = v[d->task_rows[r]];
    }
    if (d->orient) {
        double quat[4];
        rc_quaternion(sc.R + 9 * d->tip, quat);
        for (int k = 0; k < 4; k++)
            x[d->m_pos + k] = quat[k];
        for (int c = 0; c < 3; c++)
            xd[d->m_pos + c] = sc.W1[3 * d->tip + c];
    }
}
