"""What a sweep folder says, grouped: per base and grid point, the outcome counts and the
distribution of the maximum tracking error over the error window.

The error statistics are over the members that ended ``ok``; a diverged or failed member has
no error over the window and is counted apart, never dropped silently.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from robocosim.errors import RunFolderError
from robocosim.runfolder import read_json

STATUSES = ("ok", "diverged", "failed")


@dataclass(frozen=True)
class Group:
    """The members of one base at one grid point (``point`` is empty for the whole base)."""

    base: str
    law: str
    point: tuple[tuple[str, str], ...]     # (grid key, value label), in grid order
    values: tuple                          # the grid values themselves (None if not scalar)
    counts: dict[str, int]
    errors_m: np.ndarray                   # max |x - x_d| over the window of the ok members
    members: tuple[int, ...]               # their indices

    @property
    def n(self) -> int:
        return sum(self.counts.values())

    @property
    def not_ok_fraction(self) -> float:
        return (self.n - self.counts["ok"]) / self.n if self.n else float("nan")

    def quantile(self, q: float) -> float | None:
        """The ``q`` quantile (numpy's linear interpolation) of ``errors_m``; None if empty."""
        return float(np.quantile(self.errors_m, q)) if self.errors_m.size else None


def read_folder(folder: str | Path):
    """``(sweep.json, results table)`` of a sweep folder.

    Raises
    ------
    RunFolderError
        ``folder`` is not a sweep folder or its table is missing.
    """
    import pandas as pd

    folder = Path(folder)
    meta = read_json(folder / "sweep.json")
    path = folder / "results.parquet"
    if not path.is_file():
        raise RunFolderError(f"{path}: missing (has the sweep in {folder} run?)")
    return meta, pd.read_parquet(path)


def label(value) -> str:
    """A grid value as text: numbers with up to 6 significant digits."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value if isinstance(value, str) else json.dumps(value)
    return f"{value:.6g}"


def groups(meta: dict, table, by_grid: bool = True) -> list[Group]:
    """Groups in member order: per base, and per grid point when ``by_grid``."""
    keys = list(meta["grid_keys"]) if by_grid else []
    members = {m["index"]: m for m in meta["members"]}
    found: dict[tuple, list] = {}
    for row in table.itertuples(index=False):
        m = members[row.index]
        values = tuple(m["varied"][k] for k in keys)
        found.setdefault((m["label"], json.dumps(values)), []).append((row, m, values))
    out = []
    for (base, _), items in found.items():
        rows = [r for r, _, _ in items]
        values = items[0][2]
        counts = {s: sum(1 for r in rows if r.status == s) for s in STATUSES}
        errors = np.array([r.max_err_m for r in rows if r.status == "ok"
                           and r.max_err_m is not None and np.isfinite(r.max_err_m)])
        scalar = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
        out.append(Group(base, items[0][1]["law"],
                         tuple((k, label(v)) for k, v in zip(keys, values)),
                         values if scalar else tuple(None for _ in values), counts, errors,
                         tuple(r.index for r in rows)))
    return out


def _mm(value) -> str:
    return "-" if value is None else f"{1e3 * value:.2f}"


def text_table(gs: list[Group]) -> str:
    """An aligned plain-text table of groups (what ``robocosim sweep`` prints)."""
    keys = [k for k, _ in gs[0].point] if gs else []
    header = ["base", *keys, "n", "ok", "diverged", "failed", "max err [mm]: median", "p90",
              "max"]
    rows = [header]
    for g in gs:
        rows.append([g.base, *(v for _, v in g.point), str(g.n), str(g.counts["ok"]),
                     str(g.counts["diverged"]), str(g.counts["failed"]),
                     _mm(g.quantile(0.5)), _mm(g.quantile(0.9)), _mm(g.quantile(1.0))])
    widths = [max(len(r[i]) for r in rows) for i in range(len(header))]
    lines = ["  ".join(c.ljust(w) if i == 0 else c.rjust(w)
                       for i, (c, w) in enumerate(zip(r, widths))) for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)
