"""Scenarios: one TOML file says everything a run needs, and is checked before it starts.

Keys (SI units; defaults in brackets)::

    name = "controller1"              [the file name]
    description = "..."               [""]
    robot = "planar2r"                [planar2r]  robot model the law uses
    duration = 10.0                   run length (s), > 0
    step = 0.005                      [0.005] communication (sampling) period h (s), > 0
    start_time = 0.0                  [0.0] t_0 (s)
    error_window = [6.0, 10.0]        [last 40 % of the run] window of the error metrics (s)

    [plant]
    fmu = "bundled"                   ["bundled"] or a path (relative to this file)
    fmi_version = "2.0"               ["2.0"] which bundled build ("2.0" or "3.0")
    ports = "bundled"                 ["bundled"] or a port-map path (relative to this file)
    interface = "auto"                ["auto"] CoSimulation | ModelExchange | auto (CS if any)
    isolate = false                   [false] run the FMU in a worker process (survives a
                                      crash of its binary: the run ends as failed)
    [plant.parameters]                FMU parameter overrides (e.g. tool_mass = 1.5)

    [law]
    name = "controller1"              one of controller.laws.LAWS
    K = 30.0 ...                      the law's gains (scalars mean multiples of I)

    [trajectory]
    kind = "circle"                   circle | point_to_point, and its fields

    [initial]
    q = [0.2618, 1.0472]              joint angles (rad)
    qd = [0.0, 0.0]                   [zeros] joint velocities (rad/s)
    ahat_d = [0, 0, 0, 0]             [zeros] dynamic estimates (torque laws)
    ahat_k = [4.0, 5.0, 2.0]          kinematic estimates

    [limits]                          divergence thresholds
    max_task_error_m = 10.0           [10.0] |x - x_d| beyond which the run has diverged
    max_joint_speed_rad_s = 1000.0    [1000.0] |qd_i| beyond which the run has diverged
    max_abs_command = 1e6             [1e6] |u_i| (N.m, or rad/s for velocity laws) beyond
                                      which the run has diverged (never sent to the plant)

Every error names the file, the key and what was expected (:class:`ScenarioError`).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from controller import laws, robots, trajectories
from robocosim.errors import ScenarioError
from robocosim.tomlio import dumps_toml, load_toml, loads_toml, locate_toml, parse_value

BUNDLED_DIR = Path(__file__).resolve().parent / "bundled"
TOP_KEYS = {"name", "description", "robot", "duration", "step", "start_time", "error_window",
            "plant", "law", "trajectory", "initial", "limits"}
PLANT_KEYS = {"fmu", "fmi_version", "ports", "parameters", "interface", "isolate"}
PLANT_INTERFACES = ("auto", "CoSimulation", "ModelExchange")
INITIAL_KEYS = {"q", "qd", "ahat_d", "ahat_k"}
LIMIT_DEFAULTS = {"max_task_error_m": 10.0, "max_joint_speed_rad_s": 1000.0,
                  "max_abs_command": 1.0e6}
#: Keys holding file paths: relative to the scenario file in it, to the current folder when
#: they come as overrides (``--set plant.fmu=my.fmu``).
PATH_KEYS = ("plant.fmu", "plant.ports")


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
        return None if fmu == "bundled" else _relative(self.base_dir, fmu)

    def ports_path(self) -> Path | None:
        ports = self.plant["ports"]
        return None if ports == "bundled" else _relative(self.base_dir, ports)

    def to_toml(self) -> str:
        return dumps_toml(self.data)


def _relative(base: Path, value: str) -> Path:
    path = Path(value).expanduser()
    return path if path.is_absolute() else (base / path).resolve()


# -- finding and loading ---------------------------------------------------------------------

def bundled_names() -> list[str]:
    return sorted(p.stem for p in BUNDLED_DIR.glob("*.toml"))


def locate(name_or_path: str | Path) -> Path:
    """A bundled scenario by name, or a file path."""
    return locate_toml(name_or_path, BUNDLED_DIR, "scenario", ScenarioError)


def load(name_or_path: str | Path, overrides: Mapping[str, Any] | None = None) -> Scenario:
    """Load, override (``{"law.K": 50}``) and check a scenario."""
    path = locate(name_or_path)
    raw = load_toml(path, ScenarioError)
    raw.setdefault("name", path.stem)
    return resolve(apply_overrides(raw, overrides or {}, str(path)), str(path), path.parent)


def loads(text: str, source: str = "<string>", base_dir: Path | None = None) -> Scenario:
    raw = loads_toml(text, source, ScenarioError)
    return resolve(raw, source, base_dir or Path.cwd())


def parse_assignments(items: list[str]) -> dict[str, Any]:
    """``["law.K=50", "initial.q=[0.3, 1.0]"]`` -> ``{"law.K": 50, ...}`` (TOML values)."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ScenarioError(f"--set {item!r}: expected KEY=VALUE, e.g. law.K=50")
        out[key.strip()] = parse_value(value.strip())
    return out


