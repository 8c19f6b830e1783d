"""An FMU in a worker process (:mod:`cosim.fmu.worker`), behind the usual plant interface.

A crash of the FMU's binary (a segmentation fault, an abort, an ``exit()``) then ends the
worker, not the host: the next reply never comes, and the plant raises
:class:`~robocosim.errors.FmuError` "crashed (signal SIGSEGV) during fmi2DoStep at t=0.5 s",
which a run records as status ``failed`` with every row up to the crash kept.

A call that does not return within the worker's timeout (``plant.step_timeout_s``) kills
the worker: the plant raises "did not return from fmi2DoStep at t=0.5 s within 60 s".

The price is one round trip per step: :meth:`IsolatedPlant.step` sends t, h and ``u`` and
receives ``y`` in the same reply (so the next :meth:`read` is free); ``write`` only keeps
``u``. Lines the FMU logs arrive as it logs them and go to the parent's log.
"""

from __future__ import annotations

import os
import pickle
import signal
import socket
import subprocess
import sys
from multiprocessing.connection import Connection
from time import monotonic
from pathlib import Path

import numpy as np

import robocosim.errors as errors
from cosim.fmu import scratch
from cosim.fmu import worker as proto
from cosim.fmu.archive import FmuInfo
from cosim.fmu.logger import MessageLog

#: How long the worker may take to exit after a close or a crash (s).
EXIT_TIMEOUT = 10.0
#: Longest wait for a new worker process to import what it needs (s).
STARTUP_TIMEOUT = 120.0
#: Longest wait for one call by default (s): plant.step_timeout_s.
DEFAULT_TIMEOUT = 60.0


def rebuild(payload: bytes) -> errors.RobocosimError:
    """The exception the worker sent (:func:`cosim.fmu.worker.error_payload`)."""
    data = pickle.loads(payload)
    cls = getattr(errors, data["cls"], errors.FmuError)
    if not (isinstance(cls, type) and issubclass(cls, errors.RobocosimError)):
        cls = errors.FmuError
    exc = cls(data["text"])
    if isinstance(exc, errors.FmuError):
        exc.fmu, exc.function, exc.time = data["fmu"], data["function"], data["time"]
    return exc


def _how_it_ended(returncode: int | None) -> str:
    if returncode is None:
        return "stopped answering"
    if returncode < 0:
        try:
            return f"crashed (signal {signal.Signals(-returncode).name})"
        except ValueError:
            return f"crashed (signal {-returncode})"
    return f"exited with code {returncode}"


class Worker:
    """The parent's end of one worker process; it can open several plants in turn.

    Parameters
    ----------
    fmu_name : str
        Named in crash messages.
    log : MessageLog, optional
        Receives the lines the FMU logs.
    timeout : float
        Longest wait for the reply to one call (s); beyond it the worker is killed.
    timeout_source : str
        What sets ``timeout``, named in the message (a scenario key or an option).
    """

    def __init__(self, fmu_name: str, log: MessageLog | None = None, *,
                 timeout: float = DEFAULT_TIMEOUT,
                 timeout_source: str = "plant.step_timeout_s"):
        self.fmu_name, self.log = fmu_name, log if log is not None else MessageLog()
        self.timeout, self.timeout_source = float(timeout), timeout_source
        parent, child = socket.socketpair()
        package_root = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH"))
                                            if p)
        try:
            self.process = subprocess.Popen(
                [sys.executable, "-m", "cosim.fmu.worker", str(child.fileno())],
                pass_fds=(child.fileno(),), stdin=subprocess.DEVNULL, env=env)
        finally:
            child.close()
        self.conn = Connection(parent.detach())
        self._started = False

    def _wait_until_ready(self) -> None:
        """The worker's READY, within STARTUP_TIMEOUT (its imports are not a call's time)."""
        self._started = True
        try:
            if self.conn.poll(STARTUP_TIMEOUT) and self.conn.recv_bytes() == proto.READY:
                return
        except (EOFError, OSError):
            pass
        raise self._crashed("the worker's start", None)

    @property
    def alive(self) -> bool:
        return self.process.poll() is None and not self.conn.closed

    def request(self, message: bytes, what: str, time: float | None,
                calls: int = 1) -> bytes:
        """Send ``message``; return the reply's payload; raise what the worker raised.

        ``what`` (the FMI function under way) and ``time`` name the call in a crash message;
        the reply must come within ``calls`` times the timeout, or the worker is killed.
        """
        if not self._started:
            self._wait_until_ready()
        limit = self.timeout * calls
        deadline = monotonic() + limit
        try:
            self.conn.send_bytes(message)
            while True:
                if not self.conn.poll(max(0.0, deadline - monotonic())):
                    raise self._hung(what, time, limit)
                reply = self.conn.recv_bytes()
                tag, body = reply[:1], reply[1:]
                if tag != proto.LOG:
                    break
                self.log.add_line(body.decode("utf-8", "replace"))
        except (EOFError, OSError):
            raise self._crashed(what, time) from None
        if tag == proto.ERROR:
            raise rebuild(body)
        return body

    def control(self, command: str, *args, what: str, time: float | None = None,
                calls: int = 1):
        return pickle.loads(self.request(proto.CONTROL + pickle.dumps((command, *args)),
                                         what, time, calls))

    def _hung(self, what: str, time: float | None, limit: float) -> errors.FmuError:
        self.process.kill()
        self.process.wait()
        self.conn.close()
        scratch.remove_owned_by(self.process.pid)
        at = f" at t={time:.6g} s" if time is not None else ""
        exc = errors.FmuError(f"did not return from {what}{at} within {limit:g} s "
                              f"({self.timeout_source}); its worker process was stopped",
                              fmu=self.fmu_name)
        exc.function, exc.time = what, time
        return exc

    def _crashed(self, what: str, time: float | None) -> errors.FmuError:
        try:
            code = self.process.wait(EXIT_TIMEOUT)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
            code = None
        self.conn.close()
        scratch.remove_owned_by(self.process.pid)
        at = f" at t={time:.6g} s" if time is not None else ""
        problem = self.log.recent_problems()
        exc = errors.FmuError(
            f"{_how_it_ended(code)} during {what}{at} (in its worker process, pid "
            f"{self.process.pid}; this process is unaffected)"
            + (f"; the FMU last logged: {problem}" if problem else ""), fmu=self.fmu_name)
        exc.function, exc.time = what, time
        return exc

    def close(self) -> None:
        """Ask the worker to free its plant and quit; kill it if it does not (idempotent)."""
        if not self.conn.closed:
            try:
                self.conn.send_bytes(proto.CONTROL + pickle.dumps(("quit",)))
            except OSError:
                pass
            self.conn.close()
        try:
            self.process.wait(EXIT_TIMEOUT)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        scratch.remove_owned_by(self.process.pid)


