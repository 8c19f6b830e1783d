"""Controller I's V1 = 1/2 s^T M s + 1/2 Delta a_d^T Gamma_d^-1 Delta a_d does not increase in
continuous time (Theorem 1) on every test arm, derived from its URDF (the plant: the arm's
true parameters; scipy at rtol 1e-10, controller.continuous), the redundant ones with the
pseudo-inverse's reference and its exact derivative."""

from __future__ import annotations

import numpy as np
import pytest

from controller import continuous, laws, robots
from controller.rotations import quaternion
from controller.trajectories import Circle
from cosim.scenario.init import circle

T_EVAL = np.linspace(0.0, 1.0, 1001)


@pytest.mark.parametrize("null_space", ["damping", "posture"])
def test_controller1_v1_never_increases(arm, null_space):
    model, a_d, a_k = arm.model, arm.a_d, arm.a_k
    q_c, center, radius, R_c, path = circle(model, a_k)
    M_c = robots.inertia(model.token, q_c, a_d)
    Gamma_d = 0.5
    if not model.redundant and null_space == "posture":
        pytest.skip("a square task has no null space")
    term = ({"kind": "damping"} if null_space == "damping" else
            {"kind": "posture", "gain": 2.0, "posture": list(path[0] - 0.1)})
    redundant = {"null_space": term} if model.redundant else {}
    params = laws.get("controller1").make_params(model, K=20.0 * M_c, alpha=5.0, beta=0.5,
                                                 Gamma_d=Gamma_d, Gamma_k=0.2, **redundant)
    held = tuple(quaternion(R_c)) if model.orientation else None
    theta0 = np.r_[np.zeros(model.n_ad), 1.1 * a_k]
    q0 = path[0] + 0.05
    out = continuous.simulate(model, laws.get("controller1"), params, theta0, q0,
                              np.zeros(model.n), Circle(tuple(center), radius, 1.0,
                                                        orientation=held), 1.0,
                              t_eval=T_EVAL)
    assert np.all(out.status == laws.OK)
    v = np.array([0.5 * s @ robots.inertia(model.token, q, a_d) @ s
                  + 0.5 / Gamma_d * np.sum((th[:model.n_ad] - a_d) ** 2)
                  for q, s, th in zip(out.q, out.s, out.theta)])
    assert np.diff(v).max() <= 1e-8 * v[0], arm.name
    assert v[-1] < v[0] - 1e-6 * v[0]  # it does decrease: the check is not vacuous