def apply_overrides(raw: dict, overrides: Mapping[str, Any], source: str) -> dict:
    """A copy of ``raw`` with dotted keys set; a new key must be one a scenario has."""
    data = copy.deepcopy(raw)
    for dotted, value in overrides.items():
        if dotted in PATH_KEYS and isinstance(value, str) and value != "bundled":
            value = str(Path(value).expanduser().resolve())
        parts = dotted.split(".")
        node = data
        for part in parts[:-1]:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ScenarioError(f"{source}: --set {dotted}: {part!r} is not a table")
            node = child
        node[parts[-1]] = value
    return data


# -- checking --------------------------------------------------------------------------------

class _Check:
    """Typed accessors that raise ScenarioError naming the file and key."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, key: str, message: str):
        raise ScenarioError(f"{self.source}: {key}: {message}")

    def number(self, table: Mapping, key: str, where: str, *, default=None, positive=False):
        value = table.get(key, default)
        full = f"{where}{key}"
        if value is None:
            self.fail(full, "missing; expected a number")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(full, f"expected a number, got {type(value).__name__} {value!r}")
        if not math.isfinite(value):
            self.fail(full, f"expected a finite number, got {value}")
        if positive and not value > 0:
            self.fail(full, f"expected a positive number, got {value}")
        return float(value)

    def vector(self, table: Mapping, key: str, where: str, n: int, *, default=None):
        value = table.get(key, default)
        full = f"{where}{key}"
        if value is None:
            self.fail(full, f"missing; expected a list of {n} numbers")
        if not isinstance(value, (list, tuple)) or any(
                isinstance(v, bool) or not isinstance(v, (int, float)) for v in value):
            self.fail(full, f"expected a list of {n} numbers, got {value!r}")
        if len(value) != n:
            self.fail(full, f"expected {n} numbers, got {len(value)}")
        arr = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(arr)):
            self.fail(full, f"expected finite numbers, got {value!r}")
        return arr

    def string(self, table: Mapping, key: str, where: str, default=None) -> str:
        value = table.get(key, default)
        if not isinstance(value, str):
            self.fail(f"{where}{key}", f"expected a string, got {value!r}")
        return value

    def table(self, data: Mapping, key: str, allowed: set[str] | None = None) -> dict:
        value = data.get(key, {})
        if not isinstance(value, dict):
            self.fail(key, f"expected a table ([{key}]), got {value!r}")
        if allowed is not None:
            unknown = set(value) - allowed
            if unknown:
                self.fail(f"{key}.{sorted(unknown)[0]}",
                          f"unknown key; expected one of {sorted(allowed)}")
        return value


def resolve(raw: Mapping, source: str, base_dir: Path) -> Scenario:
    """Check ``raw`` completely and fill in its defaults."""
    c = _Check(source)
    unknown = set(raw) - TOP_KEYS
    if unknown:
        c.fail(sorted(unknown)[0], f"unknown key; expected one of {sorted(TOP_KEYS)}")
    data: dict[str, Any] = {"name": c.string(raw, "name", "", default="scenario"),
                            "description": c.string(raw, "description", "", default="")}
    data["robot"] = c.string(raw, "robot", "", default="planar2r")
    try:
        model = robots.get(data["robot"])
    except KeyError as exc:
        c.fail("robot", str(exc.args[0]))
    _timing(c, raw, data)
    data["plant"] = _plant(c, raw)
    spec, params, gains = _law(c, raw, model)
    data["law"] = {"name": spec.name, **gains}
    trajectory, data["trajectory"] = _trajectory(c, raw, model)
    q0, qd0, theta0, data["initial"] = _initial(c, raw, model, spec)
    limits = c.table(raw, "limits", set(LIMIT_DEFAULTS))
    data["limits"] = {k: c.number(limits, k, "limits.", default=v, positive=True)
                      for k, v in LIMIT_DEFAULTS.items()}
    return Scenario(source, Path(base_dir), data, model, spec, params, trajectory, theta0, q0,
                    qd0)


def _timing(c: _Check, raw: Mapping, data: dict) -> None:
    data["duration"] = c.number(raw, "duration", "", positive=True)
    data["step"] = c.number(raw, "step", "", default=0.005, positive=True)
    data["start_time"] = c.number(raw, "start_time", "", default=0.0)
    steps = data["duration"] / data["step"]
    if abs(steps - round(steps)) > 1e-9 * max(1.0, steps):
        c.fail("duration", f"expected a whole number of steps of {data['step']} s, got "
                           f"{data['duration']} s = {steps:.6g} steps")
    t0, t1 = data["start_time"], data["start_time"] + data["duration"]
    default = [t0 + 0.6 * data["duration"], t1]
    window = raw.get("error_window", default)
    if (not isinstance(window, list) or len(window) != 2
            or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in window)):
        c.fail("error_window", f"expected [start, end] in seconds, got {window!r}")
    if not (t0 <= window[0] < window[1] <= t1 + 1e-12):
        c.fail("error_window", f"expected start < end within the run [{t0}, {t1}] s, "
                               f"got {window}")
    data["error_window"] = [float(window[0]), float(window[1])]


def _plant(c: _Check, raw: Mapping) -> dict:
    plant = c.table(raw, "plant", PLANT_KEYS)
    out = {"fmu": c.string(plant, "fmu", "plant.", default="bundled"),
           "fmi_version": c.string(plant, "fmi_version", "plant.", default="2.0"),
           "ports": c.string(plant, "ports", "plant.", default="bundled")}
    if out["fmi_version"] not in ("2.0", "3.0"):
        c.fail("plant.fmi_version", f"expected \"2.0\" or \"3.0\", got {out['fmi_version']!r}")
    # interface and isolate stay out of the resolved table unless given (defaults: auto, false)
    if "interface" in plant:
        out["interface"] = c.string(plant, "interface", "plant.")
        if out["interface"] not in PLANT_INTERFACES:
            c.fail("plant.interface", f"expected one of {list(PLANT_INTERFACES)}, got "
                                      f"{out['interface']!r}")
    if "isolate" in plant:
        out["isolate"] = plant["isolate"]
        if not isinstance(out["isolate"], bool):
            c.fail("plant.isolate", f"expected true or false, got {out['isolate']!r}")
    params = plant.get("parameters", {})
    if not isinstance(params, dict):
        c.fail("plant.parameters", f"expected a table of FMU parameter values, got {params!r}")
    for key, value in params.items():
        if isinstance(value, bool):
            continue
        if not isinstance(value, (int, float)) or not math.isfinite(value):
            c.fail(f"plant.parameters.{key}", f"expected a finite number or a boolean, "
                                              f"got {value!r}")
    out["parameters"] = dict(params)
    return out


def _law(c: _Check, raw: Mapping, model):
    table = c.table(raw, "law")
    name = table.get("name")
    if not isinstance(name, str):
        c.fail("law.name", f"missing; expected one of {sorted(laws.LAWS)}")
    if name not in laws.LAWS:
        c.fail("law.name", f"unknown law {name!r}; expected one of {sorted(laws.LAWS)}")
    spec = laws.get(name)
    gains = {k: v for k, v in table.items() if k != "name"}
    unknown = set(gains) - set(spec.gains)
    if unknown:
        c.fail(f"law.{sorted(unknown)[0]}", f"not a gain of {name}; expected some of "
                                            f"{list(spec.gains)}")
    missing = [g for g in spec.gains if g != "projection" and g not in gains]
    if missing:
        c.fail(f"law.{missing[0]}", f"missing; {name} needs {[g for g in spec.gains if g != 'projection']}")
    try:
        params = spec.make_params(model, **gains)
    except ValueError as exc:
        message = str(exc)
        key = message.split(":")[0].replace("gain ", "")
        c.fail(f"law.{key}", message.split(": ", 1)[-1])
    return spec, params, gains


def _trajectory(c: _Check, raw: Mapping, model):
    table = c.table(raw, "trajectory")
    try:
        traj = trajectories.from_mapping(table)
    except ValueError as exc:
        c.fail("trajectory", str(exc))
    if traj.n != model.n:
        c.fail("trajectory", f"has {traj.n} task coordinates, the robot {model.name} has "
                             f"{model.n}")
    return traj, dict(table)


def _initial(c: _Check, raw: Mapping, model, spec):
    table = c.table(raw, "initial", INITIAL_KEYS)
    q0 = c.vector(table, "q", "initial.", model.n)
    qd0 = c.vector(table, "qd", "initial.", model.n, default=[0.0] * model.n)
    ahat_k = c.vector(table, "ahat_k", "initial.", model.n_ak)
    resolved = {"q": q0.tolist(), "qd": qd0.tolist(), "ahat_k": ahat_k.tolist()}
    if spec.adapts_dynamics:
        ahat_d = c.vector(table, "ahat_d", "initial.", model.n_ad, default=[0.0] * model.n_ad)
        resolved["ahat_d"] = ahat_d.tolist()
        theta0 = np.concatenate([ahat_d, ahat_k])
    else:
        if "ahat_d" in table:
            c.fail("initial.ahat_d", f"{spec.name} adapts no dynamic parameters; remove it")
        theta0 = ahat_k
    return q0, qd0, theta0, resolved
