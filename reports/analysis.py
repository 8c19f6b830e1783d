"""Reading ``analysis.json``, the linear certainty-equivalence analysis of one run.

``robocosim analyze`` writes it (version 1):

    {"version": 1, "scenario": str, "law": str, "step_s": float,
     "design": {"alpha": float, "lambda_c": float|null, ...},
     "poles": {"continuous": [[re, im], ...], "discrete": [[re, im], ...]},
     "predicted_rate_per_s": float|null, "measured_rate_per_s": float|null,
     "rate_fit_window_s": [t0, t1]|null,
     "predicted_floor_m": float|null, "measured_floor_m": float|null,
     "envelope": {"t_s": [...], "err_m": [...]}|null,
     "companion": {"folder": str, "metrics": {...}}|null,
     "linear_picture_fails": [str, ...]}

Every field the report uses is checked here; a file that does not fit raises
:class:`AnalysisFormatError` naming the field and what was expected.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from robocosim.runfolder import MARKER

FILE_NAME = "analysis.json"
VERSION = 1


class AnalysisFormatError(ValueError):
    """analysis.json does not follow the version-1 contract."""


@dataclass
class Analysis:
    """The checked content of analysis.json (units: s, 1/s, m)."""

    data: dict[str, Any]
    poles_continuous: np.ndarray          # complex, 1/s
    poles_discrete: np.ndarray            # complex, z-plane
    envelope: tuple[np.ndarray, np.ndarray] | None
    fails: list[str]
    poles_mapped: np.ndarray | None = None   # exp(s h), where analyze wrote it

    def number(self, key: str) -> float | None:
        return self.data.get(key)

    @property
    def fit_window(self) -> list[float] | None:
        return self.data.get("rate_fit_window_s")

    @property
    def design(self) -> dict[str, Any]:
        return self.data.get("design") or {}

    @property
    def companion(self) -> dict[str, Any] | None:
        return self.data.get("companion")


def _fail(key: str, expected: str, got: Any) -> None:
    shown = json.dumps(got)[:80] if not isinstance(got, float) else repr(got)
    raise AnalysisFormatError(f"'{key}': expected {expected}, got {shown}")


def _optional_number(data: dict, key: str) -> None:
    value = data.get(key)
    if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))
                              or not math.isfinite(value)):
        _fail(key, "a finite number or null", value)


def _poles(data: dict, key: str) -> np.ndarray:
    poles = data.get("poles")
    if not isinstance(poles, dict):
        _fail("poles", "an object with 'continuous' and 'discrete' lists", poles)
    pairs = poles.get(key)
    if not isinstance(pairs, list) or not all(
            isinstance(p, list) and len(p) == 2 and all(isinstance(v, (int, float))
                                                        and not isinstance(v, bool) for v in p)
            for p in pairs):
        _fail(f"poles.{key}", "a list of [re, im] number pairs", pairs)
    return np.array([complex(re, im) for re, im in pairs], dtype=complex)


def _envelope(data: dict) -> tuple[np.ndarray, np.ndarray] | None:
    env = data.get("envelope")
    if env is None:
        return None
    if not isinstance(env, dict) or not isinstance(env.get("t_s"), list) \
            or not isinstance(env.get("err_m"), list):
        _fail("envelope", "null or an object with lists 't_s' and 'err_m'", env)
    t = np.array(env["t_s"], dtype=float)
    err = np.array([np.nan if v is None else v for v in env["err_m"]], dtype=float)
    if t.shape != err.shape or t.ndim != 1:
        _fail("envelope", "'t_s' and 'err_m' of equal length",
              f"{len(env['t_s'])} and {len(env['err_m'])} values")
    return t, err


def _window(data: dict) -> None:
    window = data.get("rate_fit_window_s")
    if window is not None and not (isinstance(window, list) and len(window) == 2
                                   and all(isinstance(v, (int, float)) for v in window)):
        _fail("rate_fit_window_s", "null or [t0, t1] in s", window)


def _fails(data: dict) -> list[str]:
    fails = data.get("linear_picture_fails", [])
    if not isinstance(fails, list) or not all(isinstance(s, str) for s in fails):
        _fail("linear_picture_fails", "a list of sentences (strings)", fails)
    return fails


def check(data: Any) -> Analysis:
    """Check a parsed analysis.json against the version-1 contract."""
    if not isinstance(data, dict):
        _fail("(top level)", "a JSON object", data)
    if data.get("version") != VERSION:
        _fail("version", f"{VERSION}", data.get("version"))
    for key in ("predicted_rate_per_s", "measured_rate_per_s", "predicted_floor_m",
                "measured_floor_m", "step_s"):
        _optional_number(data, key)
    if not isinstance(data.get("design", {}), dict):
        _fail("design", "an object of gains", data.get("design"))
    companion = data.get("companion")
    if companion is not None and not (isinstance(companion, dict)
                                      and isinstance(companion.get("folder"), str)):
        _fail("companion", "null or an object with a 'folder' string", companion)
    _window(data)
    for key in ("sampled_rate_per_s", "predicted_floor_max_m", "measured_floor_max_m"):
        _optional_number(data, key)
    mapped = _poles(data, "discretised_continuous") \
        if "discretised_continuous" in (data.get("poles") or {}) else None
    return Analysis(data, _poles(data, "continuous"), _poles(data, "discrete"),
                    _envelope(data), _fails(data), mapped)


def load(path: str | Path) -> Analysis:
    """Read and check ``path``; OSError, JSONDecodeError or AnalysisFormatError if unusable."""
    return check(json.loads(Path(path).read_text(encoding="utf-8")))


def companion_folder(analysis: Analysis, run_folder: Path) -> Path | None:
    """The companion run's folder.

    A relative path is looked up from the run folder, then from its parent (the suite),
    then from the working directory; the first that holds a run folder is taken.
    """
    if not analysis.companion:
        return None
    folder = Path(analysis.companion["folder"])
    if folder.is_absolute():
        return folder
    for base in (Path(run_folder), Path(run_folder).parent, Path.cwd()):
        if (base / folder / MARKER).is_file():
            return base / folder
    return Path(run_folder) / folder
