"""What the FMU doctor reports and how it is asked: rows, options, the checked target."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from cosim import fmu as fmu_access
from cosim.plant import portmap as portmaps

PASS, FAIL, SKIP = "pass", "FAIL", "skip"


@dataclass(frozen=True)
class Row:
    """One line of the report: the check, pass/FAIL/skip, what was found, what to do."""

    check: str
    status: str
    detail: str
    todo: str = ""


@dataclass(frozen=True)
class Options:
    """What to check the FMU with (the CLI's options)."""

    ports: Path | None = None       # port map (None: the bundled plant's)
    interface: str = "auto"
    mode: str | None = None         # "torque" | "velocity" (None: torque when mapped)
    step: float | None = None       # communication step (s); None: the FMU's default, 5 ms
    run_steps: int = 200            # length of each of the two identical runs
    cost_steps: int = 1000          # steps timed for the cost per step


@dataclass(frozen=True)
class Target:
    """An FMU that passed the static checks, and how the dynamic ones drive it."""

    info: fmu_access.FmuInfo
    interface: str
    ports: portmaps.PortMap
    command: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    parameters: dict
    step: float
