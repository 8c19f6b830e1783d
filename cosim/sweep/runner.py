"""Running a sweep: one run folder per member, an aggregate table, resumable.

    OUT/
      sweep.toml          the sweep file as given
      sweep.json          the sweep's name, source, record mode and every member (id, base,
                          overrides)
      runs/<member id>/   one run folder per member, as ``robocosim run`` writes it (not with
                          record = "summary": cosim.sweep.summary)
      results.parquet     one row per member: index, member, base, law, the varied values
      results.csv         (a vector key ``initial.q`` as ``initial.q[0]``, ``initial.q[1]``),
                          status, message, the metrics (cosim.master.metrics; the error window
                          as window_t0_s, window_t1_s), folder, reused (cosim.sweep.rows);
                          with record = "summary", base_sha256 too

A member is finished when its run folder's metrics.json has a final status (ok, diverged,
failed) and its scenario.toml is the member's scenario; a rerun into the same OUT skips it
(``reused`` is true) and runs the others ("incomplete" ones were killed: they run again). A
member whose scenario is invalid, or whose run fails, is a row with status ``failed`` and the
message; it never stops the sweep.
"""

from __future__ import annotations

import contextlib
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

from cosim import scenario as scenarios
from cosim.sweep import Member, Sweep, summary
from cosim.sweep.definition import RECORDS
from cosim.sweep.cluster import Cluster, Watch, client_for, lost_message
from cosim.sweep.rows import FINAL, ONE_AT_A_TIME, table_row, write_table
from robocosim import runfolder
from robocosim.errors import RobocosimError, RunFolderError, SweepError

MARKER = "sweep.json"
TABLE_SECONDS = 2.0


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
    with ONE_AT_A_TIME:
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


def check_folder(out: str | Path) -> Path:
    """``out`` as an absolute path, if it is absent, empty or a sweep folder (nothing is
    written); a non-empty folder of anything else is refused."""
    out = Path(out).resolve()
    if out.exists() and (not out.is_dir() or (any(out.iterdir())
                                              and not (out / MARKER).is_file())):
        raise SweepError(f"{out}: exists and is not a sweep folder; refusing to write into "
                         f"it (choose another --out)")
    return out


def write_definition(sweep: Sweep, folder: Path, record: str = "folders") -> None:
    """sweep.toml, sweep.json and (with record = "folders") runs/ in ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    if record == "folders":
        (folder / "runs").mkdir(exist_ok=True)
    (folder / "sweep.toml").write_text(sweep.text, encoding="utf-8")
    runfolder.write_json(folder / MARKER, {
        "robocosim_sweep": 1, "name": sweep.name, "description": sweep.description,
        "source": sweep.source, "record": record, "seed": sweep.seed,
        "grid_keys": list(sweep.grid_keys),
        "random_keys": list(sweep.random_keys), "updated_utc": runfolder.utc_now(),
        "members": [m.to_dict() for m in sweep.members]})


def _serial(tasks):
    for task in tasks:
        yield task, run_member(task)


def _on_dask(client, tasks):
    from distributed import as_completed

    futures = client.map(run_member, tasks, pure=False)
    by_key = {f.key: t for f, t in zip(futures, tasks)}
    try:
        with Watch(client, lambda: futures) as watch:
            for future in as_completed(futures):
                try:
                    outcome = future.result()
                except Exception as exc:  # noqa: BLE001 - a lost worker fails its member only
                    outcome = {"status": "failed", "metrics": None,
                               "message": watch.message if watch.fired else lost_message(exc)}
                yield by_key[future.key], outcome
    finally:
        client.cancel(futures)


def run_sweep(sweep: Sweep, out: str | Path, cluster: Cluster = Cluster(), *,
              progress: bool = True, after_run=None, record: str | None = None
              ) -> SweepResult:
    """Run every unfinished member of ``sweep`` into ``out`` and write the table; with
    ``after_run`` (a picklable function of a run folder's path, e.g. the reports' run-report
    writer) is called in the worker on each member's folder once it has run. ``record``
    ("folders" or "summary", :data:`cosim.sweep.definition.RECORDS`) overrides the sweep
    file's; "summary" is :mod:`cosim.sweep.summary`.

    Raises only for bad input before anything is written (an unusable ``out`` or
    ``record``, a bundled FMU that cannot be built, a cluster that cannot be reached or
    started).
    """
    from fmus.bundled import ensure_bundled

    record = sweep.record if record is None else record
    if record not in RECORDS:
        raise SweepError(f"record: unknown {record!r}; expected one of "
                         + ", ".join(f'"{r}"' for r in RECORDS))
    if record == "summary" and after_run is not None:
        raise SweepError('--run-reports: a report per member needs its run folder; expected '
                         'record = "folders" (record = "summary" writes no member folder)')
    folder = check_folder(out)
    if record == "summary":
        return _run_summary(sweep, folder, cluster, progress)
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


def _run_summary(sweep: Sweep, folder: Path, cluster: Cluster, progress: bool) -> SweepResult:
    """record = "summary" (:mod:`cosim.sweep.summary`): rows only, in parts, resumable."""
    from fmus.bundled import ensure_bundled

    for version in sorted(summary.fmi_versions(sweep)):   # built once, before the workers
        ensure_bundled(version)
    hashes = summary.base_hashes(sweep)
    parts = summary.Parts(folder)
    where = summary.finished(sweep, folder, hashes, parts)
    members = [m for m in sweep.members if where[m.index] < 0]
    with client_for(cluster, len(members)) as client:
        write_definition(sweep, folder, record="summary")
        reused = summary.keep(sweep, folder, where, parts)
        workers = _workers(cluster, client, len(members))
        bar = _bar(sweep, len(sweep.members), reused, progress)
        try:
            timings = summary.collect(sweep, folder, client, workers, hashes, members, parts,
                                      bar)
        finally:
            bar.close()
            table = parts.assemble(folder, sweep.members)
    return SweepResult(folder, table, len(members), reused,
                       [(float(s), bool(first)) for s, first in timings])


def _workers(cluster: Cluster, client, tasks: int) -> int:
    """How many processes run the members: the local cluster's, or the given cluster's."""
    if client is None or (cluster.client is None and not cluster.scheduler):
        return cluster.local_workers(tasks)
    return max(1, len(client.nthreads()))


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
