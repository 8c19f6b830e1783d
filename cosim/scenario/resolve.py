"""Checking a parsed scenario completely and filling in its defaults.

Every value is read through the key declarations of :mod:`cosim.scenario.keys` (and, for
[law] and [trajectory], those of :mod:`controller.laws.gains` and
:mod:`controller.trajectories`), so that what is checked is what docs/scenario-keys.md
says. Every error names the file, the key and what was expected (:class:`ScenarioError`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from controller import laws, robots, trajectories
from cosim.scenario import keys
from cosim.scenario.model import Scenario
from robocosim.errors import DescriptionError, ScenarioError
from robocosim.keys import read_all, unknown


def _failer(source: str, overrides: Mapping[str, Any] | None = None, label: str = "--set"):
    """``fail(key, message)``: raise naming the override that set ``key``, else the file."""
    overrides = overrides or {}

    def fail(key: str, message: str):
        origin = override_of(key, overrides)
        where = source if origin is None else f"{label} {origin}={show(overrides[origin])}"
        raise ScenarioError(f"{where}: {key}: {message}")
    return fail


def override_of(key: str, overrides: Mapping[str, Any]) -> str | None:
    """The override that set ``key`` (itself, a table holding it, or a key inside it)."""
    for name in overrides:
        if key == name or key.startswith(name + ".") or name.startswith(key + "."):
            return name
    return None


def origin_of(scenario: Scenario, keys: tuple[str, ...]) -> str:
    """Where the first of ``keys`` that an override set came from ("--set duration=1e12"),
    else the scenario's file: the place to name in an error about them."""
    for key in keys:
        name = override_of(key, scenario.overrides)
        if name is not None:
            return f"{scenario.label} {name}={show(scenario.overrides[name])}"
    return scenario.source


