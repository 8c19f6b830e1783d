"""Every C kernel equals its numba reference to the bit, on every test arm, at 20 states each
(random, plus the zero state and a state of quarter turns), for every output: the same 64
bits in every entry, signed zeros included (stronger than np.array_equal)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from controller.native import quaternion as native_quaternion
from controller.robots import kernels
from controller.robots.kernels import dynamics, kinematics
from tests.native.conftest import Arm

STATES = 20


@dataclass(frozen=True)
class State:
    q: np.ndarray
    qd: np.ndarray
    z: np.ndarray
    zd: np.ndarray
    xi: np.ndarray
    a_k: np.ndarray
    a_d: np.ndarray
    physical: np.ndarray
    mu: np.ndarray
    body: np.ndarray
    a: np.ndarray
    S: np.ndarray
    W1: np.ndarray
    W2: np.ndarray


def _state(arm: Arm, q, velocities, factors) -> State:
    qd, z, zd, xi = velocities
    f_k, f_d, f_p = factors
    d = arm.data
    physical = arm.physical * f_p
    R, a, S, P = kernels.poses(d, q)
    return State(q, qd, z, zd, xi, arm.a_k * f_k, arm.a_d * f_d, physical,
                 kernels.mu_values(d, physical), kernels.body_parameters(d, physical), a, S,
                 kinematics.angular_velocities(d, a, qd), kinematics.angular_velocities(d, a, z))


_STATES: dict[str, tuple[State, ...]] = {}


def states(arm: Arm) -> tuple[State, ...]:
    """The arm's states (made once): the zero state, quarter turns, then random ones."""
    if arm.name not in _STATES:
        _STATES[arm.name] = _make_states(arm)
    return _STATES[arm.name]


def _make_states(arm: Arm) -> tuple[State, ...]:
    n = arm.data.n
    rng = np.random.default_rng(sum(map(ord, arm.name)))
    ones = (np.ones(arm.a_k.shape), np.ones(arm.a_d.shape), np.ones(arm.physical.shape))
    out = [_state(arm, np.zeros(n), [np.zeros(n)] * 4, ones),
           _state(arm, np.pi / 2 * (np.arange(n) % 3 - 1), [np.ones(n)] * 4, ones)]
    while len(out) < STATES:
        factors = (1 + 0.3 * rng.standard_normal(arm.a_k.shape),
                   rng.uniform(0.5, 2.0, arm.a_d.shape), rng.uniform(0.5, 2.0, arm.physical.shape))
        out.append(_state(arm, rng.uniform(-np.pi, np.pi, n),
                          [rng.standard_normal(n) for _ in range(4)], factors))
    return tuple(out)


#: case -> (kernel, its arguments after the data at a state).
CASES = {
    "poses": ("poses", lambda s: (s.q,)),
    "angular_velocities": ("angular_velocities", lambda s: (s.a, s.qd)),
    "velocities": ("velocities", lambda s: (s.q, s.S, s.W1, s.qd)),
    "fkine": ("fkine", lambda s: (s.q, s.a_k)),
    "orientation": ("orientation", lambda s: (s.q,)),
    "jacobian": ("jacobian", lambda s: (s.q, s.a_k)),
    "jacobian_dot": ("jacobian_dot", lambda s: (s.q, s.qd, s.a_k)),
    "Y_k": ("Y_k", lambda s: (s.q, s.xi)),
    "accelerations": ("accelerations",
                      lambda s: (s.q, s.qd, s.z, s.zd, s.a, s.S, s.W1, s.W2, True)),
    "accelerations-no-gravity": ("accelerations",
                                 lambda s: (s.q, s.qd, s.z, s.zd, s.a, s.S, s.W1, s.W2, False)),
    "regressor-no-gravity": ("regressor", lambda s: (s.q, s.qd, s.z, s.zd, False)),
    "Y_d": ("Y_d", lambda s: (s.q, s.qd, s.z, s.zd)),
    "inertia": ("inertia", lambda s: (s.q, s.a_d)),
    "coriolis": ("coriolis", lambda s: (s.q, s.qd, s.a_d)),
    "gravity": ("gravity", lambda s: (s.q, s.a_d)),
    "body_parameters": ("body_parameters", lambda s: (s.physical,)),
    "mu_values": ("mu_values", lambda s: (s.physical,)),
    "rnea": ("rnea", lambda s: (s.mu, s.body, s.q, s.qd, s.zd, True)),
    "rnea-no-gravity": ("rnea", lambda s: (s.mu, s.body, s.q, s.qd, s.zd, False)),
    "mass_matrix": ("mass_matrix", lambda s: (s.mu, s.body, s.q)),
    "bias": ("bias", lambda s: (s.mu, s.body, s.q, s.qd)),
    "sensor": ("sensor", lambda s: (s.mu, s.q, s.qd)),
}

REFERENCE = {"angular_velocities": kinematics.angular_velocities,
             "velocities": kinematics.velocities, "accelerations": dynamics.accelerations}


def _outputs(value) -> tuple:
    return value if isinstance(value, tuple) else (value,)


def assert_bit_equal(got, expected, what: str) -> None:
    got, expected = _outputs(got), _outputs(expected)
    assert len(got) == len(expected), what
    for k, (g, e) in enumerate(zip(got, expected)):
        assert g.shape == e.shape and g.dtype == e.dtype, f"{what}, output {k}"
        if not np.array_equal(g.view(np.int64), e.view(np.int64)):
            diff = np.abs(g - e)
            raise AssertionError(f"{what}, output {k}: C differs from numba by up to "
                                 f"{np.nanmax(diff):.3g} at {np.argwhere(g != e)[:3].tolist()}")


def _poison(native, name: str) -> None:
    """NaN in the kernel's output buffers and in the workspace: an entry the kernel does not
    write, or scratch it reads before writing, would show."""
    for out in native._calls[name].outputs:
        out.fill(np.nan)
    native._work.fill(np.nan)


@pytest.mark.parametrize("case", sorted(CASES))
def test_c_kernel_equals_numba_to_the_bit(arm, case):
    name, arguments = CASES[case]
    reference = REFERENCE.get(name) or getattr(kernels, name)
    for k, state in enumerate(states(arm)):
        args = arguments(state)
        _poison(arm.native, name)
        assert_bit_equal(getattr(arm.native, name)(*args), reference(arm.data, *args),
                         f"{arm.name}: {case} at state {k}")


def _rotation(axis, angle) -> np.ndarray:
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


def test_quaternion_equals_numba_on_every_branch():
    rng = np.random.default_rng(5)
    rotations = [np.eye(3), _rotation([1, 0, 0], np.pi), _rotation([0, 1, 0], np.pi),
                 _rotation([0, 0, 1], np.pi), _rotation([1, 1, 0], 3.0),
                 _rotation([0, 1, 1], -3.1), _rotation([1, 0, 1], 3.14)]
    rotations += [_rotation(rng.standard_normal(3), rng.uniform(-np.pi, np.pi))
                  for _ in range(40)]
    traces = np.array([np.trace(R) for R in rotations])
    largest = {int(np.argmax(np.diag(R))) for R in rotations if np.trace(R) <= 0}
    assert (traces > 0).any() and largest == {0, 1, 2}  # all four branches are taken
    for k, R in enumerate(rotations):
        assert_bit_equal(native_quaternion(R), kernels.quaternion(R), f"rotation {k}")
