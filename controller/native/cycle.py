"""The master's cycle and a block of closed-loop steps in C, from Python (``c/cycle.h``).

:class:`NativeCycle` binds a law's parameters (through :class:`~controller.native.laws.
NativeLaw`) and a run's constants ``conv`` (:func:`cosim.master.layout.conversions`) to
``rc_cycle``, the twin of :func:`cosim.master.cycle.cycle` (equal to the bit), and to
``rc_run_block``: rows of closed-loop steps on a Co-Simulation FMU in this process, called
through the FMU's own function pointers (:class:`FmuCalls`). Nothing here knows FMI beyond
those addresses: :mod:`cosim.master.native_loop` takes them from fmpy.

The record buffer, theta and the plant's buffers are the caller's arrays, written in place
(as the numba cycle writes them); they must stay alive while a call runs.
"""

from __future__ import annotations

import ctypes
import math
from typing import NamedTuple

import numpy as np

from controller.native.laws import NativeLaw
from controller.native.library import RcBlock, RcFmu, library
from controller.native.robot import NativeInputError, _real_array

#: rc_block.failed: which FMI call ended a block.
CALL_NONE, CALL_GET, CALL_SET, CALL_DO_STEP, CALL_TERMINATE = range(5)


class FmuCalls(NamedTuple):
    """A Co-Simulation FMU instance as the block calls it: addresses and buffers.

    ``functions`` are the addresses of (fmi2GetReal, fmi2SetReal, fmi2DoStep) or
    (fmi3GetFloat64, fmi3SetFloat64, fmi3DoStep); ``outputs`` and ``inputs`` ctypes arrays of
    the value references (c_uint / c_uint32); ``y`` and ``u`` float64 arrays the outputs are
    read into and the inputs written from (FMU units); ``flags`` (FMI 3.0) the c_bool
    eventHandlingNeeded, terminateSimulation, earlyReturn and the c_double
    lastSuccessfulTime doStep writes.
    """

    fmi3: bool
    instance: int
    functions: tuple[int, int, int]
    outputs: object
    inputs: object
    y: np.ndarray
    u: np.ndarray
    flags: tuple = ()


class BlockResult(NamedTuple):
    """What a block did: rows recorded, doSteps completed, the cycle status of the last row
    done, and the FMI call that failed (CALL_*; CALL_NONE), its status, its row and the
    cursor value before it (3 k + 0 get, 1 set, 2 doStep)."""

    done: int
    steps: int
    status: int
    failed: int
    fmi_status: int
    row: int
    call: int


def _buffer(value, name: str, shape: tuple, *, writeable: bool = True) -> np.ndarray:
    if (type(value) is not np.ndarray or value.dtype != np.float64 or value.shape != shape
            or not value.flags.c_contiguous or (writeable and not value.flags.writeable)):
        got = (f"shape {value.shape}, dtype {value.dtype}, "
               f"{'contiguous' if value.flags.c_contiguous else 'strided'}"
               if isinstance(value, np.ndarray) else type(value).__name__)
        raise NativeInputError(f"{name}: expected a {'writeable ' if writeable else ''}"
                               f"C-contiguous float64 array of shape {shape}, got {got}")
    return value


def _finite(array: np.ndarray, name: str, *, infinite_ok: bool = False) -> None:
    bad = np.isnan(array) if infinite_ok else ~np.isfinite(array)
    if bad.any():
        k = int(np.flatnonzero(bad.reshape(-1))[0])
        raise NativeInputError(f"{name}: expected {'numbers' if infinite_ok else 'finite values'}"
                               f", got {array.reshape(-1)[k]} at flat index {k}")


def _step(h) -> float:
    if isinstance(h, (bool, np.bool_)) or not isinstance(h, (int, float, np.integer,
                                                             np.floating)) \
            or not (math.isfinite(h) and h > 0):
        raise NativeInputError(f"h: expected a positive finite number (s), got {h!r}")
    return float(h)


