"""``record = "summary"``: each member leaves its row of the table alone, for sweeps of 10^5.

Each member runs on its worker with :func:`cosim.master.loop.run_metrics` (the loop and the
metrics of a normal run, no run folder), and only its row travels back. Members go in batches
of consecutive members (:func:`batch_size`: large while many are left, smaller towards the
end), at most :data:`WINDOW` batches per worker in flight, so that neither the futures nor
the rows of the whole sweep are ever held. Rows are written as they come, every
:data:`CHUNK_ROWS` rows or :data:`PART_SECONDS`, as ``OUT/results/part-NNNNNN.parquet``
(complete files only); at the end the parts become results.parquet and results.csv, sorted
by index, and are removed. A batch lost with its worker (a crash of the FMU's binary) is
tried again one member per task, so that only the member that crashes fails. The members of
a batch share what they read (:func:`run_batch`).

Resuming: a row of an earlier run into the same OUT (results.parquet, or parts left by a
killed run) is reused when it comes from a run (its ``rows`` is set), its member id (index,
base and overrides) is this sweep's, and its ``base_sha256`` is the SHA-256 of this sweep's
base scenario with [set], resolved (``scenario.to_toml()``): the check of a run folder's
scenario.toml in "folders" mode, made per base instead of per member. Others run again.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import time
from collections import deque
from pathlib import Path

import numpy as np

from cosim import scenario as scenarios
from cosim.sweep.cluster import Watch, lost_message
from cosim.sweep.definition import Member, Sweep
from cosim.sweep.rows import FINAL, ONE_AT_A_TIME, frame, table_row, write_table
from robocosim.errors import RobocosimError

PARTS = "results"
#: Rows per part file at most, and the longest wait between two part files (s).
CHUNK_ROWS = 5000
PART_SECONDS = 10.0
#: Batches in flight per worker; the most members in one batch; and the share of the
#: members left that one batch takes at most, per worker (1 / SHARE).
WINDOW = 4
BATCH_MAX = 64
SHARE = 4
#: Columns read from an earlier table to decide what it finished.
KEY_COLUMNS = ["index", "member", "base_sha256", "status", "rows"]


# -- the members' bases ----------------------------------------------------------------------

def base_hashes(sweep: Sweep) -> dict[str, str]:
    """For each base of ``sweep``, the SHA-256 of its scenario with [set], resolved."""
    out = {}
    for m in sweep.members:
        if m.base not in out:
            fixed = {k: v for k, v in m.overrides.items() if k not in m.varied}
            text = scenarios.load(m.base, fixed).to_toml()
            out[m.base] = hashlib.sha256(text.encode("utf-8")).hexdigest()
    return out


def fmi_versions(sweep: Sweep) -> set[str]:
    """The FMI versions of the bundled FMU that the members use (to build it once before any
    worker needs it), without loading every member's scenario."""
    plant_keys = ("plant.fmu", "plant.fmi_version")
    seen, versions = set(), set()
    for m in sweep.members:
        key = (m.base, *(repr(m.overrides.get(k)) for k in plant_keys))
        if key in seen:
            continue
        seen.add(key)
        try:
            sc = scenarios.load(m.base, {k: m.overrides[k] for k in plant_keys
                                         if k in m.overrides})
        except RobocosimError:
            continue                  # the member fails on its own, with the message
        if sc.fmu_path() is None:
            versions.add(sc.plant["fmi_version"])
    return versions


# -- on the worker ---------------------------------------------------------------------------

def run_batch(batch: dict) -> list[dict]:
    """Run the batch's members in this process, one after the other; never raises.

    ``batch`` has ``members`` (:class:`~cosim.sweep.definition.Member`) and ``base_sha256``
    (by base); each result has the ``row``, ``task_s`` (seconds for the member), ``pid`` and
    ``ran`` (whether the run started). The members share one
    :func:`cosim.fmu.reuse.scope`: an FMU is read and checked once per content, and the
    bundled one (any FMU robocosim built) unpacked once, not once per member.
    """
    from cosim.fmu import reuse

    out = []
    with ONE_AT_A_TIME, reuse.scope():
        for member in batch["members"]:
            t0 = time.perf_counter()
            outcome = _outcome(member)
            row = table_row(member, outcome, None)
            row["base_sha256"] = batch["base_sha256"][member.base]
            out.append({"row": row, "task_s": time.perf_counter() - t0, "pid": os.getpid(),
                        "ran": outcome["metrics"] is not None})
    return out


