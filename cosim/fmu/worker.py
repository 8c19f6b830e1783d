"""The worker process that owns an isolated FMU: ``python -m cosim.fmu.worker FD``.

It talks to its parent (:mod:`cosim.fmu.isolated`) over the connected socket ``FD``, one
message at a time, each a tag byte and a payload:

    parent -> worker                         worker -> parent
    S t h u...    write u, step, read        Y y...       the outputs
    R             read                       P <pickle>   a control command's result
    C <pickle>    control: open, restart,    E <pickle>   an error (class, text, fmu,
                  close, bench, quit                       function, time)
                                             L <text>     a line the FMU logged (any time)

Log lines go out as the FMU logs them, so the parent has every line logged before a crash.
The worker ignores SIGINT (its parent decides when it stops) and exits when its parent's
end of the connection closes; on Linux it is also killed when its parent dies, even while an
FMU call in it never returns.
"""

from __future__ import annotations

import pickle
import signal
import struct
import sys
import time
from multiprocessing.connection import Connection

import numpy as np

STEP, READ, CONTROL = b"S", b"R", b"C"
OUTPUTS, RESULT, ERROR, LOG = b"Y", b"P", b"E", b"L"
#: Sent once, when the worker has imported what it needs: the first call's timeout starts
#: after it, so that a slow start of Python is not taken for a hanging FMU.
READY = b"O"
STEP_HEADER = struct.Struct("<dd")


def error_payload(exc: BaseException) -> bytes:
    """What the parent needs to raise ``exc`` again (:func:`cosim.fmu.isolated.rebuild`)."""
    from robocosim.errors import RobocosimError

    if isinstance(exc, RobocosimError):
        name, text = type(exc).__name__, str(exc)
    else:
        name, text = "FmuError", f"unexpected error in the FMU worker: {type(exc).__name__}: {exc}"
    return ERROR + pickle.dumps({"cls": name, "text": text, "fmu": getattr(exc, "fmu", ""),
                                 "function": getattr(exc, "function", None),
                                 "time": getattr(exc, "time", None)})


class _Forward:
    """A MessageLog sink that sends each line to the parent at once."""

    def __init__(self, conn: Connection):
        self.conn = conn

    def write(self, text: str) -> None:
        self.conn.send_bytes(LOG + text.rstrip("\n").encode("utf-8", "replace"))

    def flush(self) -> None:
        return None


class Worker:
    """The worker's side: at most one plant at a time."""

    def __init__(self, conn: Connection):
        from cosim.fmu.logger import MessageLog

        from controller.native.library import library

        self.conn, self.plant = conn, None
        self.log = MessageLog(sink=_Forward(conn))
        library()                # the FMI 2.0 logger's routing (cosim.fmu.logger) is there

    def open(self, spec: dict):
        from cosim.fmu.interfaces import open_in_process

        self.close()
        self.plant = open_in_process(spec["info"], spec["inputs"], spec["outputs"],
                                     spec["parameters"], start_time=spec["start_time"],
                                     log=self.log, interface=spec["interface"])
        return len(self.plant.u), len(self.plant.y)

    def restart(self, start_time: float):
        self.plant.restart(start_time)
        return None

    def close(self):
        plant, self.plant = self.plant, None
        if plant is not None:
            plant.close()

    def bench(self, steps: int, t0: float, h: float) -> dict:
        """``steps`` steps from ``t0`` with the current inputs, timed here (no IPC)."""
        plant, first_bad = self.plant, None
        start = time.perf_counter()
        for k in range(steps):
            plant.write()
            plant.step(t0 + k * h, h)
            plant.read()
            if first_bad is None and not np.all(np.isfinite(plant.y)):
                first_bad = t0 + (k + 1) * h
        seconds = time.perf_counter() - start
        return {"seconds": seconds, "steps": steps, "first_nonfinite_t": first_bad,
                "y": plant.y.tolist()}

    def handle(self, message: bytes) -> bytes | None:
        """The reply to one message (None: quit)."""
        tag = message[:1]
        if tag == STEP:
            t, h = STEP_HEADER.unpack_from(message, 1)
            self.plant.u[:] = np.frombuffer(message, np.float64, offset=1 + STEP_HEADER.size)
            self.plant.write()
            self.plant.step(t, h)
            self.plant.read()
            return OUTPUTS + self.plant.y.tobytes()
        if tag == READ:
            self.plant.read()
            return OUTPUTS + self.plant.y.tobytes()
        command, *args = pickle.loads(message[1:])
        if command == "quit":
            return None
        if command == "inputs":
            self.plant.u[:] = args[0]
            return RESULT + pickle.dumps(None)
        result = getattr(self, command)(*args)
        return RESULT + pickle.dumps(result)

    def serve(self) -> None:
        while True:
            try:
                message = self.conn.recv_bytes()
            except (EOFError, OSError):
                break
            try:
                reply = self.handle(message)
            except Exception as exc:
                reply = error_payload(exc)
            if reply is None:
                break
            self.conn.send_bytes(reply)
        self.close()


def _die_with_parent() -> None:
    """Linux: be killed when the parent dies, even from inside an FMU call that never
    returns (elsewhere the closed connection ends the worker between calls)."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)          # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def main(argv: list[str]) -> int:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with_parent()
    conn = Connection(int(argv[0]))
    worker = Worker(conn)
    conn.send_bytes(READY)
    worker.serve()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
