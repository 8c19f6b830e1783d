"""The compiled block's control flow, on a stand-in FMU (tests/native/fake_fmu.c) whose calls
are recorded and fail on demand: the rows it records are the cycle's, doStep gets t0 + k h
from the integer counter, it stops after the last row, a verdict, a failed call (which call,
its status and row, FMI 2.0 and 3.0), FMI 3.0's terminateSimulation, or the deadline."""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest

from controller.native.cycle import (
    CALL_DO_STEP, CALL_GET, CALL_NONE, CALL_SET, CALL_TERMINATE, FmuCalls, NativeCycle,
)
from controller.native.robot import NativeInputError
from cosim.master import layout
from robocosim.compiler import compile_shared
from tests.native import lawcases
from tests.native.conftest import derived_arm

ERROR, DISCARD, WARNING = 3, 2, 1
T0, H, K0 = 0.25, 0.005, 7


class Fake(ctypes.Structure):
    _fields_ = [("fail_call", ctypes.c_int64), ("fail_at", ctypes.c_int64),
                ("status", ctypes.c_int64), ("calls", ctypes.c_int64 * 3),
                ("y", ctypes.c_double * 16), ("n_y", ctypes.c_int64),
                ("t", ctypes.c_double * 64), ("h", ctypes.c_double * 64),
                ("u", ctypes.c_double * 64), ("bad_sizes", ctypes.c_int64)]


@pytest.fixture(scope="module")
def fake_library(tmp_path_factory):
    out = tmp_path_factory.mktemp("fake-fmu") / "fake_fmu.so"
    compile_shared([lawcases.__file__.replace("lawcases.py", "fake_fmu.c")], out,
                   what="the stand-in FMU")
    return ctypes.CDLL(str(out))


@pytest.fixture(scope="module")
def case():
    return lawcases.random_cases(derived_arm("planar2r"), "controller1", 1, 5)[0]


class Setup:
    """A NativeCycle, its buffers and a fake FMU whose outputs are the case's y (SI: the
    conversions are the identity)."""

    def __init__(self, lib, case, fmi3: bool, limits=(math.inf, math.inf, math.inf), rows=16,
                 extra=0):
        self.cycle = NativeCycle(case.params, self._conv(case, limits))
        law = self.cycle.law
        self.fake = Fake(n_y=law.ny)
        self.fake.y[:law.ny] = case.y.tolist()
        self.theta, self.nxt = case.theta.copy(), np.empty(law.n_theta)
        self.rec = np.full((rows, self.cycle.width + extra), np.nan)
        self.rec[:, 0] = K0 + np.arange(rows)
        self.rec[:, 1] = T0 + self.rec[:, 0] * H
        self.rec[:, self.cycle._r] = case.r
        self.y, self.u = np.zeros(law.ny), np.zeros(law.n)
        prefix = "fake3" if fmi3 else "fake2"
        functions = tuple(ctypes.cast(getattr(lib, f"{prefix}_{name}"), ctypes.c_void_p).value
                          for name in ("get", "set", "do_step"))
        vr = ctypes.c_uint32 if fmi3 else ctypes.c_uint
        flags = (ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(), ctypes.c_double()) \
            if fmi3 else ()
        self.calls = FmuCalls(fmi3, ctypes.addressof(self.fake), functions,
                              (vr * law.ny)(*range(law.ny)), (vr * law.n)(*range(law.n)),
                              self.y, self.u, flags)
        self.runner = self.cycle.block_runner(self.calls, self.theta, self.nxt, self.rec)

    @staticmethod
    def _conv(case, limits):
        from controller.native.laws import native_law

        law = native_law(case.params)
        return layout.conversions(np.ones(law.ny), np.zeros(law.ny), np.ones(law.n),
                                  np.zeros(law.n), *limits)

    def run(self, rows, last_row=10_000, deadline=math.inf):
        return self.runner.run(rows, K0, last_row, T0, H, deadline)


def _expected_rows(case, rows: int):
    """The rows the cycle records, one call at a time (and theta after them)."""
    cyc = NativeCycle(case.params, Setup._conv(case, (math.inf,) * 3))
    theta, nxt = case.theta.copy(), np.empty(cyc.law.n_theta)
    rec = np.full((rows, cyc.width), np.nan)
    rec[:, 0] = K0 + np.arange(rows)
    rec[:, 1] = T0 + rec[:, 0] * H
    rec[:, cyc._r] = case.r
    u = np.zeros(cyc.law.n)
    for row in range(rows):
        assert cyc.cycle(theta, nxt, case.y, u, rec, row, H) == 0
    return rec, theta


@pytest.mark.parametrize("fmi3", [False, True], ids=["fmi2", "fmi3"])
def test_a_block_records_the_cycle_s_rows_and_steps_at_t0_plus_k_h(fake_library, case, fmi3):
    s = Setup(fake_library, case, fmi3)
    result = s.run(10)
    assert result[:6] == (10, 10, 0, CALL_NONE, 0, -1)
    rec, theta = _expected_rows(case, 10)
    assert np.array_equal(s.rec[:10].view(np.uint64), rec.view(np.uint64))
    assert np.array_equal(s.theta, theta)
    assert list(s.fake.calls) == [10, 10, 10] and s.fake.bad_sizes == 0
    assert list(s.fake.t[:10]) == [T0 + (K0 + k) * H for k in range(10)]  # bits, not sums
    assert list(s.fake.h[:10]) == [H] * 10
    u = 2 + s.cycle.law.ny + s.cycle.law.nr
    assert list(s.fake.u[:10]) == s.rec[:10, u].tolist()      # the command each row set
    assert np.isnan(s.rec[10:, u]).all()                       # no row beyond the block
    assert result.call == 3 * (K0 + 9) + 2
    if fmi3:
        assert s.calls.flags[3].value == T0 + (K0 + 9) * H + H


