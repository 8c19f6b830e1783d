/* A derived robot as the C kernels see it: controller.robots.data.RobotData, field by field,
 * and the kernels, the twins of controller/robots/kernels/ (equal to the bit).
 *
 * The struct holds numbers and pointers to the caller's arrays (C-contiguous, row-major,
 * int64 or float64); nothing of a description but numbers. It is constant: the kernels
 * only read it. Every kernel writes its results into the caller's buffers (every entry of
 * each, row-major) and its intermediate values into the caller's workspace of
 * rc_workspace_size(d) doubles; there is no allocation and no static state, so a robot may
 * be shared by threads that each have their own outputs and workspace.
 *
 * Shapes below: nf frames, ns slots, nb bodies, pk = |a_k|, pd = |a_d|, m = m_pos + 3 orient.
 */
#ifndef RC_ROBOT_H
#define RC_ROBOT_H

#include <stdint.h>

/* Exported from robocosim's library; a build that embeds the kernels (a plant FMU) may
 * define RC_API as empty to keep them hidden there. */
#ifndef RC_API
#define RC_API __attribute__((visibility("default")))
#endif

/* Frame kinds (controller.robots.derive.structure). */
enum { RC_FIXED = 0, RC_REVOLUTE = 1, RC_PRISMATIC = 2 };
/* Kinds of a dynamic base column (controller.robots.data). */
enum { RC_INERTIA = 0, RC_FIRST_MOMENT = 1, RC_MASS = 2 };

typedef struct rc_robot {
    int64_t n;                   /* active joints */
    int64_t m_pos;               /* position rows of the task */
    int64_t orient;              /* 1: three orientation rows follow */
    int64_t tip;                 /* the tip's frame */
    int64_t L;                   /* lengths mu[1..L] */
    int64_t n_physical;          /* physical parameters */
    int64_t nf, ns, nb, pk, pd;  /* array sizes */
    const double *gravity;       /* (3,) */
    const int64_t *frame_parent; /* (nf,) */
    const int64_t *frame_kind;   /* (nf,) */
    const int64_t *frame_joint;  /* (nf,) */
    const double *frame_R;       /* (nf, 3, 3) */
    const double *frame_axis;    /* (nf, 3) */
    const int64_t *frame_slots;  /* (nf + 1,) */
    const int64_t *slot_param;   /* (ns,) */
    const double *slot_dir;      /* (ns, 3) */
    const int64_t *slot_travel;  /* (ns,) */
    const int64_t *joint_frame;  /* (n,) */
    const int64_t *joint_slot;   /* (n,) */
    const int64_t *path_joint;   /* (nf, n) */
    const int64_t *task_rows;    /* (m_pos,) */
    const int64_t *body_frame;   /* (nb,) */
    const int64_t *body_mass;    /* (nb,) */
    const int64_t *body_com;     /* (nb, 3) */
    const int64_t *body_inertia; /* (nb, 6) */
    const double *body_Rin;      /* (nb, 3, 3) */
    const int64_t *length_index; /* (L,) */
    const int64_t *ak_param;     /* (pk,) */
    int64_t named_k;
    const double *Tk_inv;        /* (pk, pk) when named_k */
    const int64_t *ad_kind;      /* (pd,) */
    const int64_t *ad_body;      /* (pd,) */
    const int64_t *ad_e;         /* (pd,) */
    const int64_t *ad_j;         /* (pd,) */
    const int64_t *ad_l;         /* (pd,) */
    int64_t named_d;
    const double *Td_inv;        /* (pd, pd) when named_d */
} rc_robot;

/* sizeof(rc_robot) then the offset of each field in order, into out (capacity entries);
 * returns how many entries the layout has, so that a binding can check its own. */
RC_API int64_t rc_robot_layout(int64_t *out, int64_t capacity);
/* Doubles of workspace any kernel needs for d. */
RC_API int64_t rc_workspace_size(const rc_robot *d);

/* Kinematics (kinematics.py). */
RC_API void rc_poses(const rc_robot *d, const double *q, double *R /* (nf,3,3) */,
                     double *a /* (nf,3) */, double *S /* (ns,3) */,
                     double *P /* (nf,L+1,3) */);
RC_API void rc_angular_velocities(const rc_robot *d, const double *a, const double *v,
                                  double *W /* (nf,3) */);
RC_API void rc_velocities(const rc_robot *d, const double *q, const double *S,
                          const double *W, const double *v, double *V /* (nf,L+1,3) */);
RC_API void rc_fkine(const rc_robot *d, const double *q, const double *a_k,
                     double *x /* (m_pos,) */, double *work);
RC_API void rc_orientation(const rc_robot *d, const double *q, double *R /* (3,3) */,
                           double *work);
RC_API void rc_jacobian(const rc_robot *d, const double *q, const double *a_k,
                        double *J /* (m,n) */, double *work);
RC_API void rc_jacobian_dot(const rc_robot *d, const double *q, const double *qd,
                            const double *a_k, double *Jd /* (m,n) */, double *work);
RC_API void rc_Y_k(const rc_robot *d, const double *q, const double *xi,
                   double *Y /* (m,pk) */, double *work);

/* Dynamics (dynamics.py). */
RC_API void rc_accelerations(const rc_robot *d, const double *q, const double *qd,
                             const double *z, const double *zd, const double *a,
                             const double *S, const double *W1, const double *W2,
                             int gravity, double *Wd /* (nf,3) */,
                             double *A /* (nf,L+1,3) */);
RC_API void rc_regressor(const rc_robot *d, const double *q, const double *qd,
                         const double *z, const double *zd, int gravity,
                         double *Y /* (n,pd) */, double *work);
RC_API void rc_Y_d(const rc_robot *d, const double *q, const double *qd, const double *z,
                   const double *zd, double *Y /* (n,pd) */, double *work);
RC_API void rc_inertia(const rc_robot *d, const double *q, const double *a_d,
                       double *M /* (n,n) */, double *work);
RC_API void rc_coriolis(const rc_robot *d, const double *q, const double *qd,
                        const double *a_d, double *C /* (n,n) */, double *work);
RC_API void rc_gravity(const rc_robot *d, const double *q, const double *a_d,
                       double *g /* (n,) */, double *work);

/* The plant with true parameters (plant.py). */
RC_API void rc_body_parameters(const rc_robot *d, const double *physical /* (n_physical,) */,
                               double *body /* (nb,10) */);
RC_API void rc_mu_values(const rc_robot *d, const double *physical, double *mu /* (L+1,) */);
RC_API void rc_rnea(const rc_robot *d, const double *mu, const double *body, const double *q,
                    const double *v, const double *qdd, int gravity, double *tau /* (n,) */,
                    double *work);
RC_API void rc_mass_matrix(const rc_robot *d, const double *mu, const double *body,
                           const double *q, double *M /* (n,n) */, double *work);
RC_API void rc_bias(const rc_robot *d, const double *mu, const double *body, const double *q,
                    const double *qd, double *h /* (n,) */, double *work);
RC_API void rc_quaternion(const double *R /* (3,3) */, double *quat /* (w,x,y,z) */);
RC_API void rc_sensor(const rc_robot *d, const double *mu, const double *q, const double *qd,
                      double *x /* (m_pos + 4 orient,) */, double *xd /* (m,) */,
                      double *work);

#endif