class NativeCycle:
    """``rc_cycle`` and ``rc_run_block`` for one law and one run's constants.

    Parameters
    ----------
    params : NamedTuple
        A law's parameters (:mod:`controller.laws.catalog`).
    conv : (2 ny + 2 n + 3,) array_like
        :func:`cosim.master.layout.conversions`: scales and offsets finite, the scales of u
        nonzero, the limits numbers (inf: none).

    Raises
    ------
    NativeInputError
        ``conv`` has the wrong size or values.
    controller.native.laws.UnknownLawError, controller.native.laws.LawParametersError
        As :class:`~controller.native.laws.NativeLaw`.
    """

    def __init__(self, params, conv):
        self.law = NativeLaw(params)
        law = self.law
        self.width = 2 + law.ny + law.nr + law.n + law.n_theta + law.ndiag + 1
        self.conv = np.zeros(2 * law.ny + 2 * law.n + 3)
        self.set_conv(conv)
        self._work = np.zeros(max(law.workspace_size, 1))
        self._lib = library()
        self._r = slice(2 + law.ny, 2 + law.ny + law.nr)
        self._y_staging = np.zeros(law.ny)

    def set_conv(self, conv) -> None:
        """Take the run's constants ``conv`` (copied, checked)."""
        law = self.law
        conv = _real_array(conv, "conv")
        if conv.shape != self.conv.shape:
            raise NativeInputError(f"conv: expected shape {self.conv.shape} (2 ny + 2 n + 3 "
                                   f"for ny = {law.ny}, n = {law.n}), got {conv.shape}")
        k = 2 * law.ny + 2 * law.n
        _finite(conv[:k], "conv (scales and offsets)")
        _finite(conv[k:], "conv (limits)", infinite_ok=True)
        u_scale = conv[2 * law.ny:2 * law.ny + law.n]
        if np.any(u_scale == 0.0):
            raise NativeInputError(f"conv: the scales of u must be nonzero, got "
                                   f"{u_scale.tolist()}")
        self.conv[...] = conv

    def _check(self, theta, theta_next, u_raw, rec) -> None:
        law = self.law
        _buffer(theta, "theta", (law.n_theta,))
        _buffer(theta_next, "theta_next", (law.n_theta,))
        _buffer(u_raw, "u_raw", (law.n,))
        if (type(rec) is not np.ndarray or rec.ndim != 2 or rec.shape[1] < self.width):
            got = rec.shape if isinstance(rec, np.ndarray) else type(rec).__name__
            raise NativeInputError(f"rec: expected rows of {self.width} columns (or more, "
                                   f"left alone), got {got}")
        _buffer(rec, "rec", rec.shape)
        _finite(theta, "theta")

    def cycle(self, theta, theta_next, y_raw, u_raw, rec, row, h) -> int:
        """:func:`cosim.master.cycle.cycle` after its parameters and conv: run the law on
        row ``row`` of ``rec`` (t and r filled, finite; columns after the record row's are
        left alone); y_raw may hold nan (status 4)."""
        law = self.law
        self._check(theta, theta_next, u_raw, rec)
        if isinstance(row, (bool, np.bool_)) or not isinstance(row, (int, np.integer)) \
                or not 0 <= row < rec.shape[0]:
            raise NativeInputError(f"row: expected an integer in [0, {rec.shape[0]}), got "
                                   f"{row!r}")
        y = _real_array(y_raw, "y_raw")
        if y.shape != (law.ny,):
            raise NativeInputError(f"y_raw: expected shape ({law.ny},), got {y.shape}")
        self._y_staging[...] = y
        _finite(rec[row, self._r], "r (the row's reference)")
        return int(self._lib.rc_cycle(law.robot_handle, law.law_handle, self.conv.ctypes.data,
                                      theta.ctypes.data, theta_next.ctypes.data,
                                      self._y_staging.ctypes.data, u_raw.ctypes.data,
                                      rec[row].ctypes.data, _step(h), self._work.ctypes.data))

    def block_runner(self, fmu: FmuCalls, theta, theta_next, rec) -> "BlockRunner":
        """A :class:`BlockRunner` of this cycle on ``fmu``, writing ``rec``."""
        return BlockRunner(self, fmu, theta, theta_next, rec)