def _outcome(member: Member) -> dict:
    try:
        from cosim.master.loop import run_metrics

        metrics = run_metrics(scenarios.load(member.base, member.overrides))
        return {"status": metrics["status"], "message": metrics.get("message"),
                "metrics": metrics}
    except RobocosimError as exc:
        return {"status": "failed", "message": str(exc), "metrics": None}
    except Exception as exc:  # noqa: BLE001 - a member's crash must not stop the sweep
        return {"status": "failed", "message": f"{type(exc).__name__}: {exc}",
                "metrics": None}


# -- the part files --------------------------------------------------------------------------

class Parts:
    """``OUT/results/part-NNNNNN.parquet``: the rows written so far, one file per chunk."""

    def __init__(self, folder: Path):
        self.folder = folder / PARTS
        self.old = sorted(self.folder.glob("part-*.parquet")) if self.folder.is_dir() else []
        self.next = 1 + max((int(p.stem.split("-")[1]) for p in self.old), default=-1)

    def write(self, rows) -> None:
        """One part file of ``rows`` (row dicts or a DataFrame; written under a hidden name,
        then renamed)."""
        if len(rows) == 0:
            return
        self.folder.mkdir(parents=True, exist_ok=True)
        final = self.folder / f"part-{self.next:06d}.parquet"
        hidden = self.folder / f".{final.name}.tmp"
        frame(rows).to_parquet(hidden, index=False)
        hidden.replace(final)
        self.next += 1

    def assemble(self, folder: Path, members: tuple[Member, ...]):
        """results.parquet and results.csv from the parts (sorted by index, the table's
        columns in a fixed order), then the parts removed; the DataFrame."""
        import pandas as pd

        parts = sorted(self.folder.glob("part-*.parquet")) if self.folder.is_dir() else []
        frames = [pd.read_parquet(p) for p in parts]
        table = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(
            columns=["index", "member", "base", "law", "status", "message"])
        del frames
        table = table.drop_duplicates("index", keep="last").infer_objects()
        table = table[_column_order(table.columns, members)]
        out = write_table(folder, table)
        for p in parts:
            p.unlink()
        with contextlib.suppress(OSError):
            self.folder.rmdir()
        return out


def _column_order(columns, members) -> list[str]:
    """index, member, base, law, the varied columns (in member order), status, message, the
    metrics, then the rest as they came, base_sha256 last."""
    varied: dict[str, None] = {}
    for m in members:
        for key in m.varied:
            varied[key] = None
    head = ["index", "member", "base", "law"]
    flat = [c for key in varied for c in columns
            if c == key or (c.startswith(key + "[") and c.endswith("]"))]
    first = head + list(dict.fromkeys(flat)) + ["status", "message"]
    rest = [c for c in columns if c not in first and c != "base_sha256"]
    tail = ["base_sha256"] if "base_sha256" in columns else []
    return [c for c in first if c in columns] + rest + tail


# -- what an earlier run finished --------------------------------------------------------

def _sources(folder: Path, parts: Parts) -> list[Path]:
    """An earlier run's tables, newest first: its parts, then results.parquet."""
    table = folder / "results.parquet"
    return [*reversed(parts.old), *([table] if table.is_file() else [])]


def finished(sweep: Sweep, folder: Path, hashes: dict[str, str], parts: Parts) -> np.ndarray:
    """For each member, the number of the source (:func:`_sources`) holding its reusable
    row (see the module docstring), or -1."""
    import pyarrow.parquet as pq

    ids = np.array([m.id for m in sweep.members], dtype=object)
    wanted = np.array([hashes[m.base] for m in sweep.members], dtype=object)
    where = np.full(len(sweep.members), -1)
    for number, path in enumerate(_sources(folder, parts)):
        try:
            names = pq.read_schema(path).names
            if any(c not in names for c in KEY_COLUMNS):
                continue                  # a "folders" table: no base_sha256 to check
            keys = pq.read_table(path, columns=KEY_COLUMNS).to_pandas()
        except (OSError, ValueError):
            continue                      # unreadable: its members run again
        index = keys["index"].to_numpy()
        inside = (index >= 0) & (index < len(ids))
        keys, index = keys[inside], index[inside]
        good = (keys["status"].isin(FINAL) & keys["rows"].notna()).to_numpy() \
            & (keys["member"].to_numpy() == ids[index]) \
            & (keys["base_sha256"].to_numpy() == wanted[index])
        take = index[good & (where[index] < 0)]
        where[take] = number
    return where


