/* The Slotine-Li regressor of a derived robot, and M, C, g from it: the twin of
 * controller/robots/kernels/dynamics.py (the bilinear Newton-Euler recursion is in its
 * docstring), loop for loop and operation for operation.
 *
 * M, C and g take the poses once for their n regressor evaluations, where the reference
 * takes them anew in each: the same numbers, computed the same way.
 */
#include "robot.h"
#include "scratch.h"
#include "vec.h"

#define PJ(d, X, f, j) ((X) + 3 * ((f) * ((d)->L + 1) + (j)))

RC_API void rc_accelerations(const rc_robot *d, const double *q, const double *qd,
                             const double *z, const double *zd, const double *a,
                             const double *S, const double *W1, const double *W2,
                             int gravity, double *Wd, double *A)
{
    const int64_t row = 3 * (d->L + 1);
    rc_fill(Wd, d->nf * 3, 0.0);
    rc_fill(A, d->nf * row, 0.0);
    if (gravity)
        for (int c = 0; c < 3; c++)
            A[c] = -d->gravity[c];
    for (int64_t f = 1; f < d->nf; f++) {
        const int64_t p = d->frame_parent[f];
        rc_copy(Wd + 3 * f, Wd + 3 * p, 3);
        rc_copy(A + f * row, A + p * row, row);
        for (int64_t s = d->frame_slots[f]; s < d->frame_slots[f + 1]; s++) {
            const int64_t travel = d->slot_travel[s];
            const double scale = travel >= 0 ? q[travel] : 1.0;
            const double *Ss = S + 3 * s;
            double w[3], t1[3], t2[3];
            for (int c = 0; c < 3; c++)
                w[c] = Ss[c] * scale;
            rc_cross(Wd + 3 * p, w, t1);
            rc_bilinear_cross2(W1 + 3 * p, W2 + 3 * p, w, t2);
            double *Aj = PJ(d, A, f, d->slot_param[s]);
            for (int c = 0; c < 3; c++)
                Aj[c] += t1[c] + t2[c];
            if (travel >= 0) {
                double u1[3], u2[3];
                rc_cross(W1 + 3 * p, Ss, u1);
                rc_cross(W2 + 3 * p, Ss, u2);
                for (int c = 0; c < 3; c++)
                    Aj[c] += u1[c] * z[travel] + u2[c] * qd[travel] + Ss[c] * zd[travel];
            }
        }
        if (d->frame_kind[f] == RC_REVOLUTE) {
            const int64_t i = d->frame_joint[f];
            double v1[3], v2[3];
            rc_cross(W1 + 3 * p, a + 3 * f, v1);
            rc_cross(W2 + 3 * p, a + 3 * f, v2);
            for (int c = 0; c < 3; c++)
                Wd[3 * f + c] += a[3 * f + c] * zd[i] + 0.5 * (v1[c] * z[i] + v2[c] * qd[i]);
        }
    }
}

/* R (E_e wd' + (w1' x E_e w2' + w2' x E_e w1') / 2), ' = the body frame. */
static void inertia_moment(const double *R, const double *w1, const double *w2,
                           const double *wd, int64_t e, double *out)
{
    double b1[3], b2[3], bd[3], t[3], e1[3], e2[3], c1[3], c2[3], local[3];
    rc_rmatvec(R, w1, b1);
    rc_rmatvec(R, w2, b2);
    rc_rmatvec(R, wd, bd);
    rc_symmetric_product(e, bd, t);
    rc_symmetric_product(e, b2, e2);
    rc_cross(b1, e2, c1);
    rc_symmetric_product(e, b1, e1);
    rc_cross(b2, e1, c2);
    for (int c = 0; c < 3; c++)
        local[c] = t[c] + 0.5 * (c1[c] + c2[c]);
    rc_matvec(R, local, out);
}

static void difference(const double *u, const double *v, double *out)
{
    for (int c = 0; c < 3; c++)
        out[c] = u[c] - v[c];
}

