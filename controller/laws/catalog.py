"""The six laws of the paper as scenarios see them: name, equations, command, gains.

Nothing here compiles. Each law's kernel is in :mod:`controller.laws.kernels` (numba, the
reference) and in ``controller/native/c/laws.c`` (C, what robocosim runs); both take the
parameters made here (the robot's data, then the gains in this order).

    controller1          tau = -K s + Y_d(q, qd, qr_d, qr_dd) ahat_d, (6)-(8), (11)-(13)
    controller2          the same with the mixed reference (a8) and (a10)
    estimated_inertia    tau = Y_d(q, qd, qr_d, qr_dd - lambda_c s) ahat_d, (21), (22)
    transpose_jacobian   tau = -J_hat^T K J_hat s + Y_d ahat_d (Cheah et al. 2006); on a
                         redundant arm also -N K_null N s, N = I - J_hat^+ J_hat
    velocity_controller1 qd_cmd = qr_d of (6), ahat_k by (13)              (Remark 3)
    velocity_controller2 qd_cmd = qr_d of (a8), ahat_k by (a10)            (Remark 3)
"""

from __future__ import annotations

from controller.laws import gains
from controller.laws.spec import LawSpec

_TAIL = ("projection", "null_space")

GAINS_C1 = gains.select("K", "alpha", "beta", "Gamma_d", "Gamma_k", *_TAIL)
GAINS_C2 = gains.select("K", "alpha", "Gamma_d", "Gamma_k", *_TAIL)
GAINS_EI = gains.select("lambda_c", "alpha", "beta", "Gamma_d", "Gamma_k", *_TAIL)
GAINS_TJ = (gains.restate(gains.GAINS["K"], unit="N.s/m", kind=gains.Matrix("m"),
                          meaning="task-space feedback gain of tau = -J_hat^T K J_hat s"),
            *gains.select("alpha", "beta", "Gamma_d"),
            gains.restate(gains.GAINS["Gamma_k"], meaning="kinematic adaptation gain of "
                          "ahat_k' = Gamma_k Y_k^T(q, qd) [(beta/alpha) dx' + dx]"),
            *gains.select("K_null", *_TAIL))
GAINS_V1 = gains.select("alpha", "beta", "Gamma_k", *_TAIL)
GAINS_V2 = gains.select("alpha", "Gamma_k", *_TAIL)

Controller1 = gains.parameters_type("Controller1", GAINS_C1, __name__,
                                    "Parameters of Adaptive Controller I.")
Controller2 = gains.parameters_type("Controller2", GAINS_C2, __name__,
                                    "Parameters of Adaptive Controller II.")
EstimatedInertia = gains.parameters_type(
    "EstimatedInertia", GAINS_EI, __name__,
    "Parameters of the estimated-inertia variant (lambda_c in 1/s replaces K).")
TransposeJacobian = gains.parameters_type("TransposeJacobian", GAINS_TJ, __name__,
                                          "Parameters of the transpose-Jacobian baseline.")
VelocityController1 = gains.parameters_type(
    "VelocityController1", GAINS_V1, __name__, "Parameters of the kinematic scheme (6) + (13).")
VelocityController2 = gains.parameters_type(
    "VelocityController2", GAINS_V2, __name__, "Parameters of the kinematic scheme (a8) + (a10).")

SPECS = (
    LawSpec("controller1", "Adaptive Controller I", "(6), (7), (8), (11), (12), (13)",
            "torque", Controller1, GAINS_C1),
    LawSpec("controller2", "Adaptive Controller II", "(a8), (8), (11), (12), (a10)",
            "torque", Controller2, GAINS_C2),
    LawSpec("estimated_inertia", "Controller I with estimated-inertia feedback",
            "(6), (7), (8), (13), (21), (22)", "torque", EstimatedInertia, GAINS_EI),
    LawSpec("transpose_jacobian", "Adaptive transpose-Jacobian baseline (Cheah et al. 2006)",
            "(6), (7), (8), (12); tau = -J_hat^T K J_hat s + Y_d ahat_d", "torque",
            TransposeJacobian, GAINS_TJ),
    LawSpec("velocity_controller1", "Kinematic scheme (6) + (13) on a joint-velocity servo",
            "(6), (13); Remark 3", "velocity", VelocityController1, GAINS_V1,
            adapts_dynamics=False),
    LawSpec("velocity_controller2", "Kinematic scheme (a8) + (a10) on a joint-velocity servo",
            "(a8), (a10); Remark 3", "velocity", VelocityController2, GAINS_V2,
            adapts_dynamics=False),
)
