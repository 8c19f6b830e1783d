"""Running a sweep: one run folder per member, an aggregate table, resumable.

    OUT/
      sweep.toml          the sweep file as given
      sweep.json          the sweep's name, source and every member (id, base, overrides)
      runs/<member id>/   one run folder per member, as ``robocosim run`` writes it
      results.parquet     one row per member: index, member, base, law, the varied values
      results.csv         (a vector key ``initial.q`` as ``initial.q[0]``, ``initial.q[1]``),
                          status, message, the metrics (cosim.master.metrics; the error window
                          as window_t0_s, window_t1_s), folder, reused

A member is finished when its run folder's metrics.json has a final status (ok, diverged,
failed) and its scenario.toml is the member's scenario; a rerun into the same OUT skips it
(``reused`` is true) and runs the others ("incomplete" ones were killed: they run again). A
member whose scenario is invalid, or whose run fails, is a row with status ``failed`` and the
message; it never stops the sweep.
"""

from __future__ import annotations

import contextlib
import json
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from cosim import scenario as scenarios
from cosim.sweep import Member, Sweep
from cosim.sweep.cluster import Cluster, client_for
from robocosim import runfolder
from robocosim.errors import RobocosimError, RunFolderError, SweepError

MARKER = "sweep.json"
FINAL = ("ok", "diverged", "failed")
#: Metric columns of the table, in this order; any other scalar metric follows, sorted.
METRIC_COLUMNS = ("stopped_at_s", "diverged_at_s", "max_err_m", "rms_err_m", "final_err_m",
                  "min_abs_det_Jhat", "peak_abs_tau_Nm", "peak_abs_tau_Nm_in_window", "rms_tau_Nm",
                  "peak_abs_qd_cmd_rad_s", "peak_abs_qd_cmd_rad_s_in_window",
                  "rms_qd_cmd_rad_s", "steps", "rows", "step_s", "duration_s", "wall_s")
TABLE_SECONDS = 2.0
#: FMUs are not thread-safe: one member at a time per process, whatever the worker threads.
_ONE_AT_A_TIME = threading.Lock()


@dataclass
class SweepResult:
    """A finished sweep: its folder and table; ``task_s`` holds (seconds, first of its
    process) for each member run now that got as far as a run (imports and kernel loading are
    paid by the first one in each process)."""

    folder: Path
    table: object                     # pandas.DataFrame
    ran: int
    reused: int
    task_s: list[tuple[float, bool]] = field(default_factory=list)

    def counts(self) -> dict[str, int]:
        return {s: int((self.table["status"] == s).sum()) for s in FINAL}


def run_member(task: dict) -> dict:
    """Run one member in this process (a Dask worker's, or the caller's); never raises.

    ``task`` has ``base``, ``overrides`` and ``folder``; the result has ``status``,
    ``message``, ``metrics`` (None if nothing ran), ``task_s`` (seconds in this function)
    and ``pid`` (of the process that ran it).
    """
    with _ONE_AT_A_TIME:
        t0 = time.perf_counter()
        try:
            from cosim import master

            sc = scenarios.load(task["base"], task["overrides"])
            metrics = master.run(sc, task["folder"], progress=False).metrics
            out = {"status": metrics["status"], "message": metrics.get("message"),
                   "metrics": metrics}
            if task.get("after_run") is not None:
                out["message"] = _after_run(task["after_run"], task["folder"], out["message"])
        except RobocosimError as exc:
            out = {"status": "failed", "message": str(exc), "metrics": None}
        except Exception as exc:  # noqa: BLE001 - a member's crash must not stop the sweep
            out = {"status": "failed", "message": f"{type(exc).__name__}: {exc}",
                   "metrics": None}
        return {**out, "task_s": time.perf_counter() - t0, "pid": os.getpid()}


def _after_run(after_run, folder: str, message: str | None) -> str | None:
    """Call ``after_run(folder)`` (the CLI's report writer); a failure of it is said in the
    message (the run itself stands)."""
    try:
        after_run(folder)
    except Exception as exc:  # noqa: BLE001 - the run's result does not depend on its page
        note = f"{getattr(after_run, '__name__', 'after_run')} failed: {type(exc).__name__}: {exc}"
        return f"{message}; {note}" if message else note
    return message


