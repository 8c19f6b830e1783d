"""How much a run will write, estimated from its scenario before it starts.

A run records ``steps + 1`` rows of :func:`cosim.master.loop.columns` values; the estimate
counts 8 bytes per value (float64, uncompressed), an upper bound of the Parquet parts the
recorder writes (snappy-compressed, about 0.86 of it for the bundled plant). A run is
refused before anything is written when the estimate exceeds the scenario's
``max_data_bytes``, or the free space of the disk it would be written to.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from cosim.scenario import Scenario
from cosim.scenario.resolve import origin_of
from robocosim.errors import ScenarioError

BYTES_PER_VALUE = 8
_UNITS = ((1e12, "TB"), (1e9, "GB"), (1e6, "MB"), (1e3, "kB"))


def estimate(scenario: Scenario, columns: int) -> tuple[int, int]:
    """(rows, bytes) the run of ``scenario`` would record with ``columns`` columns
    (:func:`cosim.master.loop.columns`)."""
    rows = scenario.steps + 1
    return rows, rows * columns * BYTES_PER_VALUE


def size_text(size: float) -> str:
    """``size`` bytes in decimal units, three significant digits (54.7 kB, 2 GB)."""
    for scale, unit in _UNITS:
        if size >= scale:
            return f"{size / scale:.3g} {unit}"
    return f"{size:.3g} B"


def _existing(folder: Path) -> Path:
    folder = folder.resolve()
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    return folder


def free_space(out: Path) -> int:
    """Free bytes on the disk ``out`` would be written to (its nearest existing folder)."""
    return shutil.disk_usage(_existing(Path(out))).free


def check(scenario: Scenario, out: Path, columns: int) -> None:
    """Refuse the run of ``scenario`` (``columns`` columns) into ``out`` if it is too large
    (see the module).

    Raises
    ------
    ScenarioError
        Over ``max_data_bytes`` (naming the key that set the size, or the file), or over the
        free space of ``out``'s disk.
    """
    rows, size = estimate(scenario, columns)
    limit = scenario.data["max_data_bytes"]
    what = (f"the run would write about {size_text(size)} ({rows} rows of "
            f"{size // (rows * BYTES_PER_VALUE)} columns, {BYTES_PER_VALUE} bytes each)")
    if size > limit:
        where = origin_of(scenario, ("max_data_bytes", "duration", "step"))
        raise ScenarioError(f"{where}: max_data_bytes: {what}; the limit is "
                            f"{size_text(limit)}: shorten duration, lengthen step or raise "
                            f"max_data_bytes")
    folder = _existing(Path(out))
    free = shutil.disk_usage(folder).free
    if size > free:
        raise ScenarioError(f"{scenario.source}: the run would write about {size_text(size)} "
                            f"into {folder}, whose disk has {size_text(free)} free: free "
                            f"space, or write elsewhere with --out")
