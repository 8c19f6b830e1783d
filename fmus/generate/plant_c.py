"""The plant FMU's equations (model.c) for a derived robot, on its C library.

    M(q) qdd = tau - C(q, qd) qd - g(q) - diag(damping) qd

solved by a Cholesky factorisation of M (symmetric positive definite); in velocity-servo
mode tau = M(q) [servo_kv (qd_cmd - qd) + servo_ki integral(qd_cmd - qd)] + C(q, qd) qd +
g(q). The outputs are x = f(q) and xd = J(q) qd with the true a_k. ``fmus/twin.py`` does the
same arithmetic in the same order.
"""

from __future__ import annotations

from controller.robots.derive.model import DerivedModel
from fmus.generate.plant import inertia_slots

_FIXED = r"""
/* The joint state from the fields. */
static void jointState(const ModelData *m, double q[], double qd[]) {
%(joint_state)s
}

/* x = M^-1 b for M symmetric positive definite: M = L L^T (Cholesky), then two triangular
 * solves. n is small; a non-positive pivot gives nan, which doStep reports as divergence. */
static void solveSpd(const double M[], const double b[], double x[]) {
    double L[ROBOT_N * ROBOT_N], y[ROBOT_N];
    for (int i = 0; i < ROBOT_N; i++) {
        for (int j = 0; j <= i; j++) {
            double s = M[i * ROBOT_N + j];
            for (int k = 0; k < j; k++) s -= L[i * ROBOT_N + k] * L[j * ROBOT_N + k];
            L[i * ROBOT_N + j] = i == j ? sqrt(s) : s / L[j * ROBOT_N + j];
        }
    }
    for (int i = 0; i < ROBOT_N; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++) s -= L[i * ROBOT_N + k] * y[k];
        y[i] = s / L[i * ROBOT_N + i];
    }
    for (int i = ROBOT_N - 1; i >= 0; i--) {
        double s = y[i];
        for (int k = i + 1; k < ROBOT_N; k++) s -= L[k * ROBOT_N + i] * x[k];
        x[i] = s / L[i * ROBOT_N + i];
    }
}

/* Positive definite 3 x 3 symmetric tensor, by its leading principal minors. */
static bool positiveDefinite(double xx, double xy, double xz, double yy, double yz, double zz) {
    const double minor2 = xx * yy - xy * xy;
    const double det = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) +
                       xz * (xy * yz - yy * xz);
    return xx > 0.0 && minor2 > 0.0 && det > 0.0;
}

bool checkParameters(const ModelData *m, char *message, size_t size) {
%(checks)s
    (void)m;
    (void)message;
    (void)size;
    return true;
}

void initialize(ModelData *m) {
    const double physical[ROBOT_NP] = {%(physical)s};
    robot_parameters(physical, m->a_d, m->a_k);
%(start)s
}

void calculateDerivatives(ModelData *m, double time) {
    (void)time;
    double q[ROBOT_N], qd[ROBOT_N], M[ROBOT_N * ROBOT_N], C[ROBOT_N * ROBOT_N], g[ROBOT_N];
    double bias[ROBOT_N], tau[ROBOT_N], rhs[ROBOT_N], qdd[ROBOT_N];
    const double cmd[ROBOT_N] = {%(commands)s};
    const double integral[ROBOT_N] = {%(integrals)s};
    const double damping[ROBOT_N] = {%(damping)s};
    double *const derIntegral[ROBOT_N] = {%(der_integrals)s};
    double *const derQd[ROBOT_N] = {%(der_qd)s};
    const double torque[ROBOT_N] = {%(torques)s};
    jointState(m, q, qd);
    robot_inertia(q, m->a_d, M);
    robot_coriolis(q, qd, m->a_d, C);
    robot_gravity(q, m->a_d, g);
    for (int i = 0; i < ROBOT_N; i++) {   /* C(q, qd) qd + g(q) */
        double s = 0.0;
        for (int j = 0; j < ROBOT_N; j++) s += C[i * ROBOT_N + j] * qd[j];
        bias[i] = s + g[i];
    }
    for (int i = 0; i < ROBOT_N; i++) {
        if (m->input_mode == 1) {
            double s = 0.0;
            for (int j = 0; j < ROBOT_N; j++)
                s += M[i * ROBOT_N + j] * (m->servo_kv * (cmd[j] - qd[j]) +
                                          m->servo_ki * integral[j]);
            tau[i] = s + bias[i];
            *derIntegral[i] = cmd[i] - qd[i];
        } else {
            tau[i] = torque[i];
            *derIntegral[i] = 0.0;
        }
        rhs[i] = tau[i] - bias[i] - damping[i] * qd[i];
    }
    solveSpd(M, rhs, qdd);
    for (int i = 0; i < ROBOT_N; i++) *derQd[i] = qdd[i];
}

/* The tip from the true kinematics: x = f(q), xd = J(q) qd. */
void calculateOutputs(ModelData *m, double time) {
    (void)time;
    double q[ROBOT_N], qd[ROBOT_N], x[ROBOT_N], J[ROBOT_N * ROBOT_N], xd[ROBOT_N];
    jointState(m, q, qd);
    robot_fkine(q, m->a_k, x);
    robot_jacobian(q, m->a_k, J);
    for (int i = 0; i < ROBOT_N; i++) {
        double s = 0.0;
        for (int j = 0; j < ROBOT_N; j++) s += J[i * ROBOT_N + j] * qd[j];
        xd[i] = s;
    }
%(outputs)s
}
"""


def model_c(model: DerivedModel, ident: str, digest: str) -> str:
    n = model.n
    idx = range(1, n + 1)
    checks = []
    for link, entries in inertia_slots(model):
        checks.append(
            f"    if (!positiveDefinite({', '.join(entries)})) {{\n"
            f"        snprintf(message, size, \"link {link}: the inertia tensor (ixx ixy ixz "
            f"iyy iyz izz = %g %g %g %g %g %g) is not positive definite; expected one\", "
            f"{', '.join(entries)});\n        return false;\n    }}")
    fields = {
        "joint_state": "\n".join(f"    q[{i - 1}] = m->q{i};\n    qd[{i - 1}] = m->qd{i};"
                                 for i in idx),
        "checks": "\n".join(checks),
        "physical": ", ".join(f"m->{p.name}" for p in model.chain.parameters),
        "start": "\n".join(f"    m->q{i} = m->q{i}_start;\n    m->qd{i} = m->qd{i}_start;\n"
                           f"    m->servo_integral{i} = 0.0;" for i in idx),
        "commands": ", ".join(f"m->qd{i}_cmd" for i in idx),
        "integrals": ", ".join(f"m->servo_integral{i}" for i in idx),
        "damping": ", ".join(f"m->damping{i}" for i in idx),
        "der_integrals": ", ".join(f"&m->der_servo_integral{i}" for i in idx),
        "der_qd": ", ".join(f"&m->der_qd{i}" for i in idx),
        "torques": ", ".join(f"m->tau{i}" for i in idx),
        "outputs": "\n".join(f"    m->x{i} = x[{i - 1}];\n    m->xd{i} = xd[{i - 1}];"
                             for i in idx),
    }
    head = (f"/* Generated by robocosim from the description of {model.name} (digest {digest});"
            " do not edit. */\n/* The plant of {name}: M(q) qdd + C(q, qd) qd + g(q) = tau - "
            "diag(damping) qd (fmus/generate/plant_c.py). */\n#include <math.h>\n"
            "#include <stdio.h>\n\n#include \"model.h\"\n").replace("{name}", model.name)
    return head + _FIXED % fields