def _finished(folder: Path, sc: scenarios.Scenario) -> dict | None:
    """The metrics of a finished run of exactly ``sc`` in ``folder``, else None."""
    try:
        metrics = runfolder.read_json(folder / "metrics.json")
        text = (folder / "scenario.toml").read_text(encoding="utf-8")
    except (RunFolderError, OSError):
        return None
    if metrics.get("status") not in FINAL or text != sc.to_toml():
        return None
    return metrics


def _plan(sweep: Sweep, runs: Path, after_run=None):
    """Split the members into outcomes known now (invalid, or finished before) and tasks."""
    known, tasks, versions = {}, [], set()
    for m in sweep.members:
        folder = runs / m.id
        try:
            sc = scenarios.load(m.base, m.overrides)
        except RobocosimError as exc:
            known[m.index] = {"status": "failed", "message": str(exc), "metrics": None}
            continue
        metrics = _finished(folder, sc)
        if metrics is not None:
            known[m.index] = {"status": metrics["status"], "message": metrics.get("message"),
                              "metrics": metrics, "reused": True}
            continue
        if sc.fmu_path() is None:
            versions.add(sc.plant["fmi_version"])
        tasks.append({"index": m.index, "base": m.base, "overrides": m.overrides,
                      "folder": str(folder), "after_run": after_run})
    return known, tasks, versions


def _flat(varied: dict) -> dict:
    out = {}
    for key, value in varied.items():
        if isinstance(value, list) and all(isinstance(v, (int, float)) for v in value):
            out.update({f"{key}[{i}]": v for i, v in enumerate(value)})
        elif isinstance(value, (list, dict)):
            out[key] = json.dumps(value)
        else:
            out[key] = value
    return out


def table_row(member: Member, outcome: dict, runs: Path) -> dict:
    """One row of the aggregate table (see the module docstring)."""
    metrics = outcome.get("metrics") or {}
    row = {"index": member.index, "member": member.id, "base": member.label,
           "law": metrics.get("law", member.law), **_flat(member.varied),
           "status": outcome["status"], "message": outcome["message"]}
    row.update({k: metrics.get(k) for k in METRIC_COLUMNS})
    row["window_t0_s"], row["window_t1_s"] = metrics.get("error_window_s") or (None, None)
    extra = sorted(k for k, v in metrics.items() if k not in row and k not in ("scenario",)
                   and (v is None or isinstance(v, (int, float, str))))
    row.update({k: metrics[k] for k in extra})
    row["folder"] = f"runs/{member.id}" if (runs / member.id / "metrics.json").is_file() \
        and outcome.get("metrics") else None
    row["reused"] = bool(outcome.get("reused", False))
    return row


def write_table(folder: Path, rows: list[dict]):
    """results.parquet and results.csv from ``rows`` (sorted by index); the DataFrame."""
    import pandas as pd

    table = pd.DataFrame(sorted(rows, key=lambda r: r["index"]))
    for column in (*METRIC_COLUMNS, "window_t0_s", "window_t1_s"):
        if column in table:
            kind = "Int64" if column in ("steps", "rows") else "float64"
            table[column] = pd.to_numeric(table[column], errors="coerce").astype(kind)
    for column in table.columns[table.dtypes == object]:
        kinds = {type(v) for v in table[column] if v is not None}
        if len(kinds) > 1:
            table[column] = [None if v is None else str(v) for v in table[column]]
    for name, write in (("results.parquet", lambda p: table.to_parquet(p, index=False)),
                        ("results.csv", lambda p: table.to_csv(p, index=False))):
        tmp = folder / f".{name}.tmp"
        write(tmp)
        tmp.replace(folder / name)
    return table


def check_folder(out: str | Path) -> Path:
    """``out`` as an absolute path, if it is absent, empty or a sweep folder (nothing is
    written); a non-empty folder of anything else is refused."""
    out = Path(out).resolve()
    if out.exists() and (not out.is_dir() or (any(out.iterdir())
                                              and not (out / MARKER).is_file())):
        raise SweepError(f"{out}: exists and is not a sweep folder; refusing to write into "
                         f"it (choose another --out)")
    return out


