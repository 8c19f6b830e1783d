"""A checked scenario: the resolved table and what was built from it."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from controller import laws, robots
from robocosim.tomlio import dumps_toml


@dataclass(frozen=True)
class Scenario:
    """A checked scenario; ``data`` is the full resolved table (defaults filled in)."""

    source: str
    base_dir: Path
    data: dict[str, Any]
    model: robots.RobotModel
    law: laws.LawSpec
    params: tuple
    trajectory: object
    theta0: np.ndarray
    q0: np.ndarray
    qd0: np.ndarray

    @property
    def name(self) -> str:
        return self.data["name"]

    @property
    def step(self) -> float:
        return self.data["step"]

    @property
    def duration(self) -> float:
        return self.data["duration"]

    @property
    def start_time(self) -> float:
        return self.data["start_time"]

    @property
    def steps(self) -> int:
        return int(round(self.duration / self.step))

    @property
    def plant(self) -> dict[str, Any]:
        return self.data["plant"]

    def fmu_path(self) -> Path | None:
        """The plant FMU's path, or None for the bundled plant."""
        fmu = self.plant["fmu"]
        return None if fmu == "bundled" else relative(self.base_dir, fmu)

    def ports_path(self) -> Path | None:
        ports = self.plant["ports"]
        return None if ports == "bundled" else relative(self.base_dir, ports)

    def to_toml(self) -> str:
        return dumps_toml(self.data)


def relative(base: Path, value: str) -> Path:
    """``value`` as a path, relative to ``base`` unless absolute."""
    path = Path(value).expanduser()
    return path if path.is_absolute() else (base / path).resolve()
