/* A stand-in for a Co-Simulation FMU's get, set and doStep (FMI 2.0 and 3.0 signatures),
 * for the tests of the compiled block: it holds a fixed plant output, records every call
 * (the times doStep was given, the inputs set) and fails the call the test asks for. */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define RECORDED 64
#define EXPORT __attribute__((visibility("default")))

typedef struct fake {
    int64_t fail_call;      /* 0 none, 1 get, 2 set, 3 doStep, 4 doStep asks to terminate */
    int64_t fail_at;        /* the how-manieth call of that kind fails (0-based) */
    int64_t status;         /* the status it returns */
    int64_t calls[3];       /* get, set, doStep calls so far */
    double y[16];           /* what get returns */
    int64_t n_y;
    double t[RECORDED];     /* the times doStep was given */
    double h[RECORDED];
    double u[RECORDED];     /* the first input set, call by call */
    int64_t bad_sizes;      /* calls whose value-reference count did not match */
} fake;

static int fails(fake *f, int64_t kind)
{
    return f->fail_call == kind && f->calls[kind - 1] == f->fail_at;
}

static int get(fake *f, size_t nvr, double *value)
{
    int status = fails(f, 1) ? (int)f->status : 0;
    f->calls[0]++;
    f->bad_sizes += nvr != (size_t)f->n_y;
    for (size_t i = 0; i < nvr && i < 16; i++)
        value[i] = f->y[i];
    return status;
}

static int set(fake *f, size_t nvr, const double *value)
{
    int status = fails(f, 2) ? (int)f->status : 0;
    if (f->calls[1] < RECORDED && nvr > 0)
        f->u[f->calls[1]] = value[0];
    f->calls[1]++;
    return status;
}

static int step(fake *f, double t, double h)
{
    int status = fails(f, 3) ? (int)f->status : 0;
    if (f->calls[2] < RECORDED) {
        f->t[f->calls[2]] = t;
        f->h[f->calls[2]] = h;
    }
    f->calls[2]++;
    return status;
}

EXPORT int fake2_get(void *c, const unsigned int *vr, size_t nvr, double *value)
{
    (void)vr;
    return get(c, nvr, value);
}

EXPORT int fake2_set(void *c, const unsigned int *vr, size_t nvr, const double *value)
{
    (void)vr;
    return set(c, nvr, value);
}

EXPORT int fake2_do_step(void *c, double t, double h, int no_prior_state)
{
    (void)no_prior_state;
    return step(c, t, h);
}

EXPORT int fake3_get(void *c, const uint32_t *vr, size_t nvr, double *values,
                     size_t n_values)
{
    (void)vr;
    ((fake *)c)->bad_sizes += n_values != nvr;
    return get(c, nvr, values);
}

EXPORT int fake3_set(void *c, const uint32_t *vr, size_t nvr, const double *values,
                     size_t n_values)
{
    (void)vr;
    ((fake *)c)->bad_sizes += n_values != nvr;
    return set(c, nvr, values);
}

EXPORT int fake3_do_step(void *c, double t, double h, bool no_prior_state, bool *event,
                         bool *terminate, bool *early, double *last)
{
    fake *f = c;
    (void)no_prior_state;
    const int terminating = f->fail_call == 4 && f->calls[2] == f->fail_at;
    const int status = step(f, t, h);
    *event = false;
    *early = false;
    *terminate = terminating;
    *last = t + h;
    return status;
}
