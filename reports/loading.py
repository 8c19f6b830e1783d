"""What a report reads from a run folder: manifest, scenario, metrics, analysis.

Nothing is rerun. A run folder without ``manifest.json`` or with an unreadable file is a
:class:`~robocosim.errors.RunFolderError`. A run that was killed before it wrote
``metrics.json`` still gets a report (marked unfinished): that is when one matters most.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from reports import analysis as analysis_file
from reports import series
from robocosim.errors import RunFolderError
from robocosim.runfolder import MARKER, read_json

#: metrics.json statuses of a run that ended (``incomplete`` marks one still going or killed).
FINISHED = ("ok", "diverged", "failed")


@dataclass
class RunData:
    """One run folder, read for reporting.

    Attributes
    ----------
    folder : Path
        The run folder.
    manifest, scenario : dict
        ``manifest.json`` and the resolved ``scenario.toml``.
    metrics : dict or None
        ``metrics.json``; None when the run did not finish writing it.
    analysis : Analysis or None
        The checked ``analysis.json`` where present.
    columns : list of str
        The recorded time-series columns.
    warnings : list of str
        Problems the report shows (unfinished run, unusable analysis.json).
    """

    folder: Path
    manifest: dict[str, Any]
    scenario: dict[str, Any]
    metrics: dict[str, Any] | None
    analysis: analysis_file.Analysis | None
    columns: list[str]
    warnings: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        return str(self.manifest.get("scenario", {}).get("name") or self.folder.name)

    @property
    def law(self) -> dict[str, Any]:
        return self.manifest.get("law") or {}

    @property
    def status(self) -> str:
        return str(self.metrics["status"]) if self.metrics else "incomplete"

    @property
    def torque(self) -> bool:
        return self.law.get("command", "torque") == "torque"

    def column(self, name: str) -> str | None:
        """The recorded column of the signal ``name`` (``dx1``, ``det_J_hat``...), or None.

        A run of an SSP system names its columns after the system's connectors
        (``controller.dx1``); its manifest's ``signals`` says which plays which part.
        """
        column = (self.manifest.get("signals") or {}).get(name, name)
        return column if column in self.columns else None

    def unit(self, column: str) -> str | None:
        """The unit the manifest gives the recorded ``column`` (None when it gives none)."""
        return (self.manifest.get("columns") or {}).get(column)

    @property
    def error_columns(self) -> tuple[list[str], list[str]]:
        """(position, rotation): the task-error columns in m, and those of an orientation
        task in rad (the rotation vector of R R_d^T)."""
        return split_errors(self.indexed("dx"), self.manifest)

    def indexed(self, prefix: str) -> list[str]:
        """The recorded columns of the signals ``prefix1, prefix2, ...``, in order."""
        out, i = [], 1
        while (column := self.column(f"{prefix}{i}")) is not None:
            out.append(column)
            i += 1
        return out


def split_errors(columns: list[str], manifest: dict) -> tuple[list[str], list[str]]:
    """``columns`` (dx1, dx2, ...) split by the unit the manifest gives them: rad for an
    orientation's rows, anything else (m) for positions."""
    units = manifest.get("columns") or {}
    rotation = [c for c in columns if units.get(c) == "rad"]
    return [c for c in columns if c not in rotation], rotation


def folder_error_columns(folder: Path) -> tuple[list[str], list[str]]:
    """:func:`split_errors` of the dx columns recorded in the run folder ``folder``."""
    manifest = read_json(Path(folder) / MARKER)
    names = [c for c in series.available_columns(folder) if c.startswith("dx")
             and c[2:].isdigit()]
    return split_errors(names, manifest if isinstance(manifest, dict) else {})


def is_run_folder(path: Path) -> bool:
    return (Path(path) / MARKER).is_file()


def _scenario(folder: Path) -> dict[str, Any]:
    from robocosim.tomlio import load_toml

    path = folder / "scenario.toml"
    if not path.is_file():
        raise RunFolderError(f"{path}: missing (is {folder} a run folder?)")
    return load_toml(path, RunFolderError)


def _metrics(folder: Path, warnings: list[str]) -> dict[str, Any] | None:
    path = folder / "metrics.json"
    if not path.exists():
        warnings.append("metrics.json is missing: the run did not finish (it was killed or "
                        "is still running); the figures show every row recorded so far.")
        return None
    metrics = read_json(path)
    if not isinstance(metrics, dict) or "status" not in metrics:
        raise RunFolderError(f"{path}: expected a JSON object with a 'status' key")
    if metrics["status"] not in FINISHED:
        warnings.append(f"The run did not finish (metrics.json status "
                        f"{metrics['status']!r}: {metrics.get('message') or 'no message'}); "
                        f"the figures show every row recorded so far.")
    return metrics


def load_run(folder: str | Path) -> RunData:
    """Read the run folder ``folder`` for a report."""
    folder = Path(folder)
    if not folder.is_dir():
        raise RunFolderError(f"{folder}: no such folder (expected a run folder)")
    if not is_run_folder(folder):
        raise RunFolderError(f"{folder}: not a run folder (no {MARKER})")
    manifest = read_json(folder / MARKER)
    if not isinstance(manifest, dict):
        raise RunFolderError(f"{folder / MARKER}: expected a JSON object")
    warnings: list[str] = []
    metrics = _metrics(folder, warnings)
    analysis = None
    path = folder / analysis_file.FILE_NAME
    if path.exists():
        try:
            analysis = analysis_file.load(path)
        except (OSError, json.JSONDecodeError, analysis_file.AnalysisFormatError) as exc:
            warnings.append(f"{analysis_file.FILE_NAME} is not usable, so the linear analysis "
                            f"is left out: {exc}")
    return RunData(folder, manifest, _scenario(folder), metrics, analysis,
                   series.available_columns(folder), warnings)


def runs_in_suite(folder: str | Path) -> list[Path]:
    """The run folders directly inside the suite folder ``folder``, in name order."""
    folder = Path(folder)
    if not folder.is_dir():
        raise RunFolderError(f"{folder}: no such folder (expected a suite folder)")
    runs = sorted(p for p in folder.iterdir() if p.is_dir() and is_run_folder(p))
    if not runs:
        raise RunFolderError(f"{folder}: neither a run folder (no {MARKER}) nor a suite "
                             f"folder (no sub-folder holds a run)")
    return runs
