/* Kinematics of a derived robot: the twin of controller/robots/kernels/kinematics.py (the
 * equations are in its docstring), loop for loop and operation for operation.
 *
 * Indexing: R[f] = R + 9 f, a[f] = a + 3 f, S[s] = S + 3 s, P[f, j] = P + 3 (f (L+1) + j).
 */
#include <math.h>

#include "robot.h"
#include "scratch.h"
#include "vec.h"

#define PJ(d, X, f, j) ((X) + 3 * ((f) * ((d)->L + 1) + (j)))

RC_API void rc_poses(const rc_robot *d, const double *q, double *R, double *a, double *S,
                     double *P)
{
    const int64_t nf = d->nf, row = 3 * (d->L + 1);
    rc_fill(a, nf * 3, 0.0);
    rc_fill(S, d->ns * 3, 0.0);
    rc_fill(P, nf * row, 0.0);
    for (int k = 0; k < 9; k++)
        R[k] = (k % 4 == 0) ? 1.0 : 0.0;
    for (int64_t f = 1; f < nf; f++) {
        const int64_t p = d->frame_parent[f];
        double Rpf[9];
        rc_matmul(R + 9 * p, d->frame_R + 9 * f, Rpf);
        rc_copy(P + f * row, P + p * row, row);
        for (int64_t s = d->frame_slots[f]; s < d->frame_slots[f + 1]; s++) {
            rc_matvec(R + 9 * p, d->slot_dir + 3 * s, S + 3 * s);
            const int64_t travel = d->slot_travel[s];
            const double scale = travel >= 0 ? q[travel] : 1.0;
            double *Pj = PJ(d, P, f, d->slot_param[s]);
            for (int c = 0; c < 3; c++)
                Pj[c] += S[3 * s + c] * scale;
        }
        const int64_t kind = d->frame_kind[f];
        if (kind == RC_REVOLUTE) {
            const int64_t i = d->frame_joint[f];
            double rot[9];
            rc_matvec(Rpf, d->frame_axis + 3 * f, a + 3 * f);
            rc_axis_rotation(d->frame_axis + 3 * f, cos(q[i]), sin(q[i]), rot);
            rc_matmul(Rpf, rot, R + 9 * f);
        } else {
            if (kind == RC_PRISMATIC)
                rc_copy(a + 3 * f, S + 3 * d->joint_slot[d->frame_joint[f]], 3);
            rc_copy(R + 9 * f, Rpf, 9);
        }
    }
}

RC_API void rc_angular_velocities(const rc_robot *d, const double *a, const double *v,
                                  double *W)
{
    rc_fill(W, d->nf * 3, 0.0);
    for (int64_t f = 1; f < d->nf; f++) {
        rc_copy(W + 3 * f, W + 3 * d->frame_parent[f], 3);
        if (d->frame_kind[f] == RC_REVOLUTE) {
            const double vi = v[d->frame_joint[f]];
            for (int c = 0; c < 3; c++)
                W[3 * f + c] += a[3 * f + c] * vi;
        }
    }
}

RC_API void rc_velocities(const rc_robot *d, const double *q, const double *S,
                          const double *W, const double *v, double *V)
{
    const int64_t row = 3 * (d->L + 1);
    rc_fill(V, d->nf * row, 0.0);
    for (int64_t f = 1; f < d->nf; f++) {
        const int64_t p = d->frame_parent[f];
        rc_copy(V + f * row, V + p * row, row);
        for (int64_t s = d->frame_slots[f]; s < d->frame_slots[f + 1]; s++) {
            const int64_t travel = d->slot_travel[s];
            const double scale = travel >= 0 ? q[travel] : 1.0;
            const double rate = travel >= 0 ? v[travel] : 0.0;
            double w[3];
            rc_cross(W + 3 * p, S + 3 * s, w);
            double *Vj = PJ(d, V, f, d->slot_param[s]);
            for (int c = 0; c < 3; c++)
                Vj[c] += w[c] * scale + S[3 * s + c] * rate;
        }
    }
}

/* The estimates in the derived basis: T^-1 a_k for a named basis, else a_k. */
static const double *base_k(const rc_robot *d, const double *a_k, double *out)
{
    if (d->named_k == 0)
        return a_k;
    const int64_t pk = d->pk;
    for (int64_t b = 0; b < pk; b++) {
        double acc = 0.0;
        for (int64_t c = 0; c < pk; c++)
            acc += d->Tk_inv[b * pk + c] * a_k[c];
        out[b] = acc;
    }
    return out;
}

/* sum_b a[b] P[f, ak_param[b]]: frame f's origin for estimates a (derived basis). */
static void point(const rc_robot *d, const double *P, int64_t f, const double *a, double *out)
{
    out[0] = out[1] = out[2] = 0.0;
    for (int64_t b = 0; b < d->pk; b++) {
        const double *Pj = PJ(d, P, f, d->ak_param[b]);
        for (int c = 0; c < 3; c++)
            out[c] += a[b] * Pj[c];
    }
}

static void poses_into(const rc_robot *d, const double *q, const rc_scratch *sc)
{
    rc_poses(d, q, sc->R, sc->a, sc->S, sc->P);
}

RC_API void rc_fkine(const rc_robot *d, const double *q, const double *a_k, double *x,
                     double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    poses_into(d, q, &sc);
    double p[3];
    point(d, sc.P, d->tip, base_k(d, a_k, sc.ab), p);
    for (int64_t r = 0; r < d->m_pos; r++)
        x[r] = p[d->task_rows[r]];
}