def write_definition(sweep: Sweep, folder: Path) -> None:
    """sweep.toml, sweep.json and runs/ in ``folder``."""
    (folder / "runs").mkdir(parents=True, exist_ok=True)
    (folder / "sweep.toml").write_text(sweep.text, encoding="utf-8")
    runfolder.write_json(folder / MARKER, {
        "robocosim_sweep": 1, "name": sweep.name, "description": sweep.description,
        "source": sweep.source, "seed": sweep.seed, "grid_keys": list(sweep.grid_keys),
        "random_keys": list(sweep.random_keys), "updated_utc": runfolder.utc_now(),
        "members": [m.to_dict() for m in sweep.members]})


def _serial(tasks):
    for task in tasks:
        yield task, run_member(task)


def _lost(exc: Exception) -> str:
    name = type(exc).__name__
    text = f"the Dask task failed: {name}: {exc}"
    if name == "KilledWorker":
        text += ("; the worker process died while running this member (a crash of the FMU's "
                 "binary kills it: plant.isolate = true, or the default auto for an FMU "
                 "robocosim did not build, runs the FMU in a process of its own)")
    return text


def _on_dask(client, tasks):
    from distributed import as_completed

    futures = client.map(run_member, tasks, pure=False)
    by_key = {f.key: t for f, t in zip(futures, tasks)}
    try:
        for future in as_completed(futures):
            try:
                outcome = future.result()
            except Exception as exc:  # noqa: BLE001 - a lost worker fails its member only
                outcome = {"status": "failed", "metrics": None, "message": _lost(exc)}
            yield by_key[future.key], outcome
    finally:
        client.cancel(futures)


def run_sweep(sweep: Sweep, out: str | Path, cluster: Cluster = Cluster(), *,
              progress: bool = True, after_run=None) -> SweepResult:
    """Run every unfinished member of ``sweep`` into ``out`` and write the table; with
    ``after_run`` (a picklable function of a run folder's path, e.g. the reports' run-report
    writer) is called in the worker on each member's folder once it has run.

    Raises only for bad input before anything is written (an unusable ``out``, a bundled FMU
    that cannot be built, a cluster that cannot be reached or started).
    """
    from fmus.bundled import ensure_bundled

    folder = check_folder(out)
    known, tasks, versions = _plan(sweep, folder / "runs", after_run)
    for version in sorted(versions):      # build once here, before any worker needs it
        ensure_bundled(version)
    members = {m.index: m for m in sweep.members}
    with client_for(cluster, len(tasks)) as client:
        write_definition(sweep, folder)
        rows = [table_row(members[i], o, folder / "runs") for i, o in known.items()]
        bar = _bar(sweep, len(sweep.members), len(known), progress)
        try:
            timings = _collect(tasks, client, members, rows, folder, bar)
        finally:
            bar.close()
            table = write_table(folder, rows)
    reused = sum(1 for o in known.values() if o.get("reused"))
    return SweepResult(folder, table, len(tasks), reused, timings)


def _collect(tasks, client, members, rows: list, folder: Path, bar) -> list:
    """Run ``tasks``, appending each row as it completes; the table is rewritten every
    TABLE_SECONDS. Returns the member timings (see :class:`SweepResult`)."""
    timings: list[tuple[float, bool]] = []
    pids: set[int] = set()
    last = time.monotonic()
    source = _serial(tasks) if client is None else _on_dask(client, tasks)
    with contextlib.closing(source) as outcomes:
        for task, outcome in outcomes:
            rows.append(table_row(members[task["index"]], outcome, folder / "runs"))
            if outcome.get("metrics") is not None and "pid" in outcome:
                timings.append((outcome["task_s"], outcome["pid"] not in pids))
                pids.add(outcome["pid"])
            bar.update(1)
            if time.monotonic() - last > TABLE_SECONDS:
                write_table(folder, rows)
                last = time.monotonic()
    return timings


def _bar(sweep: Sweep, total: int, done: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, initial=done, unit="run", desc=sweep.name, disable=not enabled,
                mininterval=0.5, leave=False)
