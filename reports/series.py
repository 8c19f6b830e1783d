"""Reading a run's time series for a report: only the columns asked for, part by part.

A run can hold 720,000 rows; a figure needs a few thousand points. :func:`decimated` keeps,
in each bucket of consecutive rows, the rows where a signal is smallest and largest, so
that peaks and divergences survive decimation while no more than one Parquet part is in
memory at once. :func:`full` reads a few columns whole, for measures that need every row.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Callable, Iterator, Mapping

import numpy as np

from robocosim.errors import RunFolderError

#: A derived signal: named columns of one part -> one array of the same length.
Derivation = Callable[[Mapping[str, np.ndarray]], np.ndarray]


def part_files(folder: Path) -> list[Path]:
    """The time-series part files of a run folder, in recording order."""
    parts = sorted((Path(folder) / "timeseries").glob("part-*.parquet"))
    if not parts:
        raise RunFolderError(f"{Path(folder) / 'timeseries'}: no recorded data "
                             f"(expected part-NNNNNN.parquet files)")
    return parts


def _columns_of(path: Path) -> list[str]:
    import pyarrow.parquet as pq

    return pq.ParquetFile(path).schema_arrow.names


def available_columns(folder: Path) -> list[str]:
    """Column names of the recorded time series."""
    return _columns_of(part_files(folder)[0])


def row_count(folder: Path) -> int:
    """Rows recorded, from the parts' metadata (no data is read)."""
    import pyarrow.parquet as pq

    return sum(pq.ParquetFile(p).metadata.num_rows for p in part_files(folder))


def iter_parts(folder: Path, columns: list[str]) -> Iterator[dict[str, np.ndarray]]:
    """Yield ``{column: float array}`` for each part, reading only ``columns``."""
    import pyarrow.parquet as pq

    for path in part_files(folder):
        try:
            table = pq.read_table(path, columns=columns)
        except (OSError, ValueError, KeyError) as exc:
            raise RunFolderError(f"{path}: unreadable time-series part ({exc})") from None
        yield {name: table.column(name).to_numpy().astype(float) for name in columns}


def full(folder: Path, columns: list[str]) -> dict[str, np.ndarray]:
    """Every row of ``columns``, concatenated over the parts."""
    chunks = list(iter_parts(folder, columns))
    return {name: np.concatenate([c[name] for c in chunks]) for name in columns}


def extreme_rows(values: np.ndarray, size: int) -> np.ndarray:
    """Indices of the smallest and largest finite value in each bucket of ``size`` rows.

    Buckets with no finite value contribute nothing; the result is sorted and unique.
    """
    n = values.size
    if size <= 1:
        return np.flatnonzero(np.isfinite(values))
    buckets = math.ceil(n / size)
    padded = np.full(buckets * size, np.nan)
    padded[:n] = values
    grid = padded.reshape(buckets, size)
    finite = np.isfinite(grid)
    offsets = np.arange(buckets) * size
    lo = np.where(finite, grid, np.inf).argmin(axis=1) + offsets
    hi = np.where(finite, grid, -np.inf).argmax(axis=1) + offsets
    keep = finite.any(axis=1)
    return np.unique(np.concatenate([lo[keep], hi[keep]]))


def decimated(folder: Path, signals: Mapping[str, Derivation], columns: list[str],
              max_points: int = 2000) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Each derived signal as ``(t, y)`` with at most about ``max_points`` points.

    Parameters
    ----------
    folder : Path
        The run folder.
    signals : mapping of name -> Derivation
        What to compute from each part's columns (e.g. ``|dx|`` from ``dx1, dx2``).
    columns : list of str
        The recorded columns the derivations use (``t`` is always read).
    max_points : int
        Point budget per signal: two points (minimum and maximum) per bucket, plus the first
        and last row of each part (where a trace starts, and where a run stopped).
    """
    wanted = list(dict.fromkeys(["t", *columns]))
    size = max(1, math.ceil(row_count(folder) / max(1, max_points // 2)))
    pieces: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {name: [] for name in signals}
    for part in iter_parts(folder, wanted):
        for name, derive in signals.items():
            y = np.asarray(derive(part), dtype=float)
            ends = np.array([0, y.size - 1])
            rows = np.union1d(extreme_rows(y, size), ends[np.isfinite(y[ends])])
            pieces[name].append((part["t"][rows], y[rows]))
    return {name: (np.concatenate([p[0] for p in chunks]), np.concatenate([p[1] for p in chunks]))
            for name, chunks in pieces.items()}