class BlockRunner:
    """``rc_run_block`` bound to one FMU instance, theta and a record buffer.

    Raises
    ------
    NativeInputError
        A buffer has the wrong size, or the FMU's value references do not match y and u.
    """

    def __init__(self, cycle: NativeCycle, fmu: FmuCalls, theta, theta_next, rec):
        law = cycle.law
        cycle._check(theta, theta_next, fmu.u, rec)
        _buffer(fmu.y, "fmu.y", (law.ny,))
        if len(fmu.outputs) != law.ny or len(fmu.inputs) != law.n:
            raise NativeInputError(f"the FMU's value references: expected {law.ny} outputs "
                                   f"and {law.n} inputs, got {len(fmu.outputs)} and "
                                   f"{len(fmu.inputs)}")
        if not fmu.instance or not all(fmu.functions) or len(fmu.functions) != 3:
            raise NativeInputError("the FMU: expected an instance and three function "
                                   f"addresses, got {fmu.instance!r} and {fmu.functions!r}")
        if fmu.fmi3 and len(fmu.flags) != 4:
            raise NativeInputError("an FMI 3.0 FMU: expected the three c_bool flags and the "
                                   "c_double time doStep writes")
        self.cycle, self.fmu = cycle, fmu
        self._keep = (theta, theta_next, rec)
        self.rec = rec
        names = (("fmi3GetFloat64", "fmi3SetFloat64", "fmi3DoStep") if fmu.fmi3 else
                 ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))
        self.struct = RcFmu(fmi3=int(bool(fmu.fmi3)), instance=fmu.instance,
                            outputs=ctypes.addressof(fmu.outputs), n_outputs=len(fmu.outputs),
                            inputs=ctypes.addressof(fmu.inputs), n_inputs=len(fmu.inputs),
                            y=fmu.y.ctypes.data, u=fmu.u.ctypes.data,
                            **dict(zip(names, fmu.functions)))
        if fmu.fmi3:
            for name, flag in zip(("event_handling_needed", "terminate_simulation",
                                   "early_return", "last_successful_time"), fmu.flags):
                setattr(self.struct, name, ctypes.addressof(flag))
        self.cursor = np.zeros(1, dtype=np.int64)
        self.block = RcBlock(columns=rec.shape[1], cursor=self.cursor.ctypes.data)
        self._arguments = (cycle.law.robot_handle, cycle.law.law_handle, cycle.conv.ctypes.data,
                           ctypes.addressof(self.struct), theta.ctypes.data,
                           theta_next.ctypes.data, rec.ctypes.data, cycle._work.ctypes.data,
                           ctypes.addressof(self.block))
        self._r = cycle._r

    def run(self, rows: int, k0: int, last_row: int, t0: float, h: float,
            deadline: float) -> BlockResult:
        """Run up to ``rows`` rows of the buffer (step, t and r filled), row 0 being step
        ``k0``; no doStep after step ``last_row``; return after the first step past
        ``deadline`` (``time.monotonic()`` seconds; inf: none)."""
        b = self.block
        b.done = b.steps = b.status = b.failed = b.fmi_status = 0
        b.row = -1
        if not 0 <= rows <= self.rec.shape[0]:
            raise NativeInputError(f"rows: expected 0..{self.rec.shape[0]}, got {rows!r}")
        if isinstance(deadline, (bool, np.bool_)) or math.isnan(deadline):
            raise NativeInputError(f"deadline: expected a time (s), got {deadline!r}")
        if not math.isfinite(t0):
            raise NativeInputError(f"t0: expected a finite time (s), got {t0!r}")
        _finite(self.rec[:rows, self._r], "r (the rows' reference)")
        b.rows, b.k0, b.last_row = int(rows), int(k0), int(last_row)
        b.t0, b.h, b.deadline = float(t0), _step(h), float(deadline)
        self.cycle._lib.rc_run_block(*self._arguments)
        return self.result()

    def result(self) -> BlockResult:
        """What the last :meth:`run` did (nothing, if it raised before the C ran): readable
        even when an exception (KeyboardInterrupt) came between the call and its return."""
        b = self.block
        return BlockResult(b.done, b.steps, b.status, b.failed, b.fmi_status, b.row,
                           int(self.cursor[0]))


__all__ = ["NativeCycle", "BlockRunner", "FmuCalls", "BlockResult", "CALL_NONE", "CALL_GET",
           "CALL_SET", "CALL_DO_STEP", "CALL_TERMINATE"]
