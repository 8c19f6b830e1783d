"""What the linear certainty-equivalence model predicts for a scenario (no FMU, no files).

The model is :func:`controller.linear.frozen_loop` of the scenario's law with the plant's
true parameters at the scenario's initial configuration q0, sampled at the scenario's step
in the master's exchange order. From it: the poles (s-plane, the true sampled loop's
z-plane, and exp(s h) of the continuous loop), the decay rates, and the steady error the
reference leaves on the sampled loop started without error (the floor), RMS and peak
over the scenario's error window. Along a run's configurations: how far the frozen poles
drift, and the V1 bound on the rate of s with a constant gain.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from controller import design, linear, robots, trajectories
from cosim.scenario import Scenario


@dataclass(frozen=True)
class Prediction:
    """The linear model's verdict on a scenario.

    Poles are sorted slowest first; rates in 1/s, floors in m; ``t`` (N,) the run's
    sample times (s) and ``r`` (N, 3m) the reference rows at them, in the m task
    coordinates (:func:`controller.linear.reference_samples`).
    """

    loop: linear.TaskLoop
    step: float
    poles_s: np.ndarray
    poles_z: np.ndarray
    poles_exp: np.ndarray
    continuous_rate: float
    sampled_rate: float
    floor_rms: float
    floor_max: float
    continuous_floor_rms: float
    t: np.ndarray
    r: np.ndarray

    @property
    def sampled(self) -> control.StateSpace:
        return self.loop.sampled(self.step)

    @property
    def sampled_rates(self) -> np.ndarray:
        """Decay rate (1/s) of each sampled-loop pole."""
        return -np.log(np.abs(self.poles_z)) / self.step


def _sorted_s(poles) -> np.ndarray:
    poles = np.asarray(poles, dtype=complex)
    return poles[np.lexsort((poles.imag, -poles.real))]


def _sorted_z(poles) -> np.ndarray:
    poles = np.asarray(poles, dtype=complex)
    return poles[np.lexsort((poles.imag, -np.abs(poles)))]


def _window_norms(scenario: Scenario, t, err) -> tuple[float, float]:
    """RMS and peak (m) over the error window of the position rows of ``err`` (the
    run's metrics leave an orientation's rotation rows out in the same way)."""
    lo, hi = scenario.data["error_window"]
    inside = (t >= lo - 1e-9) & (t <= hi + 1e-9)
    norm = np.linalg.norm(err[inside][:, :scenario.model.m_pos], axis=1)
    return float(np.sqrt(np.mean(norm**2))), float(np.max(norm))


def _continuous_floor(scenario: Scenario, closed: control.StateSpace, z0) -> float:
    """RMS steady error (m) of the continuous loop: exact for a circle, otherwise from a
    response on a grid ten times finer than the step (the input is interpolated)."""
    traj = scenario.trajectory
    if isinstance(traj, trajectories.Circle) and scenario.model.m_pos >= 2:
        return linear.circle_floor(closed, traj.omega, traj.radius, scenario.model.m_pos)
    t = scenario.start_time + np.arange(10 * scenario.steps + 1) * (scenario.step / 10)
    resp = control.forced_response(closed, t - t[0], linear.reference_samples(traj, t).T, z0)
    return _window_norms(scenario, t, np.atleast_2d(resp.outputs).T)[0]


def predict(scenario: Scenario, a_d, a_k, servo: linear.Servo | None = None,
            q=None) -> Prediction:
    """The linear model of ``scenario`` at ``q`` (default q0) with true ``a_d``, ``a_k``."""
    q = scenario.q0 if q is None else np.asarray(q, dtype=float)
    loop = linear.frozen_loop(scenario.law.name, scenario.params, scenario.model, a_d, a_k,
                              q, servo)
    h, m = scenario.step, scenario.model.m
    t = scenario.start_time + np.arange(scenario.steps + 1) * h
    r = linear.reference_samples(scenario.trajectory, t)
    z0 = loop.state(r[0, :m], r[0, m:2 * m])
    sampled, closed = loop.sampled(h), loop.closed_loop()
    floor_rms, floor_max = _window_norms(scenario, t, linear.tracking_error(sampled, r, z0))
    cont_rms = _continuous_floor(scenario, closed, z0)
    poles_s, poles_z = _sorted_s(closed.poles()), _sorted_z(sampled.poles())
    return Prediction(loop, h, poles_s, poles_z, _sorted_z(loop.discretised(h).poles()),
                      linear.decay_rate(poles_s), linear.decay_rate(poles_z, h),
                      floor_rms, floor_max, cont_rms, t, r)


def frozen_rates(scenario: Scenario, a_d, a_k, servo, qs) -> np.ndarray:
    """Slowest continuous rate (1/s) of the frozen model at each configuration in ``qs``."""
    return np.array([
        linear.decay_rate(linear.frozen_loop(scenario.law.name, scenario.params,
                                             scenario.model, a_d, a_k, q, servo)
                          .closed_loop().poles())
        for q in np.atleast_2d(qs)])


def _tj_feedback(p, J, n: int) -> np.ndarray:
    """J^T K J + D, the transpose-Jacobian law's feedback on s (D its null-space damping,
    :func:`controller.linear.null_damping_matrix`; none on a square task)."""
    feedback = J.T @ p.K @ J
    if J.shape[0] < n:
        feedback = feedback + linear.null_damping_matrix(J, p.K_null)
    return feedback


def rate_bound(scenario: Scenario, a_d, a_k, qs) -> dict | None:
    """Lyapunov bounds (1/s) over the configurations ``qs`` for torque laws, else None.

    s decays (in the M-norm) no slower than ``s_rate``: lambda_c exactly for the
    estimated-inertia law (V1' = -lambda_c s^T M s), min over q of lambda_min(K) /
    lambda_max(M) for Controllers I and II, of lambda_min(J^T K J) / lambda_max(M) for the
    transpose-Jacobian baseline, of lambda_min(J^T K J + D) / lambda_max(M) on a redundant
    arm (D its null-space damping; 0 with K_null = 0, the baseline as published, whose
    J^T K J is singular there).
    ``outer_rate`` is the kinematic loop's: alpha, or
    alpha min lambda_min(J J^T) for Controller II. ``rate`` is the smaller.
    """
    law, p, model = scenario.law.name, scenario.params, scenario.model
    if law not in linear.TORQUE_LAWS:
        return None
    qs = np.atleast_2d(qs)
    tok, a_d, a_k = model.token, np.asarray(a_d, float), np.asarray(a_k, float)
    jac = [robots.jacobian(tok, q, a_k) for q in qs]
    outer = p.alpha
    if law == "controller2":
        outer = p.alpha * min(float(np.linalg.eigvalsh(J @ J.T)[0]) for J in jac)
    if law == "estimated_inertia":
        s_rate = p.lambda_c
    elif law == "transpose_jacobian":
        s_rate = min(float(np.linalg.eigvalsh(_tj_feedback(p, J, model.n))[0])
                     / float(np.linalg.eigvalsh(robots.inertia(tok, q, a_d))[-1])
                     for J, q in zip(jac, qs))
    else:
        s_rate = design.constant_gain_rate_bound(
            p.K, [robots.inertia(tok, q, a_d) for q in qs])
    return {"s_rate_per_s": float(s_rate), "outer_rate_per_s": float(outer),
            "rate_per_s": float(min(s_rate, outer))}