def keep(sweep: Sweep, folder: Path, where: np.ndarray, parts: Parts) -> int:
    """Copy the reusable rows of the earlier tables into new parts (``reused`` true), one
    chunk at a time, then remove the earlier tables; the number of rows kept."""
    import pyarrow.parquet as pq

    sources = _sources(folder, parts)
    kept = 0
    for number, path in enumerate(sources):
        if not (where == number).any():
            continue
        for batch in pq.ParquetFile(path).iter_batches(batch_size=CHUNK_ROWS):
            chunk = batch.to_pandas()
            index = chunk["index"].to_numpy()
            inside = (index >= 0) & (index < len(where))
            mine = np.zeros(len(chunk), dtype=bool)
            mine[inside] = where[index[inside]] == number
            chunk = chunk[mine].drop_duplicates("index", keep="last")
            if len(chunk):
                chunk["reused"] = True
                parts.write(chunk)
                kept += len(chunk)
    for path in sources:
        path.unlink()
    (folder / "results.csv").unlink(missing_ok=True)
    parts.old = []
    return kept


# -- running ---------------------------------------------------------------------------------

def batch_size(left: int, workers: int) -> int:
    """Members in the next batch, of ``left`` still to send: at most :data:`BATCH_MAX`, so
    that Dask's cost per task and each batch's first reading of its FMU are small beside its
    members (a 5 ms x 2 s member takes some 30 ms), and at most 1 / (:data:`SHARE` x
    ``workers``) of those left, so that batches shrink towards the end of the sweep, every
    worker stays busy until its last member, and a lost batch costs little."""
    return max(1, min(BATCH_MAX, left // (SHARE * max(1, workers))))


def _batches(members: list[Member], workers: int, hashes: dict[str, str]):
    start = 0
    while start < len(members):
        size = batch_size(len(members) - start, workers)
        yield {"members": members[start:start + size], "base_sha256": hashes}
        start += size


def _serial(batches):
    for batch in batches:
        yield run_batch(batch)


def _on_dask(client, batches, window: int):
    """The results of ``batches`` as they finish, with at most ``window`` in flight; a lost
    batch of several members is tried again one member per task."""
    from distributed import as_completed

    pending: dict[str, tuple] = {}          # key -> (future, batch)
    again: deque[dict] = deque()
    done = as_completed()

    def submit() -> bool:
        batch = again.popleft() if again else next(batches, None)
        if batch is None:
            return False
        future = client.submit(run_batch, batch, pure=False)
        pending[future.key] = (future, batch)
        done.add(future)
        return True

    def fill() -> None:
        while len(pending) < window and submit():
            pass

    try:
        with Watch(client, lambda: [f for f, _ in tuple(pending.values())]) as watch:
            fill()
            for future in done:
                _, batch = pending.pop(future.key)
                try:
                    results = future.result()
                except Exception as exc:  # noqa: BLE001 - a lost worker fails its member only
                    if watch.fired:
                        results = [_lost({**batch, "members": [m]}, exc, watch.message)
                                   for m in batch["members"]]
                    elif len(batch["members"]) > 1:
                        again.extend({**batch, "members": [m]} for m in batch["members"])
                        results = []
                    else:
                        results = [_lost(batch, exc)]
                del future
                if not watch.fired:
                    fill()
                yield results
            if watch.fired:          # the batches never handed to the cluster
                for batch in (*again, *batches):
                    yield [_lost({**batch, "members": [m]}, None, watch.message)
                           for m in batch["members"]]
    finally:
        if pending:
            client.cancel([f for f, _ in pending.values()])


def _lost(batch: dict, exc: Exception | None, message: str | None = None) -> dict:
    member = batch["members"][0]
    row = table_row(member, {"status": "failed", "metrics": None,
                             "message": message or lost_message(exc)}, None)
    row["base_sha256"] = batch["base_sha256"][member.base]
    return {"row": row, "ran": False}


def collect(sweep: Sweep, folder: Path, client, workers: int, hashes: dict[str, str],
            members: list[Member], parts: Parts, bar):
    """Run ``members`` (in batches, on ``client`` or in this process when it is None),
    writing their rows as parts; the (seconds, first of its process) of each member that
    ran, as an (n, 2) array."""
    batches = _batches(members, workers, hashes)
    source = _serial(batches) if client is None else _on_dask(client, batches,
                                                             WINDOW * max(1, workers))
    timings = np.empty((len(members), 2))
    n, pids, rows, last = 0, set(), [], time.monotonic()
    with contextlib.closing(source) as results:
        try:
            for batch in results:
                for result in batch:
                    rows.append(result["row"])
                    if result["ran"]:
                        timings[n] = result["task_s"], result["pid"] not in pids
                        pids.add(result["pid"])
                        n += 1
                bar.update(len(batch))
                if len(rows) >= CHUNK_ROWS or time.monotonic() - last > PART_SECONDS:
                    parts.write(rows)
                    rows, last = [], time.monotonic()
        finally:
            parts.write(rows)
    return timings[:n]