def test_the_last_row_has_no_step_after_it(fake_library, case):
    s = Setup(fake_library, case, False)
    result = s.run(10, last_row=K0 + 3)
    assert (result.done, result.steps, result.status) == (4, 3, 0)
    assert list(s.fake.calls) == [4, 3, 3]


def test_a_verdict_ends_the_block_with_nothing_sent(fake_library, case):
    s = Setup(fake_library, case, False, limits=(math.inf, math.inf, 1e-9))
    before = s.theta.copy()
    result = s.run(10)
    assert (result.done, result.steps, result.status) == (1, 0, layout.COMMAND_LIMIT)
    assert list(s.fake.calls) == [1, 0, 0]
    assert np.array_equal(s.theta, before)          # theta advances only on status 0
    assert s.rec[0, -1] == layout.COMMAND_LIMIT


@pytest.mark.parametrize("fmi3", [False, True], ids=["fmi2", "fmi3"])
@pytest.mark.parametrize("call, at, status, done, steps, row, phase", [
    (CALL_GET, 3, ERROR, 3, 3, 3, 0),
    (CALL_GET, 0, DISCARD, 0, 0, 0, 0),
    (CALL_SET, 2, ERROR, 3, 2, 2, 1),
    (CALL_DO_STEP, 4, DISCARD, 5, 4, 4, 2),
    (CALL_DO_STEP, 0, 4, 1, 0, 0, 2),
])
def test_a_failed_call_ends_the_block_saying_which_status_and_row(fake_library, case, fmi3,
                                                                   call, at, status, done,
                                                                   steps, row, phase):
    s = Setup(fake_library, case, fmi3)
    s.fake.fail_call, s.fake.fail_at, s.fake.status = call, at, status
    result = s.run(10)
    assert result == (done, steps, 0, call, status, row, 3 * (K0 + row) + phase)
    assert s.fake.calls[2] == steps + (call == CALL_DO_STEP)


@pytest.mark.parametrize("fmi3", [False, True], ids=["fmi2", "fmi3"])
def test_a_warning_does_not_end_the_block(fake_library, case, fmi3):
    s = Setup(fake_library, case, fmi3)
    for call in (CALL_GET, CALL_SET, CALL_DO_STEP):
        s.fake.fail_call, s.fake.fail_at, s.fake.status = call, 1, WARNING
        s.fake.calls[:] = [0, 0, 0]
        assert s.run(4)[:4] == (4, 4, 0, CALL_NONE)


def test_fmi3_terminate_simulation_ends_the_block(fake_library, case):
    s = Setup(fake_library, case, True)
    s.fake.fail_call, s.fake.fail_at = CALL_TERMINATE, 2
    result = s.run(10)
    assert (result.done, result.steps, result.failed, result.row) == (3, 2, CALL_TERMINATE, 2)
    assert s.calls.flags[1].value is True


def test_the_block_returns_after_the_first_step_past_its_deadline(fake_library, case):
    s = Setup(fake_library, case, False)
    assert s.run(10, deadline=0.0)[:2] == (1, 1)
    assert s.run(0)[:2] == (0, 0)


def test_bad_block_inputs_are_refused(fake_library, case):
    s = Setup(fake_library, case, True)
    c, law = s.calls, s.cycle.law
    with pytest.raises(NativeInputError, match=r"expected 8 outputs and 2 inputs, got 7 and 2"):
        s.cycle.block_runner(c._replace(outputs=(ctypes.c_uint32 * 7)()), s.theta, s.nxt, s.rec)
    with pytest.raises(NativeInputError, match="three function addresses"):
        s.cycle.block_runner(c._replace(functions=(1, 0, 2)), s.theta, s.nxt, s.rec)
    with pytest.raises(NativeInputError, match="the three c_bool flags"):
        s.cycle.block_runner(c._replace(flags=()), s.theta, s.nxt, s.rec)
    with pytest.raises(NativeInputError, match=r"fmu.y: expected a writeable C-contiguous"):
        s.cycle.block_runner(c._replace(y=np.zeros(law.ny + 1)), s.theta, s.nxt, s.rec)
    with pytest.raises(NativeInputError, match=r"rows: expected 0..16, got 17"):
        s.run(17)
    with pytest.raises(NativeInputError, match=r"deadline: expected a time"):
        s.run(1, deadline=math.nan)
    s.rec[3, s.cycle._r.start] = np.nan
    with pytest.raises(NativeInputError, match=r"r \(the rows' reference\): expected finite"):
        s.run(5)
    assert s.run(3)[:2] == (3, 3)   # rows before the bad one still run


def test_columns_after_the_record_row_are_left_alone(fake_library, case):
    """A caller's own columns after the row's (a paced run's timing) keep their values, and
    the rows are those of a buffer without them."""
    s = Setup(fake_library, case, False, extra=2)
    s.rec[:, -2:] = 7.0
    assert s.run(10)[:2] == (10, 10)
    rec, _ = _expected_rows(case, 10)
    width = s.cycle.width
    assert np.array_equal(s.rec[:10, :width].view(np.uint64), rec.view(np.uint64))
    assert (s.rec[:, width:] == 7.0).all()
