"""A sweep's aggregate table: one row per member, the same in both record modes.

A row holds index, member, base, law, the varied values (a vector key ``initial.q`` as
``initial.q[0]``, ``initial.q[1]``), status, message, the metrics (cosim.master.metrics; the
error window as window_t0_s, window_t1_s), folder and reused. :func:`write_table` writes
results.parquet and results.csv from rows in any order, sorted by index.
"""

from __future__ import annotations

import json
import threading
from pathlib import Path

from cosim.sweep.definition import Member

FINAL = ("ok", "diverged", "failed")
#: Metric columns of the table, in this order; any other scalar metric follows, sorted.
METRIC_COLUMNS = ("stopped_at_s", "diverged_at_s", "max_err_m", "rms_err_m", "final_err_m",
                  "min_abs_det_Jhat", "peak_abs_tau_Nm", "peak_abs_tau_Nm_in_window", "rms_tau_Nm",
                  "peak_abs_qd_cmd_rad_s", "peak_abs_qd_cmd_rad_s_in_window",
                  "rms_qd_cmd_rad_s", "steps", "rows", "step_s", "duration_s", "wall_s")
#: FMUs are not thread-safe: one member at a time per process, whatever the worker threads.
ONE_AT_A_TIME = threading.Lock()


def flat(varied: dict) -> dict:
    """The varied values as table cells: a vector of numbers one column per entry."""
    out = {}
    for key, value in varied.items():
        if isinstance(value, list) and all(isinstance(v, (int, float)) for v in value):
            out.update({f"{key}[{i}]": v for i, v in enumerate(value)})
        elif isinstance(value, (list, dict)):
            out[key] = json.dumps(value)
        else:
            out[key] = value
    return out


def table_row(member: Member, outcome: dict, runs: Path | None) -> dict:
    """One row of the aggregate table (see the module docstring); ``runs`` is the folder of
    the members' run folders, None when there are none (record = "summary")."""
    metrics = outcome.get("metrics") or {}
    row = {"index": member.index, "member": member.id, "base": member.label,
           "law": metrics.get("law", member.law), **flat(member.varied),
           "status": outcome["status"], "message": outcome["message"]}
    row.update({k: metrics.get(k) for k in METRIC_COLUMNS})
    row["window_t0_s"], row["window_t1_s"] = metrics.get("error_window_s") or (None, None)
    extra = sorted(k for k, v in metrics.items() if k not in row and k not in ("scenario",)
                   and (v is None or isinstance(v, (int, float, str))))
    row.update({k: metrics[k] for k in extra})
    row["folder"] = f"runs/{member.id}" if runs is not None and outcome.get("metrics") \
        and (runs / member.id / "metrics.json").is_file() else None
    row["reused"] = bool(outcome.get("reused", False))
    return row


def frame(rows):
    """``rows`` (a list of row dicts, or a DataFrame of them) as a DataFrame with the
    table's column types: the metrics numeric, a column of mixed kinds as text."""
    import pandas as pd

    table = rows if isinstance(rows, pd.DataFrame) else pd.DataFrame(rows)
    for column in (*METRIC_COLUMNS, "window_t0_s", "window_t1_s"):
        if column in table:
            kind = "Int64" if column in ("steps", "rows") else "float64"
            table[column] = pd.to_numeric(table[column], errors="coerce").astype(kind)
    for column in table.columns[table.dtypes == object]:
        kinds = {type(v) for v in table[column] if v is not None}
        if len(kinds) > 1:
            table[column] = [None if v is None else str(v) for v in table[column]]
    return table


def write_table(folder: Path, rows):
    """results.parquet and results.csv from ``rows`` (row dicts or a DataFrame, sorted by
    index here); the DataFrame."""
    if isinstance(rows, list):
        table = frame(sorted(rows, key=lambda r: r["index"]))
    else:
        table = frame(rows.sort_values("index", kind="stable").reset_index(drop=True))
    for name, write in (("results.parquet", lambda p: table.to_parquet(p, index=False)),
                        ("results.csv", lambda p: table.to_csv(p, index=False))):
        tmp = folder / f".{name}.tmp"
        write(tmp)
        tmp.replace(folder / name)
    return table
