"""What an SSP run writes besides its time series: the run settings (scenario.toml), the
manifest (every component's FMU, the columns with their units, the signal map) and the
metrics, in the run-folder format of :mod:`robocosim.runfolder`.

The metrics are those of any run (:class:`cosim.master.metrics.MetricsAccumulator`), read
through the signal map of :mod:`cosim.ssp.roles`: the errors, commands and det(J_hat) of the
system's robocosim controller.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from controller import laws, robots
from controller.laws import Sizes
from cosim.fmu import sha256_of
from cosim.master import layout
from cosim.master.loop import INCOMPLETE, robot_manifest
from cosim.master.metrics import MetricsAccumulator
from cosim.ssp.check import BoundSystem
from cosim.ssp.roles import Roles
from robocosim import runfolder
from robocosim.tomlio import dumps_toml

__all__ = ["Metrics", "column_units", "prepare"]

STEP_ORDER = ("each step: the outputs in the order of the connections and declared direct "
              "feedthrough, each after the inputs it depends on; then doStep(t_k, h) of every "
              "component (zero-order hold)")


def column_names(columns: list[tuple[str, str]]) -> list[str]:
    return ["step", "t", *(".".join(c) for c in columns), "status"]


def column_units(bound: BoundSystem, columns: list[tuple[str, str]]) -> dict[str, str]:
    """Recorded column -> unit (the FMU's declared unit, "1" when it declares none)."""
    units = {"step": "1", "t": "s"}
    for comp, name in columns:
        var = bound.components[comp].info.variables[name]
        units[f"{comp}.{name}"] = var.unit or "1"
    units["status"] = "1"
    return units


def settings(bound: BoundSystem, tm) -> dict:
    """scenario.toml of an SSP run: what ran (the system, its parameter values) and how."""
    system = bound.system
    return {
        "name": system.scenario or system.name,
        "description": system.description,
        "start_time": tm.start, "step": tm.step, "duration": tm.steps * tm.step,
        "error_window": list(tm.error_window),
        "system": {"ssp": str(bound.archive.path), "sha256": sha256_of(bound.archive.path)},
        "parameters": {name: dict(b.parameters) for name, b in bound.components.items()
                       if b.parameters},
    }


def _fmu(info) -> dict:
    return {"path": str(info.path.name), "name": info.name, "sha256": info.sha256,
            "guid": info.guid, "fmi_version": info.fmi_version, "model_name": info.model_name,
            "description": info.description, "generation_tool": info.generation_tool,
            "interface": "CoSimulation"}


def _law(bound: BoundSystem, roles: Roles | None) -> dict:
    """The controller's law: from the annotation of an exported system, else its FMU."""
    if roles is None:
        return {}
    out = {"name": None, "title": bound.components[roles.controller].info.description,
           "equations": None, "command": "torque" if roles.torque else "velocity",
           "component": roles.controller}
    if bound.system.law in laws.LAWS:
        spec = laws.get(bound.system.law)
        out.update(name=spec.name, title=spec.title, equations=spec.equations)
    return out


def _robot(bound: BoundSystem, roles: Roles | None, plant) -> tuple[dict, dict | None]:
    """The robot model of an exported system, and its true (a_d, a_k) when the plant FMU
    declares every physical parameter (with the values this run gives them)."""
    if roles is None or bound.system.robot not in robots.bundled_names():
        return {}, None
    model = robots.get(bound.system.robot)
    robot = robot_manifest(model)
    if plant is None:
        return robot, None
    given = bound.components[roles.columns["q1"].split(".")[0]].parameters
    physical = {}
    for name in model.physical_defaults:
        var = plant.variables.get(name)
        if var is None:
            return robot, None
        physical[name] = float(given.get(name, var.start))
    a_d, a_k = model.true_parameters(physical)
    return robot, {"a_d": a_d.tolist(), "a_k": a_k.tolist(), "physical": physical}


def _plant(bound: BoundSystem, roles: Roles | None):
    """The component whose output feeds the controller's q1 (the plant), if known."""
    column = roles.columns.get("q1") if roles else None
    return bound.components[column.split(".")[0]].info if column else None


def manifest(bound: BoundSystem, columns, roles: Roles | None, tm, text: str) -> dict:
    plant = _plant(bound, roles)
    units = column_units(bound, columns)
    robot, true = _robot(bound, roles, plant)
    return {
        "robocosim_run": 1,
        "created_utc": runfolder.utc_now(),
        "scenario": {"name": bound.system.scenario or bound.system.name,
                     "source": str(bound.archive.path),
                     "sha256": runfolder.scenario_hash(text)},
        "system": {"path": str(bound.archive.path), "name": bound.system.name,
                   "components": {name: _fmu(b.info) for name, b in bound.components.items()},
                   "connections": [link.connection.label() for link in bound.links]},
        "fmu": _fmu(plant) if plant else {},
        "law": _law(bound, roles),
        "robot": robot,
        "true_parameters": true,
        "step_order": STEP_ORDER,
        "columns": units,
        "signals": {k: v for k, v in (roles.columns if roles else {}).items() if v},
        "packages": runfolder.package_versions(),
        "platform": runfolder.environment(),
    }


def prepare(folder: Path, bound: BoundSystem, columns, roles: Roles | None, tm) -> Path:
    """Create the run folder and write scenario.toml, manifest.json and metrics.json
    (``incomplete`` until the run ends)."""
    folder = runfolder.prepare(folder)
    text = dumps_toml(settings(bound, tm))
    (folder / "scenario.toml").write_text(text, encoding="utf-8")
    runfolder.write_json(folder / runfolder.MARKER, manifest(bound, columns, roles, tm, text))
    runfolder.write_json(folder / "metrics.json", INCOMPLETE)
    return folder


class Metrics:
    """The metrics of any run, from the rows of an SSP run through its signal map."""

    def __init__(self, name: str, roles: Roles | None, columns, tm):
        self.name, self.roles, self.tm = name, roles, tm
        self.last: np.ndarray | None = None
        names = column_names(columns)
        self.index = {name: i for i, name in enumerate(names)}
        self.acc = None
        if roles is not None:
            n, theta = roles.n, roles.indexed("ahat_d") + roles.indexed("ahat_k")
            self.theta = theta
            order = ([f"{s}{i}" for s in ("q", "qd", "x", "xd", "x_d", "xd_d", "xdd_d")
                      for i in range(1, n + 1)]
                     + (roles.indexed("tau") or roles.indexed("qd_cmd")) + theta
                     + [f"{s}{i}" for s in ("dx", "dxd", "s") for i in range(1, n + 1)]
                     + ["det_J_hat", "projected"])
            nan = len(names)
            self.role_index = np.array(
                [0, 1] + [self.index.get(roles.columns.get(r) or "", nan) for r in order]
                + [self.index["status"]])
            # a signal fed through a transformation is seen by the controller in SI
            self.scaled = [(2 + order.index(r), f, o) for r, (f, o) in roles.transforms.items()
                           if r in order]
            # an exported system's task is the position of a square task (m = n)
            sizes = Sizes(n=n, m=n, m_pos=n, orient=0)
            self.acc = MetricsAccumulator(layout.layout(sizes, len(theta)), tm.error_window,
                                          roles.torque)

    def update(self, rows: np.ndarray) -> None:
        if not len(rows):
            return
        self.last = rows[-1].copy()
        if self.acc is not None:
            padded = np.hstack([rows, np.full((len(rows), 1), np.nan)])
            block = padded[:, self.role_index]
            for j, factor, offset in self.scaled:
                block[:, j] = factor * block[:, j] + offset
            self.acc.update(block)

    def _final(self, prefix: str):
        names = [self.roles.columns[r] for r in self.theta if r.startswith(prefix)]
        if self.last is None or not names:
            return None
        return [float(self.last[self.index[c]]) for c in names]

    def result(self, verdict, t_bad, failure, steps, rows) -> dict:
        status = "failed" if failure else ("diverged" if verdict else "ok")
        out = {"scenario": self.name, "law": None, "status": status, "message": failure or verdict,
               "diverged_at_s": t_bad}
        if self.acc is not None:
            out.update(self.acc.result())
            out["final_ahat_d"] = self._final("ahat_d")
            out["final_ahat_k"] = self._final("ahat_k")
        else:   # no robocosim controller in the system: no error to measure
            out.update({"error_window_s": list(self.tm.error_window), "max_err_m": None,
                        "rms_err_m": None, "final_err_m": None, "min_abs_det_Jhat": None})
        out.update({"steps": steps, "rows": rows, "step_s": self.tm.step,
                    "duration_s": self.tm.steps * self.tm.step})
        return out
