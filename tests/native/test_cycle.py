"""The master's cycle in C equals the numba cycle to the bit: the whole record row, theta
advanced in place, the command in FMU units and the status, for every law on a square arm, a
task with an orientation and a redundant arm, at ordinary rows and at every verdict (each of
the master's limits, a non-finite plant output, the law's singular and non-finite ones)."""

from __future__ import annotations

import numpy as np
import pytest

from controller import laws
from controller.native.cycle import NativeCycle
from controller.native.laws import native_law
from controller.native.robot import NativeInputError
from cosim.master import cycle as numba_cycle
from cosim.master import layout
from tests.native import lawcases
from tests.native.conftest import derived_arm

ARMS = ("planar2r", "ur5", "panda")
ROWS = 6
#: The numba cycle's own source run by Python around the compiled law kernels (the laws are
#: held to the C laws in test_laws.py): the glue is compared here without compiling a cycle
#: per law; tests/cosim/master/test_own_law.py runs the compiled cycle on a law of a user's.
REFERENCE = numba_cycle.cycle.py_func


def _conv(law, rng, limits=(np.inf, np.inf, np.inf)):
    """FMU units: scales and offsets of y and u (a port map's), and the limits."""
    ys, yo = rng.uniform(0.5, 2.0, law.ny), rng.uniform(-0.1, 0.1, law.ny)
    us, uo = rng.uniform(0.5, 2.0, law.n), rng.uniform(-0.1, 0.1, law.n)
    return layout.conversions(ys, yo, us, uo, *limits)


def _rows(case, cyc, k0: int) -> np.ndarray:
    rec = np.full((ROWS, cyc.width), np.nan)
    rec[:, 0] = k0 + np.arange(ROWS)
    rec[:, 1] = 0.005 * rec[:, 0]
    rec[:, cyc._r] = case.r
    return rec


def _y_raw(case, conv, ny):
    return (case.y - conv[ny:2 * ny]) / conv[:ny]


def run_both(case, conv, y_raw):
    """The records, theta, theta_next, u_raw and statuses of C and numba over ROWS rows of
    the same input (theta advancing from row to row)."""
    cyc = NativeCycle(case.params, conv)
    law = cyc.law
    out = []
    for side in ("c", "numba"):
        theta, nxt = case.theta.copy(), np.full(law.n_theta, np.nan)
        u_raw, rec = np.full(law.n, np.nan), _rows(case, cyc, 10)
        statuses = []
        for row in range(ROWS):
            if side == "c":
                cyc._work.fill(np.nan)
                status = cyc.cycle(theta, nxt, y_raw, u_raw, rec, row, lawcases.H)
            else:
                status = REFERENCE(case.params, conv, theta, nxt, y_raw, u_raw, rec,
                                           row, lawcases.H)
            statuses.append(int(status))
        out.append((rec, theta, nxt, u_raw, statuses))
    return out


def assert_same(c, numba, what: str) -> list[int]:
    for name, a, b in zip(("record", "theta", "theta_next", "u_raw"), c[:4], numba[:4]):
        same = a.view(np.uint64) == b.view(np.uint64)
        assert same.all(), f"{what}: {name} differs at {np.argwhere(~same)[:4].tolist()}"
    assert c[4] == numba[4], f"{what}: statuses {c[4]} in C, {numba[4]} in numba"
    return c[4]