RC_API void rc_orientation(const rc_robot *d, const double *q, double *R, double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    poses_into(d, q, &sc);
    rc_copy(R, sc.R + 9 * d->tip, 9);
}

/* sum of a[b] over the base columns of prismatic joint i's scale. */
static double travel_sum(const rc_robot *d, const double *a, int64_t i)
{
    const int64_t sigma = d->slot_param[d->joint_slot[i]];
    double acc = 0.0;
    for (int64_t b = 0; b < d->pk; b++)
        if (d->ak_param[b] == sigma)
            acc += a[b];
    return acc;
}

static void scaled(const double *v, double k, double *out)
{
    for (int c = 0; c < 3; c++)
        out[c] = v[c] * k;
}

static void difference(const double *u, const double *v, double *out)
{
    for (int c = 0; c < 3; c++)
        out[c] = u[c] - v[c];
}

RC_API void rc_jacobian(const rc_robot *d, const double *q, const double *a_k, double *J,
                        double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    const int64_t n = d->n;
    poses_into(d, q, &sc);
    const double *ab = base_k(d, a_k, sc.ab);
    double pt[3];
    point(d, sc.P, d->tip, ab, pt);
    rc_fill(J, (d->m_pos + 3 * d->orient) * n, 0.0);
    for (int64_t i = 0; i < n; i++) {
        if (d->path_joint[d->tip * n + i] == 0)
            continue;
        const int64_t f = d->joint_frame[i];
        double col[3];
        if (d->frame_kind[f] == RC_REVOLUTE) {
            double pf[3], arm[3];
            point(d, sc.P, f, ab, pf);
            difference(pt, pf, arm);
            rc_cross(sc.a + 3 * f, arm, col);
            for (int64_t c = 0; c < 3 * d->orient; c++)
                J[(d->m_pos + c) * n + i] = sc.a[3 * f + c];
        } else {
            scaled(sc.S + 3 * d->joint_slot[i], travel_sum(d, ab, i), col);
        }
        for (int64_t r = 0; r < d->m_pos; r++)
            J[r * n + i] = col[d->task_rows[r]];
    }
}

RC_API void rc_jacobian_dot(const rc_robot *d, const double *q, const double *qd,
                            const double *a_k, double *Jd, double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    const int64_t n = d->n;
    poses_into(d, q, &sc);
    rc_angular_velocities(d, sc.a, qd, sc.W1);
    rc_velocities(d, q, sc.S, sc.W1, qd, sc.V);
    const double *ab = base_k(d, a_k, sc.ab);
    double pt[3], vt[3];
    point(d, sc.P, d->tip, ab, pt);
    point(d, sc.V, d->tip, ab, vt);
    rc_fill(Jd, (d->m_pos + 3 * d->orient) * n, 0.0);
    for (int64_t i = 0; i < n; i++) {
        if (d->path_joint[d->tip * n + i] == 0)
            continue;
        const int64_t f = d->joint_frame[i];
        const double *Wp = sc.W1 + 3 * d->frame_parent[f];
        double col[3];
        if (d->frame_kind[f] == RC_REVOLUTE) {
            double ad[3], pf[3], vf[3], dp[3], dv[3], t1[3], t2[3];
            rc_cross(Wp, sc.a + 3 * f, ad);
            point(d, sc.P, f, ab, pf);
            difference(pt, pf, dp);
            rc_cross(ad, dp, t1);
            point(d, sc.V, f, ab, vf);
            difference(vt, vf, dv);
            rc_cross(sc.a + 3 * f, dv, t2);
            for (int c = 0; c < 3; c++)
                col[c] = t1[c] + t2[c];
            for (int64_t c = 0; c < 3 * d->orient; c++)
                Jd[(d->m_pos + c) * n + i] = ad[c];
        } else {
            double w[3];
            rc_cross(Wp, sc.S + 3 * d->joint_slot[i], w);
            scaled(w, travel_sum(d, ab, i), col);
        }
        for (int64_t r = 0; r < d->m_pos; r++)
            Jd[r * n + i] = col[d->task_rows[r]];
    }
}

RC_API void rc_Y_k(const rc_robot *d, const double *q, const double *xi, double *Y,
                   double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    const int64_t pk = d->pk, m = d->m_pos + 3 * d->orient;
    poses_into(d, q, &sc);
    rc_angular_velocities(d, sc.a, xi, sc.W1);
    rc_velocities(d, q, sc.S, sc.W1, xi, sc.V);
    double *raw = d->named_k == 0 ? Y : sc.Y;
    rc_fill(raw, m * pk, 0.0);
    for (int64_t b = 0; b < pk; b++)
        for (int64_t r = 0; r < d->m_pos; r++)
            raw[r * pk + b] = PJ(d, sc.V, d->tip, d->ak_param[b])[d->task_rows[r]];
    if (d->named_k == 0)
        return;
    rc_fill(Y, m * pk, 0.0);
    for (int64_t r = 0; r < d->m_pos; r++)
        for (int64_t c = 0; c < pk; c++) {
            double acc = 0.0;
            for (int64_t b = 0; b < pk; b++)
                acc += raw[r * pk + b] * d->Tk_inv[b * pk + c];
            Y[r * pk + c] = acc;
        }
}
