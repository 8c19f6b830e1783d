/* The pieces the laws are built from, internal to the library: the workspace layout, the
 * joint reference and the functions of linalg.c, projection.c, redundancy.c and
 * reference.c, each the twin of the numba function of the same name in
 * controller/laws/kernels/.
 *
 * m-sized values (m <= RC_MAX_TASK) live on the stack; n-, pk- and pd-sized ones in the
 * caller's workspace, after the robot kernels' own (which every robot kernel call reuses).
 */
#ifndef RC_LAWPARTS_H
#define RC_LAWPARTS_H

#include <stddef.h>
#include <stdint.h>

#include "laws.h"
#include "robot.h"
#include "scratch.h"

/* The laws' workspace. */
typedef struct rc_law_scratch {
    double *robot;                      /* the robot kernels' workspace */
    double *ahat_k, *ahat_k_dot;        /* (pk,) the reference's */
    double *J, *J_dot, *J_a;            /* (m,n) J_hat, J_hat', J(q, ahat_k') */
    double *qr_d, *qr_dd, *s;           /* (n,) */
    double *nu, *nu_dot;                /* (n,) the null-space term */
    double *n1, *n2, *n3, *n4, *n5;     /* (n,) temporaries */
    double *Y_k;                        /* (m,pk) */
    double *Y_d;                        /* (n,pd) */
    double *k1, *k2, *k3, *k4, *k5;     /* (pk,) temporaries */
    double *d1, *d2;                    /* (pd,) temporaries */
    double *J_p, *J_i;                  /* (m,n) the projection's J(q, a) and dJ/da_i */
    double *K_l;                        /* (n,n) Cholesky factor of K_null */
    double *J_k;                        /* (m,n) J K_null^-1 */
} rc_law_scratch;

/* The doubles the layout takes; with work non-NULL, ls's arrays point into it. */
int64_t rc_law_carve(const rc_robot *d, double *work, rc_law_scratch *ls);

/* The joint reference of one step (reference.py, Reference). When singular, only q, qd,
 * dx, dx_dot, ahat_k, J, det and restored hold values; the rest is nan. */
typedef struct rc_reference {
    const double *q, *qd;               /* views into y */
    double dx[RC_MAX_TASK], dx_dot[RC_MAX_TASK];
    const double *ahat_k;               /* the restored estimate (ls->ahat_k) */
    double det;                         /* det J_hat, or sqrt(det(J J^T)) when redundant */
    int64_t restored;                   /* projection bits of the restoration */
    int singular;
} rc_reference;

/* linalg.c (linalg.py); A is row-major, rows x cols. */
double rc_lu_factor(int64_t n, const double *A, double *LU, int64_t *piv);
void rc_lu_solve(int64_t n, const double *LU, const int64_t *piv, const double *b, double *x);
int rc_is_near_singular(int64_t rows, int64_t cols, const double *A, double det);
void rc_mat_vec(int64_t rows, int64_t cols, const double *A, const double *x, double *out);
void rc_mat_t_vec(int64_t rows, int64_t cols, const double *A, const double *x, double *out);
int rc_cholesky(int64_t m, const double *A, double *L);
void rc_cholesky_solve(int64_t m, const double *L, const double *b, double *x);
/* the same for any m, with y (m,) the caller's */
void rc_cholesky_solve_work(int64_t m, const double *L, const double *b, double *x, double *y);
void rc_mat_mat_t(int64_t rows, int64_t inner, int64_t cols, const double *A, const double *B,
                  double *out);
/* numpy's maximum and minimum (numba's: nan first, then a >= b or a <= b). */
double rc_np_maximum(double a, double b);
double rc_np_minimum(double a, double b);

/* projection.c (projection.py) */
double rc_abs_det_and_gradient(const rc_robot *d, const double *q, const double *a,
                               double *grad, const rc_law_scratch *ls);
int64_t rc_restore(const rc_robot *d, const rc_law *p, const double *q, const double *a,
                   double *out, const rc_law_scratch *ls);
int64_t rc_project_rate(const rc_robot *d, const rc_law *p, const double *q, const double *a,
                        const double *rate, double h, double *next, const rc_law_scratch *ls);

/* redundancy.c (redundancy.py) */
typedef struct rc_factored {
    const double *J;                    /* (m,n) */
    double L[RC_MAX_TASK * RC_MAX_TASK];/* Cholesky factor of J J^T + lambda^2 I */
    double w;                           /* sqrt(det(J J^T)) */
    int singular;
} rc_factored;

void rc_factor(int64_t m, int64_t n, const double *J, const rc_law *p, rc_factored *F);
void rc_null_motion(int64_t n, const rc_law *p, const double *q, const double *qd, double *nu,
                    double *nu_dot);
void rc_redundant_velocity(int64_t m, int64_t n, const rc_factored *F, const double *xr_d,
                           const double *nu, double *qr_d, double *g, double *tmp_n);
void rc_redundant_acceleration(int64_t m, int64_t n, const rc_factored *F,
                               const double *J_dot, const double *g, const double *xr_d_dot,
                               const double *nu, const double *nu_dot, double *out,
                               const rc_law_scratch *ls);
/* 1 when every one of the count entries of A is 0 */
int rc_is_zero(int64_t count, const double *A);
/* out = (K_null - J^T (J K_null^-1 J^T)^-1 J) s, nan when a factor is not positive definite
 * (redundancy.py, null_damping); uses ls->K_l, J_k, n4, n5 */
void rc_null_damping(int64_t m, int64_t n, const double *J, const double *K_null,
                     const double *s, double *out, const rc_law_scratch *ls);

/* reference.c (reference.py, common.py) */
void rc_inverse_reference(const rc_robot *d, const rc_law *p, const double *ahat_k_in,
                          const double *y, const double *r, int rate_on_qd, int acceleration,
                          rc_reference *ref, const rc_law_scratch *ls);
void rc_mixed_reference(const rc_robot *d, const rc_law *p, const double *ahat_k_in,
                        const double *y, const double *r, int acceleration, rc_reference *ref,
                        const rc_law_scratch *ls);

#endif