/* The entry of a revolute joint at frame fi in a column of kind FIRST_MOMENT or MASS. */
static double revolute_entry(const rc_robot *d, int64_t kind, int64_t f, int64_t fi,
                             int64_t j, int64_t l, const double *u, const double *force,
                             const rc_scratch *sc)
{
    double t[3], arm[3];
    if (kind == RC_FIRST_MOMENT) {
        double t1[3], t2[3];
        rc_cross(u, PJ(d, sc->A, f, j), t1);
        difference(PJ(d, sc->P, f, j), PJ(d, sc->P, fi, j), arm);
        rc_cross(arm, force, t2);
        for (int c = 0; c < 3; c++)
            t[c] = t1[c] + t2[c];
    } else {
        difference(PJ(d, sc->P, f, j), PJ(d, sc->P, fi, j), arm);
        rc_cross(arm, PJ(d, sc->A, f, l), t);
        if (j != l) {
            double t2[3];
            difference(PJ(d, sc->P, f, l), PJ(d, sc->P, fi, l), arm);
            rc_cross(arm, PJ(d, sc->A, f, j), t2);
            for (int c = 0; c < 3; c++)
                t[c] = t[c] + t2[c];
        }
    }
    return rc_dot(sc->a + 3 * fi, t);
}

/* The entry of prismatic joint i in a column of kind FIRST_MOMENT or MASS. */
static double prismatic_entry(const rc_robot *d, int64_t kind, int64_t f, int64_t i,
                              int64_t j, int64_t l, const double *force,
                              const rc_scratch *sc)
{
    const int64_t slot = d->joint_slot[i], sigma = d->slot_param[slot];
    const double *Ss = sc->S + 3 * slot;
    if (kind == RC_FIRST_MOMENT)
        return j == sigma ? rc_dot(Ss, force) : 0.0;
    double acc = 0.0;
    if (j == sigma)
        acc += rc_dot(Ss, PJ(d, sc->A, f, l));
    if (l == sigma && j != sigma)
        acc += rc_dot(Ss, PJ(d, sc->A, f, j));
    return acc;
}

/* Row entries (n,) of base column col into out. */
static void column(const rc_robot *d, int64_t col, const rc_scratch *sc, double *out)
{
    const int64_t b = d->ad_body[col], f = d->body_frame[b];
    const int64_t kind = d->ad_kind[col], e = d->ad_e[col], j = d->ad_j[col], l = d->ad_l[col];
    double moment[3] = {0.0, 0.0, 0.0}, u[3] = {0.0, 0.0, 0.0}, force[3] = {0.0, 0.0, 0.0};
    if (kind == RC_INERTIA) {
        inertia_moment(sc->R + 9 * f, sc->W1 + 3 * f, sc->W2 + 3 * f, sc->Wd + 3 * f, e,
                       moment);
    } else if (kind == RC_FIRST_MOMENT) {
        double t1[3], t2[3];
        for (int c = 0; c < 3; c++)
            u[c] = sc->R[9 * f + 3 * c + e];
        rc_cross(sc->Wd + 3 * f, u, t1);
        rc_bilinear_cross2(sc->W1 + 3 * f, sc->W2 + 3 * f, u, t2);
        for (int c = 0; c < 3; c++)
            force[c] = t1[c] + t2[c];
    }
    for (int64_t i = 0; i < d->n; i++) {
        out[i] = 0.0;
        if (d->path_joint[f * d->n + i] == 0)
            continue;
        const int64_t fi = d->joint_frame[i];
        if (d->frame_kind[fi] == RC_REVOLUTE) {
            if (kind == RC_INERTIA)
                out[i] = rc_dot(sc->a + 3 * fi, moment);
            else
                out[i] = revolute_entry(d, kind, f, fi, j, l, u, force, sc);
        } else if (kind != RC_INERTIA) {
            out[i] = prismatic_entry(d, kind, f, i, j, l, force, sc);
        }
    }
}

/* The regressor into Y at the poses already in sc (the rest of the reference's
 * regressor: velocities, accelerations, columns, T^-1). Y must not be sc->Y. */
