"""What every control law shares: its step contract and the registry of its kernels.

A law is a pure step. Its *parameters* are a frozen NamedTuple (the robot token and the
gains); its *state* is the parameter estimates theta = [ahat_d, ahat_k]; one step maps

    (params, theta_k, y_k, r_k, h) -> (u_k, theta_{k+1}, diag_k, status)

with y = [q, qd, x, xd] (joint encoders and the task-space sensor, SI units), r = [x_d,
xd_d, xdd_d] (the desired trajectory and its derivatives) and h the sampling period (s).
The adaptation laws are integrated by forward Euler over h, as a digital controller would.
``u`` is a joint torque (N.m) or, for the kinematic-only schemes, a joint-velocity command
(rad/s). ``diag`` holds [dx, dx_dot, s, det J_hat, projected] (see :func:`diag_fields`).

Each law module registers ``kernel(params, theta, y, r, h, u, theta_next, diag) ->
status`` for its parameter type; :func:`law_step` dispatches on that type in Python and,
at compile time, inside other compiled code (the co-simulation master's inner loop).
"""

from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np
from numba.core import types
from numba.extending import overload

#: Step status codes returned by every kernel.
OK, NONFINITE, SINGULAR = 0, 1, 2
STATUS_NAMES = {OK: "ok", NONFINITE: "non-finite value", SINGULAR: "near-singular J_hat"}

#: Bits of the ``projected`` diagnostic: which part of the projection acted this step.
PROJECTED_BOX, PROJECTED_DET = 1, 2


def diag_fields(n: int) -> list[str]:
    """Names of the diagnostic vector's entries for an n-joint robot."""
    idx = range(1, n + 1)
    return ([f"dx{i}" for i in idx] + [f"dxd{i}" for i in idx] + [f"s{i}" for i in idx]
            + ["det_J_hat", "projected"])



class Projection(NamedTuple):
    """Optional parameter projection of Remark 4 on the kinematic estimates.

    Attributes
    ----------
    enabled : bool
        Off in the paper's scenarios.
    lower, upper : (p_k,) ndarray
        Box for ahat_k (use -inf/inf for an unbounded side).
    det_floor : float
        Smallest |det J_hat(q, ahat_k)| the adaptation may reach (units of det J).
    """

    enabled: bool
    lower: np.ndarray
    upper: np.ndarray
    det_floor: float


def no_projection(n_ak: int) -> Projection:
    return Projection(False, np.full(n_ak, -np.inf), np.full(n_ak, np.inf), 0.0)


class Estimates(NamedTuple):
    """Parameter estimates: ahat_d (p_d,) and ahat_k (p_k,)."""

    ahat_d: np.ndarray
    ahat_k: np.ndarray

    def pack(self) -> np.ndarray:
        return np.concatenate([np.asarray(self.ahat_d, float), np.asarray(self.ahat_k, float)])


class Diagnostics(NamedTuple):
    dx: np.ndarray
    dx_dot: np.ndarray
    s: np.ndarray
    det_J_hat: float
    projected: int


class StepResult(NamedTuple):
    """One law step: the command, the next estimates, what happened, and the status."""

    command: np.ndarray
    state: Estimates
    diagnostics: Diagnostics
    status: int


_KERNELS: dict[type, Callable] = {}


def register_law(params_type: type, kernel: Callable) -> None:
    """Make :func:`law_step` dispatch on ``params_type`` to ``kernel``."""
    _KERNELS[params_type] = kernel


def law_step(params, theta, y, r, h, u, theta_next, diag):
    """Run the kernel registered for ``type(params)``; return its status code."""
    return _KERNELS[type(params)](params, theta, y, r, h, u, theta_next, diag)


@overload(law_step)
def _law_step_dispatch(params, theta, y, r, h, u, theta_next, diag):
    if isinstance(params, types.BaseNamedTuple) and params.instance_class in _KERNELS:
        kernel = _KERNELS[params.instance_class]

        def call(params, theta, y, r, h, u, theta_next, diag):
            return kernel(params, theta, y, r, h, u, theta_next, diag)

        return call
    return None


def step(params, state: Estimates, y, r, h: float) -> StepResult:
    """One step of the law whose parameters are ``params``; nothing is mutated.

    Parameters
    ----------
    params : NamedTuple
        A law's parameters (e.g. :class:`controller.laws.controller1.Controller1`).
    state : Estimates
        ahat_d and ahat_k at t_k.
    y : (4n,) array_like
        [q (rad), qd (rad/s), x (m), xd (m/s)] at t_k.
    r : (3n,) array_like
        [x_d (m), xd_d (m/s), xdd_d (m/s2)] at t_k.
    h : float
        Sampling period (s).
    """
    theta = state.pack()
    y = np.ascontiguousarray(y, dtype=float)
    n = y.shape[0] // 4
    u, theta_next, diag = np.empty(n), np.empty_like(theta), np.empty(3 * n + 2)
    status = law_step(params, theta, y, np.ascontiguousarray(r, dtype=float), float(h),
                      u, theta_next, diag)
    p_d = len(state.ahat_d)
    return StepResult(
        u,
        Estimates(theta_next[:p_d], theta_next[p_d:]),
        Diagnostics(diag[:n], diag[n:2 * n], diag[2 * n:3 * n], float(diag[3 * n]),
                    int(diag[3 * n + 1])),
        int(status),
    )
