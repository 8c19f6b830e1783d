"""Replay a run of robocosim's master through the controller FMU: at every step k set y_k
(and r_k when the reference is an input), read the command, compare it with the run's u_k,
doStep, read the estimates and compare them with the run's theta_{k+1}.

``python -m tests.fmus.controller_replay`` prints the largest differences for every bundled
scenario (FMI 2.0 and 3.0).
"""

from __future__ import annotations

import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cosim import master
from tests.fmus.controller_harness import Controller

#: Record status codes after which the row's command is not the law's (cosim/cycle.py).
NO_COMMAND = (1, 2, 4)


@dataclass(frozen=True)
class Replay:
    rows: int
    max_command_diff: float
    max_estimate_diff: float


def replay(built, df, reference_inputs: bool = False) -> Replay:
    """Replay the time series ``df`` of a run of ``built.scenario`` through ``built``."""
    sc, n = built.scenario, built.n
    ctrl = Controller(built, start_time=sc.start_time).initialize()
    y = df[[f"{s}{i}" for s in ("q", "qd", "x", "xd") for i in range(1, n + 1)]].to_numpy()
    r = df[[f"{s}{i}" for s in ("x_d", "xd_d", "xdd_d") for i in range(1, n + 1)]].to_numpy()
    u = df[_command_columns(built)].to_numpy()
    theta = df[[c for c in df.columns if c.startswith("ahat_")]].to_numpy()
    status = df["status"].to_numpy()
    du = dtheta = 0.0
    try:
        for k in range(len(df)):
            dtheta = max(dtheta, float(np.max(np.abs(ctrl.estimates() - theta[k]))))
            ctrl.set_y(y[k])
            if reference_inputs:
                ctrl.set_r(r[k])
            if status[k] in NO_COMMAND:
                break
            du = max(du, float(np.max(np.abs(ctrl.command() - u[k]))))
            if status[k] or k == len(df) - 1:
                break
            ctrl.step(sc.start_time + k * sc.step, sc.step)
    finally:
        ctrl.free()
    return Replay(k + 1, du, dtheta)


def _command_columns(built) -> list[str]:
    n = built.n
    prefix = "tau" if built.scenario.law.command == "torque" else "qd_cmd"
    return [f"{prefix}{i}" for i in range(1, n + 1)]


def run_scenario(sc, folder: Path):
    """The master's run of ``sc`` in ``folder``; its time series."""
    return master.run(sc, folder, progress=False).timeseries()


def main() -> int:
    from cosim.api import PAPER_SCENARIOS
    from tests.fmus.controller_harness import ControllerBuilds

    with tempfile.TemporaryDirectory() as tmp:
        builds = ControllerBuilds(Path(tmp))
        print(f"{'scenario':22s} {'FMI':4s} {'rows':>5s}  {'max |du|':>9s}  {'max |dtheta|':>12s}")
        for name in PAPER_SCENARIOS:
            for version in ("2.0", "3.0"):
                built = builds.get(name, version)
                df = run_scenario(built.scenario, Path(tmp) / f"run-{name}")
                result = replay(built, df)
                print(f"{name:22s} {version:4s} {result.rows:5d}  "
                      f"{result.max_command_diff:9.3g}  {result.max_estimate_diff:12.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