@pytest.mark.parametrize("law", sorted(laws.LAWS))
@pytest.mark.parametrize("arm_name", ARMS)
def test_c_cycle_equals_numba_cycle(arm_name, law):
    arm = derived_arm(arm_name)
    seed = sum(map(ord, arm_name + law))
    rng = np.random.default_rng(seed)
    seen = set()
    cases = lawcases.random_cases(arm, law, 2, seed)
    for k, case in enumerate(cases):
        nl = native_law(case.params)
        conv = _conv(nl, rng)
        y_raw = _y_raw(case, conv, nl.ny)
        statuses = assert_same(*run_both(case, conv, y_raw), f"{arm_name}, {law}, {case.what}")
        seen.update(statuses)
        # the master's verdicts on the same row, each limit just below what the row needs
        c, _ = run_both(case, conv, y_raw)
        if statuses[0] != 0:
            continue
        rec = c[0]
        speed = float(np.max(np.abs(case.y[nl.n:2 * nl.n])))
        command = float(np.max(np.abs(rec[0, 2 + nl.ny + nl.nr:2 + nl.ny + nl.nr + nl.n])))
        error = float(np.sqrt(np.sum(rec[0, -(nl.ndiag + 1):][:arm.data.m_pos] ** 2)))
        for limits in ((np.inf, speed * 0.999, np.inf), (np.inf, np.inf, command * 0.999),
                       (error * 0.999, np.inf, np.inf), (error * 0.999, speed * 0.999,
                                                         command * 0.999)):
            limited = conv.copy()
            limited[-3:] = limits
            seen.update(assert_same(*run_both(case, limited, y_raw),
                                    f"{arm_name}, {law}, {case.what}, limits {limits}"))
        if k == 0:
            bad = y_raw.copy()
            bad[int(rng.integers(nl.ny))] = np.nan
            seen.update(assert_same(*run_both(case, conv, bad),
                                    f"{arm_name}, {law}, nan in y_raw"))
    zero_ahat_k = lawcases.singular_cases(arm, law, seed)[-3]
    assert zero_ahat_k.what.endswith("ahat_k = 0, projection off")
    for case in [zero_ahat_k, *lawcases.special_cases(arm, law, seed)[1:5]]:
        nl = native_law(case.params)
        conv = _conv(nl, rng)
        seen.update(assert_same(*run_both(case, conv, _y_raw(case, conv, nl.ny)),
                                f"{arm_name}, {law}, {case.what}"))
    assert {0, laws.NONFINITE, laws.SINGULAR, layout.TASK_ERROR_LIMIT,
            layout.NONFINITE_OUTPUT, layout.JOINT_SPEED_LIMIT, layout.COMMAND_LIMIT} <= seen


def test_bad_cycle_inputs_are_refused_by_name():
    arm = derived_arm("planar2r")
    case = lawcases.random_cases(arm, "controller1", 1, 3)[0]
    rng = np.random.default_rng(0)
    nl = native_law(case.params)
    conv = _conv(nl, rng)
    cyc = NativeCycle(case.params, conv)
    theta, nxt, u = case.theta.copy(), np.empty(nl.n_theta), np.empty(nl.n)
    rec = _rows(case, cyc, 0)
    y_raw = _y_raw(case, conv, nl.ny)
    with pytest.raises(NativeInputError, match=r"conv: expected shape \(23,\)"):
        NativeCycle(case.params, conv[:-1])
    with pytest.raises(NativeInputError, match=r"conv \(scales and offsets\): expected finite"):
        NativeCycle(case.params, np.where(np.arange(conv.size) == 0, np.nan, conv))
    with pytest.raises(NativeInputError, match=r"conv \(limits\): expected numbers, got nan"):
        NativeCycle(case.params, np.where(np.arange(conv.size) == conv.size - 1, np.nan, conv))
    zero_u = conv.copy()
    zero_u[2 * nl.ny] = 0.0
    with pytest.raises(NativeInputError, match="the scales of u must be nonzero"):
        NativeCycle(case.params, zero_u)
    for args, message in (
            ((theta[:-1], nxt, y_raw, u, rec, 0), r"theta: expected a writeable C-contiguous"),
            ((theta, nxt.astype(np.float32), y_raw, u, rec, 0), r"theta_next: .* dtype float32"),
            ((theta, nxt, y_raw[:-1], u, rec, 0), r"y_raw: expected shape \(8,\)"),
            ((theta, nxt, y_raw, u[::2], rec, 0), r"u_raw: expected"),
            ((theta, nxt, y_raw, u, rec[:, :-1], 0),
             r"rec: expected rows of 34 columns \(or more, left alone\), got \(6, 33\)"),
            ((theta, nxt, y_raw, u, rec, ROWS), r"row: expected an integer in \[0, 6\)"),
            ((theta, nxt, y_raw, u, rec, 1.0), r"row: expected an integer"),
            ((np.full_like(theta, np.inf), nxt, y_raw, u, rec, 0), r"theta: expected finite")):
        with pytest.raises(NativeInputError, match=message):
            cyc.cycle(*args, lawcases.H)
    with pytest.raises(NativeInputError, match=r"h: expected a positive finite number"):
        cyc.cycle(theta, nxt, y_raw, u, rec, 0, 0.0)
    rec[2, cyc._r.start] = np.inf
    with pytest.raises(NativeInputError, match=r"r \(the row's reference\): expected finite"):
        cyc.cycle(theta, nxt, y_raw, u, rec, 2, lawcases.H)
    assert cyc.cycle(theta, nxt, y_raw, u, rec, 0, lawcases.H) in (0, 2, 3)  # still usable
