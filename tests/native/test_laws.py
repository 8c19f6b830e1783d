"""Every law in C equals its numba kernel to the bit, on every test arm: at random states with
the projection off and on, with each null-space term of a redundant arm, at and around
singular configurations (the singular verdict on both sides), and at edge states (no error,
overflow, orientations the other way round). The same 64 bits in every output entry, signed
zeros and nan payloads included, and the same status."""

from __future__ import annotations

import numpy as np
import pytest

from controller import laws
from controller.laws import kernels
from controller.native.laws import native_law
from tests.native import lawcases
from tests.native.conftest import Arm

LAWS = sorted(laws.LAWS)
RANDOM_STATES = 8
#: Different nan payloads for the two sides' outputs: an entry neither side writes differs.
POISON_C = np.array([0x7FF8_0000_0000_0C0C], dtype=np.uint64).view(np.float64)[0]
POISON_NUMBA = np.array([0x7FF8_0000_0000_0B0B], dtype=np.uint64).view(np.float64)[0]


def _outputs(law, fill: float):
    return (np.full(law.n, fill), np.full(law.n_theta, fill), np.full(law.ndiag, fill))


def run_both(case: lawcases.Case):
    """((status, u, theta_next, diag) of C, the same of numba)."""
    law = native_law(case.params)
    law._work.fill(np.nan)  # scratch read before it is written would show
    c_out, n_out = _outputs(law, POISON_C), _outputs(law, POISON_NUMBA)
    c_status = law.step(case.theta, case.y, case.r, lawcases.H, *c_out)
    n_status = kernels.law_step(case.params, case.theta, case.y, case.r, lawcases.H, *n_out)
    return (c_status, *c_out), (int(n_status), *n_out)


def assert_same_step(case: lawcases.Case, where: str) -> int:
    (c_status, *c_out), (n_status, *n_out) = run_both(case)
    assert c_status == n_status, f"{where}, {case.what}: status {c_status} in C, {n_status}"
    for name, c, e in zip(("u", "theta_next", "diag"), c_out, n_out):
        same = c.view(np.uint64) == e.view(np.uint64)
        if not same.all():
            k = np.flatnonzero(~same)
            raise AssertionError(f"{where}, {case.what}: {name}[{k[:4].tolist()}] is "
                                 f"{c[k[:4]].tolist()} in C, {e[k[:4]].tolist()} in numba")
    return c_status


def _seed(arm: Arm, law: str) -> int:
    return sum(map(ord, arm.name + law))


@pytest.mark.parametrize("law", LAWS)
def test_c_law_equals_numba_at_random_states(arm, law):
    statuses = [assert_same_step(case, f"{arm.name}, {law}")
                for case in lawcases.random_cases(arm, law, RANDOM_STATES, _seed(arm, law))]
    assert statuses.count(0) >= len(statuses) // 2  # mostly steps that act, not verdicts


@pytest.mark.parametrize("law", LAWS)
def test_c_law_equals_numba_at_and_near_singular_states(arm, law):
    cases = lawcases.singular_cases(arm, law, _seed(arm, law) + 1)
    statuses = [assert_same_step(case, f"{arm.name}, {law}") for case in cases]
    assert laws.SINGULAR in statuses and laws.OK in statuses


@pytest.mark.parametrize("law", LAWS)
def test_c_law_equals_numba_at_edge_states(arm, law):
    statuses = [assert_same_step(case, f"{arm.name}, {law}")
                for case in lawcases.special_cases(arm, law, _seed(arm, law) + 2)]
    assert laws.NONFINITE in statuses


def test_the_projection_acts_in_the_random_states():
    """The states above take every branch of the projection: the restoration (det bit at
    the start), the rate's projection and the box."""
    from tests.native.conftest import derived_arm

    arm = derived_arm("planar2r")
    bits = set()
    for case in lawcases.random_cases(arm, "controller1", 40, 11):
        law = native_law(case.params)
        out = _outputs(law, np.nan)
        if law.step(case.theta, case.y, case.r, lawcases.H, *out) == laws.OK:
            bits.add(int(out[2][-1]))
    assert {laws.PROJECTED_BOX, laws.PROJECTED_DET} <= bits and 0 in bits