class IsolatedPlant:
    """A plant (Co-Simulation or Model Exchange) whose FMU runs in a :class:`Worker`.

    Parameters are those of :func:`cosim.fmu.open_plant`, with the interface already
    chosen; ``worker`` lets a caller reuse one worker for several plants in turn (it is then
    not stopped by :meth:`close`).
    """

    def __init__(self, info: FmuInfo, inputs, outputs, parameters=None, *,
                 start_time: float = 0.0, log: MessageLog | None = None,
                 interface: str = "CoSimulation", worker: Worker | None = None,
                 timeout: float = DEFAULT_TIMEOUT):
        self.info, self.interface, self.time = info, interface, start_time
        self.worker = worker or Worker(info.name, log, timeout=timeout)
        self.log = self.worker.log
        self._own, self._fresh = worker is None, False
        prefix = "fmi3" if info.fmi_version.startswith("3") else "fmi2"
        self._read_what = f"{prefix}GetFloat64" if prefix == "fmi3" else "fmi2GetReal"
        self._step_what = (f"{prefix}DoStep" if interface == "CoSimulation" else
                           f"the Model Exchange step ({prefix}SetContinuousStates, "
                           f"{prefix}GetDerivatives)")
        spec = {"info": info, "inputs": list(inputs), "outputs": list(outputs),
                "parameters": dict(parameters or {}), "start_time": start_time,
                "interface": interface}
        try:
            n_u, n_y = self.worker.control("open", spec, time=start_time,
                                           what=f"{prefix}Instantiate or initialisation")
        except BaseException:
            self._stop()
            raise
        self.u, self.y = np.zeros(n_u), np.zeros(n_y)

    def read(self) -> None:
        """Fill ``y`` (free right after a step: the step's reply carried it)."""
        if self._fresh:
            self._fresh = False
            return
        self.y[:] = np.frombuffer(self.worker.request(proto.READ, self._read_what, self.time))

    def write(self) -> None:
        """Nothing to do here: ``u`` travels with the next step."""

    def step(self, t: float, h: float) -> None:
        """Write ``u``, step from ``t`` by ``h`` and read ``y``, in one round trip."""
        message = proto.STEP + proto.STEP_HEADER.pack(t, h) + self.u.tobytes()
        self.y[:] = np.frombuffer(self.worker.request(message, self._step_what, t))
        self._fresh = True
        self.time = t + h

    def bench(self, steps: int, h: float) -> dict:
        """``steps`` steps from the current time with the current ``u``, timed in the worker."""
        self.worker.control("inputs", self.u.tolist(), what="setting inputs", time=self.time)
        result = self.worker.control("bench", steps, self.time, h, time=None, calls=steps,
                                     what=f"{self._step_what}, in a timed run of {steps} steps "
                                          f"from t={self.time:.6g} s")
        self.time += steps * h
        self.y[:] = result["y"]
        self._fresh = True
        return result

    def restart(self, start_time: float = 0.0) -> None:
        """Free the instance, instantiate and initialise a new one from the same binary."""
        prefix = "fmi3" if self.info.fmi_version.startswith("3") else "fmi2"
        self.worker.control("restart", start_time, time=start_time,
                            what=f"{prefix}FreeInstance, {prefix}Instantiate or initialisation")
        self.time, self._fresh = start_time, False

    def _stop(self) -> None:
        if self._own:
            self.worker.close()

    def close(self) -> None:
        """Free the plant; stop the worker if this plant started it (idempotent)."""
        if self._own:
            self.worker.close()
        elif self.worker.alive:
            self.worker.control("close", what="fmi2FreeInstance/fmi3FreeInstance")

    def __enter__(self) -> "IsolatedPlant":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