def show(value: Any) -> str:
    """A value as it is written on the command line (TOML, strings bare)."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list):
        return "[" + ", ".join(json.dumps(v) if isinstance(v, str) else show(v)
                               for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = " + (json.dumps(v) if isinstance(v, str)
                                                         else show(v))
                               for k, v in value.items()) + "}"
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return repr(value)


def resolve(raw: Mapping, source: str, base_dir: Path, *, default_name: str | None = None,
            overrides: Mapping[str, Any] | None = None, label: str = "--set") -> Scenario:
    """Check ``raw`` completely and fill in its defaults.

    ``default_name`` (the file's stem) names a scenario without ``name``; ``overrides`` are
    the dotted keys that were set on top of the file, named in errors about them.
    """
    fail = _failer(source, overrides, label)
    top = read_all(raw, keys.TOP, fail)
    data: dict[str, Any] = {"name": _name(top["name"], default_name, fail),
                            "description": top["description"], "robot": top["robot"]}
    model = _robot(data["robot"], Path(base_dir), fail)
    if is_path(data["robot"]):
        # the resolved table is rerun from the run folder: the folder it names, absolute
        data["robot"] = str(robot_folder(data["robot"], Path(base_dir)))
    _timing(top, raw, data, fail)
    data["plant"] = _plant(top["plant"], fail)
    spec, params, data["law"] = _law(top["law"], model, fail)
    trajectory = trajectories.from_mapping(
        top["trajectory"], model.m_pos, lambda key, message: fail(f"trajectory.{key}", message),
        model.orientation)
    data["trajectory"] = dict(top["trajectory"])
    q0, qd0, theta0, data["initial"] = _initial(top["initial"], model, spec, fail)
    # a limit computed by the master (the task-relative default) stays out of the table
    data["limits"] = {k: v for k, v in read_all(top["limits"], keys.LIMITS, fail,
                                                "limits.").items() if v is not None}
    data["max_data_bytes"] = top["max_data_bytes"]
    # [realtime] and [serve] stay out of the resolved table unless given
    for name, table in (("realtime", keys.REALTIME), ("serve", keys.SERVE)):
        if name in raw:
            data[name] = {k: v for k, v in read_all(top[name], table, fail,
                                                    f"{name}.").items() if v is not None}
    return Scenario(source, Path(base_dir), data, model, spec, params, trajectory, theta0, q0,
                    qd0, dict(overrides or {}), label)


def _name(name: str | None, default: str | None, fail) -> str:
    if name is not None:
        return name
    if default is None:
        return "scenario"
    try:
        return keys.NAME.kind.parse(default, {})
    except ValueError as exc:
        fail("name", f"{exc} (the file name); set name = ... in the file")


def is_path(value: str) -> bool:
    """A robot given as a folder: it holds a / (or \\), or starts with . or ~."""
    return "/" in value or "\\" in value or value.startswith((".", "~"))


def robot_folder(value: str, base_dir: Path) -> Path:
    """The derived folder a path-form robot names (relative to the scenario file)."""
    folder = Path(value).expanduser()
    return (folder if folder.is_absolute() else base_dir / folder).resolve()


def _robot(value: str, base_dir: Path, fail) -> robots.RobotModel:
    """A bundled robot by a bare name, or the folder ``robocosim robot derive`` wrote when
    the value is a path (:func:`is_path`; relative to the scenario file)."""
    bundled = ", ".join(robots.bundled_names())
    if not is_path(value):
        if value in robots.bundled_names():
            if (base_dir / value / "model.toml").is_file():
                fail("robot", f"{value!r} is a bundled robot, and {base_dir / value} is a "
                              f"derived folder too; write \"./{value}\" for the folder (a "
                              "bare name means a bundled robot)")
            return robots.get(value)
        hint = (f"; for the folder {base_dir / value}, write \"./{value}\" (a bare name means "
                "a bundled robot)") if (base_dir / value).is_dir() else ""
        fail("robot", f"{value!r} is not a bundled robot ({bundled}){hint}")
    folder = robot_folder(value, base_dir)
    if not (folder / "model.toml").is_file():
        fail("robot", f"{value!r}: no folder written by robocosim robot derive there (no "
                      f"{folder}/model.toml); a bare name means a bundled robot ({bundled})")
    try:
        return robots.load(folder)
    except DescriptionError as exc:
        fail("robot", str(exc))


def _timing(top: dict, raw: Mapping, data: dict, fail) -> None:
    data["duration"], data["step"], data["start_time"] = (
        top["duration"], top["step"], top["start_time"])
    steps = data["duration"] / data["step"]
    if abs(steps - round(steps)) > 1e-9 * max(1.0, steps):
        fail("duration", f"expected a whole number of steps of {data['step']} s, got "
                         f"{data['duration']} s = {steps:.6g} steps")
    t0, t1 = data["start_time"], data["start_time"] + data["duration"]
    window = top["error_window"] or [t0 + 0.6 * data["duration"], t1]
    if not (t0 <= window[0] < window[1] <= t1 + 1e-12):
        fail("error_window", f"expected start < end within the run [{t0}, {t1}] s, "
                             f"got {raw.get('error_window', window)}")
    data["error_window"] = [float(window[0]), float(window[1])]


def _plant(table: dict, fail) -> dict:
    plant = read_all(table, keys.PLANT, fail, "plant.")
    # the interface stays out of the resolved table unless given (auto)
    out = {k: plant[k] for k in ("fmu", "fmi_version", "ports", "isolate", "step_timeout_s")}
    if plant["interface"] is not None:
        out["interface"] = plant["interface"]
    for key, value in plant["parameters"].items():
        if isinstance(value, bool):
            continue
        if not isinstance(value, (int, float)) or not math.isfinite(value):
            fail(f"plant.parameters.{key}", f"expected a finite number or a boolean, "
                                            f"got {value!r}")
    out["parameters"] = dict(plant["parameters"])
    return out


def _law(table: dict, model, fail):
    spec = laws.get(keys.LAW_NAME.read(table, fail, "law."))
    gains = {k: v for k, v in table.items() if k != "name"}
    params = spec.parameters(model, gains, lambda key, message: fail(f"law.{key}", message))
    return spec, params, {"name": spec.name, **gains}


def _initial(table: dict, model, spec, fail):
    ctx = {"n": model.n, "m": model.m, "p_d": model.n_ad, "p_k": model.n_ak}
    unknown(table, keys.INITIAL, fail, "initial.")
    read = {k.name: k for k in keys.INITIAL}
    q0 = np.asarray(read["q"].read(table, fail, "initial.", ctx))
    qd0 = np.asarray(read["qd"].read(table, fail, "initial.", ctx) or [0.0] * model.n)
    ahat_k = np.asarray(read["ahat_k"].read(table, fail, "initial.", ctx))
    resolved = {"q": q0.tolist(), "qd": qd0.tolist(), "ahat_k": ahat_k.tolist()}
    if not spec.adapts_dynamics:
        if "ahat_d" in table:
            fail("initial.ahat_d", f"{spec.name} adapts no dynamic parameters; remove it")
        return q0, qd0, ahat_k, resolved
    ahat_d = np.asarray(read["ahat_d"].read(table, fail, "initial.", ctx)
                        or [0.0] * model.n_ad)
    resolved["ahat_d"] = ahat_d.tolist()
    return q0, qd0, np.concatenate([ahat_d, ahat_k]), resolved
