"""A watcher for runs whose FMU is loaded in robocosim's own process (plant.isolate false).

When such an FMU's binary kills the process (a segmentation fault, an abort), nothing in
the process runs any more: no ``finally``, no message. So the first such run of a process
starts a small watcher process (``python -m cosim.master.watch``) that holds the read end
of a pipe; the master writes a line when a run begins (its folder, scenario and FMU), when
the folder holds the run's files, after each flush of rows (their count and the last
time), and when the FMU is unloaded. While a run goes,
Python's faulthandler (when no one else uses it) writes its report of a fatal signal into
the same pipe. When the pipe closes, or the watcher's parent changes, with a run still
open, the process is gone: the watcher

- prints one line on its stderr, the process's own: what happened, where the rows are, and
  how to isolate the FMU;
- records it in the run's metrics.json and manifest.json (status ``incomplete``,
  ``stopped_at_s``: the last row on disk);
- removes the dead process's extraction folders (:mod:`cosim.fmu.scratch`).
"""

from __future__ import annotations

import faulthandler
import json
import os
import select
import subprocess
import sys
import threading
from pathlib import Path

#: Python's faulthandler names the fatal signals so.
SIGNALS = {"Segmentation fault": "SIGSEGV", "Aborted": "SIGABRT", "Bus error": "SIGBUS",
           "Floating point exception": "SIGFPE", "Illegal instruction": "SIGILL"}
POLL_SECONDS = 0.5


class Watcher:
    """The master's end: one watcher process per process, started on first use."""

    _lock = threading.Lock()
    _current: "Watcher | None" = None

    def __init__(self):
        read, self._fd = os.pipe()
        self.pid = os.getpid()
        package_root = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH"))
                                            if p)
        self.process = subprocess.Popen(
            [sys.executable, "-m", "cosim.master.watch", str(read), str(self.pid)],
            pass_fds=(read,), stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, env=env)
        os.close(read)
        self._file = os.fdopen(self._fd, "w", buffering=1, encoding="utf-8")
        self._open, self._faults = 0, False

    @classmethod
    def get(cls) -> "Watcher":
        with cls._lock:
            if cls._current is None or cls._current.pid != os.getpid():
                cls._current = Watcher()
            return cls._current

    def _send(self, *fields) -> None:
        try:
            os.write(self._fd, (" ".join(fields) + "\n").encode("utf-8"))
        except OSError:
            pass

    def begin(self, run_id: str, folder: Path, scenario: str, fmu: str) -> None:
        """A run with ``fmu`` loaded in this process starts writing ``folder``."""
        with self._lock:
            self._open += 1
            if self._open == 1 and not faulthandler.is_enabled():
                faulthandler.enable(file=self._file, all_threads=False)
                self._faults = True
        self._send("begin", run_id, json.dumps({"folder": str(folder), "scenario": scenario,
                                                "fmu": fmu}))

    def started(self, run_id: str) -> None:
        """The run's folder now holds this run's files (the watcher may write into them)."""
        self._send("started", run_id)

    def rows(self, run_id: str, count: int, t_last: float) -> None:
        self._send("rows", run_id, str(count), repr(float(t_last)))

    def end(self, run_id: str) -> None:
        self._send("end", run_id)
        with self._lock:
            self._open -= 1
            if self._open == 0 and self._faults:
                faulthandler.disable()
                self._faults = False


class RunWatch:
    """One run's messages to the watcher; does nothing when the FMU is isolated.

    Use as a context manager around the time the FMU is loaded in this process.
    """

    _count = 0

    def __init__(self, active: bool, folder: Path, scenario: str, fmu: str):
        self.watcher = Watcher.get() if active else None
        RunWatch._count += 1
        self.id = f"{os.getpid()}.{RunWatch._count}"
        self.spec = (folder, scenario, fmu)

    def __enter__(self) -> "RunWatch":
        if self.watcher is not None:
            self.watcher.begin(self.id, *self.spec)
        return self

    def started(self) -> None:
        if self.watcher is not None:
            self.watcher.started(self.id)

    def rows(self, count: int, t_last: float) -> None:
        if self.watcher is not None:
            self.watcher.rows(self.id, count, t_last)

    def __exit__(self, *exc) -> None:
        if self.watcher is not None:
            self.watcher.end(self.id)


# -- the watcher process ------------------------------------------------------------------

def _lines(fd: int, parent: int):
    """The lines of the pipe until it closes or the parent is gone."""
    pending = b""
    while True:
        ready, _, _ = select.select([fd], [], [], POLL_SECONDS)
        if not ready:
            if os.getppid() != parent:
                return
            continue
        data = os.read(fd, 65536)
        if not data:
            return
        pending += data
        *complete, pending = pending.split(b"\n")
        for line in complete:
            yield line.decode("utf-8", "replace")


def _died(runs: dict, fault: str | None, parent: int) -> None:
    from cosim.fmu import scratch
    from robocosim import runfolder

    signal_name = next((name for text, name in SIGNALS.items() if fault and text in fault),
                       None)
    how = f"died of {signal_name}" if signal_name else "ended abruptly"
    for run in runs.values():
        kept = (f"rows up to t = {run['t']:.6g} s are in {run['folder']}" if run["rows"] else
                f"no rows were flushed to {run['folder']}")
        message = (f"the robocosim process (pid {parent}) {how} during the run of "
                   f"{run['scenario']}: {run['fmu']} ran in this process (plant.isolate = "
                   f"false), so a crash of its binary ends robocosim; {kept} (status "
                   f"incomplete). Run it isolated, so that a crash ends the run as failed: "
                   f"--isolate, or plant.isolate = true (or \"auto\", the default, for an "
                   f"FMU robocosim did not build)")
        print(f"robocosim: {message}", file=sys.stderr, flush=True)
        if run["started"]:          # else the folder may still hold an earlier run
            _record(runfolder, Path(run["folder"]), message, run)
    scratch.remove_owned_by(parent)


def _record(runfolder, folder: Path, message: str, run: dict) -> None:
    stopped = run["t"] if run["rows"] else None
    for name, extra in (("metrics.json", {"rows": run["rows"]}), (runfolder.MARKER, None)):
        path = folder / name
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        data.update({"status": "incomplete", "stopped_at_s": stopped})
        if extra is not None:
            data.update({"message": message, **extra})
        runfolder.write_json(path, data)


def watch(fd: int, parent: int) -> int:
    runs: dict[str, dict] = {}
    fault = None
    for line in _lines(fd, parent):
        kind, _, rest = line.partition(" ")
        run_id, _, payload = rest.partition(" ")
        if kind == "begin":
            runs[run_id] = {**json.loads(payload), "rows": 0, "t": None, "started": False}
        elif kind == "started" and run_id in runs:
            runs[run_id]["started"] = True
        elif kind == "rows" and run_id in runs:
            count, t_last = payload.split()
            runs[run_id].update(rows=int(count), t=float(t_last))
        elif kind == "end":
            runs.pop(run_id, None)
        elif fault is None and line.startswith("Fatal Python error"):
            fault = line
    if runs:
        _died(runs, fault, parent)
    return 0


if __name__ == "__main__":
    sys.exit(watch(int(sys.argv[1]), int(sys.argv[2])))
