"""The run folder: what a run leaves behind, and reading it back.

    RUN/
      scenario.toml      the resolved scenario (every default filled in; rerunnable)
      manifest.json      status and stop time, FMU SHA-256, GUID, FMI version, package
                         versions, platform, scenario hash, the time-series columns
      metrics.json       status, stop time, error and torque metrics (SI units)
      timeseries/        part-NNNNNN.parquet, streamed while the run goes
      fmu.log            what the FMU logged
      report.html        written by reports/ at the end of the run
"""

from __future__ import annotations

import functools
import hashlib
import importlib.metadata
import json
import math
import platform
import shutil
import sys
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from robocosim.errors import RunFolderError

MARKER = "manifest.json"
PACKAGES = ("robocosim", "numpy", "scipy", "numba", "fmpy", "control", "pandas", "pyarrow",
            "dask", "distributed")


def prepare(folder: Path) -> Path:
    """Create ``folder`` for a run: absent, empty, or a previous run folder (replaced)."""
    folder = Path(folder)
    if folder.exists():
        if not folder.is_dir():
            raise RunFolderError(f"{folder}: exists and is not a folder")
        entries = list(folder.iterdir())
        if entries and not (folder / MARKER).exists():
            raise RunFolderError(f"{folder}: not empty and not a run folder; refusing to write "
                                 f"into it (choose another --out)")
        for entry in entries:
            shutil.rmtree(entry) if entry.is_dir() else entry.unlink()
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def stopped_at(metrics: dict[str, Any] | None) -> float | None:
    """When a run stopped early (s): ``stopped_at_s``, or ``diverged_at_s`` for folders
    written before every early stop had a time; None for a run that finished."""
    m = metrics or {}
    return m.get("stopped_at_s", m.get("diverged_at_s"))


def _clean(value):
    """JSON-safe: numpy scalars and arrays to Python, non-finite floats to None."""
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if hasattr(value, "tolist"):
        return _clean(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_json(path: Path, data: dict[str, Any]) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(_clean(data), indent=2, allow_nan=False) + "\n", encoding="utf-8")
    tmp.replace(path)


def read_json(path: Path) -> dict[str, Any]:
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise RunFolderError(f"{path}: missing (is {path.parent} a run folder?)") from None
    except (OSError, json.JSONDecodeError) as exc:
        raise RunFolderError(f"{path}: unreadable ({exc})") from None


def package_versions() -> dict[str, str | None]:
    """The installed versions of :data:`PACKAGES` (None: not installed), looked up once per
    process (each lookup walks the import path)."""
    return dict(_package_versions())


@functools.lru_cache(maxsize=1)
def _package_versions() -> dict[str, str | None]:
    out = {}
    for name in PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = None
    return out


def environment() -> dict[str, str]:
    return {"python": sys.version.split()[0], "implementation": platform.python_implementation(),
            "system": platform.system(), "release": platform.release(),
            "machine": platform.machine(), "node": platform.node()}


def utc_now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def scenario_hash(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


class RunFolder:
    """Read access to a finished (or interrupted) run folder."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        if not (self.path / MARKER).is_file():
            raise RunFolderError(f"{self.path}: not a run folder (no {MARKER})")

    @property
    def manifest(self) -> dict[str, Any]:
        return read_json(self.path / MARKER)

    @property
    def metrics(self) -> dict[str, Any]:
        return read_json(self.path / "metrics.json")

    @property
    def scenario(self) -> dict[str, Any]:
        from robocosim.tomlio import load_toml
        return load_toml(self.path / "scenario.toml", RunFolderError)

    def timeseries(self):
        """The recorded time series as a pandas DataFrame (sorted by step)."""
        import pandas as pd

        parts = self.path / "timeseries"
        if not any(parts.glob("part-*.parquet")):
            raise RunFolderError(f"{parts}: no recorded data")
        return pd.read_parquet(parts).sort_values("step", ignore_index=True)