static void regressor_at(const rc_robot *d, const double *q, const double *qd,
                         const double *z, const double *zd, int gravity,
                         const rc_scratch *sc, double *Y)
{
    const int64_t n = d->n, pd = d->pd;
    rc_angular_velocities(d, sc->a, qd, sc->W1);
    rc_angular_velocities(d, sc->a, z, sc->W2);
    rc_accelerations(d, q, qd, z, zd, sc->a, sc->S, sc->W1, sc->W2, gravity, sc->Wd, sc->A);
    double *raw = d->named_d == 0 ? Y : sc->Y;
    for (int64_t col = 0; col < pd; col++) {
        column(d, col, sc, sc->column);
        for (int64_t i = 0; i < n; i++)
            raw[i * pd + col] = sc->column[i];
    }
    if (d->named_d == 0)
        return;
    for (int64_t i = 0; i < n; i++)
        for (int64_t c = 0; c < pd; c++) {
            double acc = 0.0;
            for (int64_t b = 0; b < pd; b++)
                acc += raw[i * pd + b] * d->Td_inv[b * pd + c];
            Y[i * pd + c] = acc;
        }
}

RC_API void rc_regressor(const rc_robot *d, const double *q, const double *qd,
                         const double *z, const double *zd, int gravity, double *Y,
                         double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    rc_poses(d, q, sc.R, sc.a, sc.S, sc.P);
    regressor_at(d, q, qd, z, zd, gravity, &sc, Y);
}

RC_API void rc_Y_d(const rc_robot *d, const double *q, const double *qd, const double *z,
                   const double *zd, double *Y, double *work)
{
    rc_regressor(d, q, qd, z, zd, 1, Y, work);
}

/* out = Y a_d for Y (n, pd). */
static void times(const rc_robot *d, const double *Y, const double *a_d, double *out)
{
    for (int64_t i = 0; i < d->n; i++) {
        double acc = 0.0;
        for (int64_t b = 0; b < d->pd; b++)
            acc += Y[i * d->pd + b] * a_d[b];
        out[i] = acc;
    }
}

/* Column k of M (which_unit 0: zd = e_k) or of C (which_unit 1: z = e_k) into X (n, n). */
static void unit_columns(const rc_robot *d, const double *q, const double *qd,
                         const double *a_d, int which_unit, double *X, double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    const int64_t n = d->n;
    rc_poses(d, q, sc.R, sc.a, sc.S, sc.P);
    rc_fill(sc.zero, n, 0.0);
    rc_fill(sc.unit, n, 0.0);
    for (int64_t k = 0; k < n; k++) {
        rc_fill(sc.unit, n, 0.0);
        sc.unit[k] = 1.0;
        if (which_unit == 0)
            regressor_at(d, q, sc.zero, sc.zero, sc.unit, 0, &sc, sc.Yb);
        else
            regressor_at(d, q, qd, sc.unit, sc.zero, 0, &sc, sc.Yb);
        times(d, sc.Yb, a_d, sc.column);
        for (int64_t i = 0; i < n; i++)
            X[i * n + k] = sc.column[i];
    }
}

/* M's upper triangle is its lower one, mirrored: M is exactly symmetric. */
static void mirror_lower(int64_t n, double *M)
{
    for (int64_t i = 0; i < n; i++)
        for (int64_t k = i + 1; k < n; k++)
            M[i * n + k] = M[k * n + i];
}

RC_API void rc_inertia(const rc_robot *d, const double *q, const double *a_d, double *M,
                       double *work)
{
    unit_columns(d, q, NULL, a_d, 0, M, work);
    mirror_lower(d->n, M);
}

RC_API void rc_coriolis(const rc_robot *d, const double *q, const double *qd,
                        const double *a_d, double *C, double *work)
{
    unit_columns(d, q, qd, a_d, 1, C, work);
}

RC_API void rc_gravity(const rc_robot *d, const double *q, const double *a_d, double *g,
                       double *work)
{
    const rc_scratch sc = rc_carve(d, work);
    rc_poses(d, q, sc.R, sc.a, sc.S, sc.P);
    rc_fill(sc.zero, d->n, 0.0);
    regressor_at(d, q, sc.zero, sc.zero, sc.zero, 1, &sc, sc.Yb);
    times(d, sc.Yb, a_d, g);
}
