"""A derived folder as a :class:`~controller.robots.base.RobotModel`.

:func:`load` imports the folder's generated ``kernels.py`` (once per digest and process),
registers its token type with its kernels, and builds the model from ``model.toml``.
:func:`bundled` derives a description shipped in ``controller/robots/descriptions`` on
first use (through the cache) and loads it.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np

from controller.robots.base import Kernels, RobotModel, register
from controller.robots.derive import cache, store
from controller.robots import description

DESCRIPTIONS = Path(__file__).resolve().parent / "descriptions"
_LOADED: dict[str, RobotModel] = {}


def bundled_names() -> list[str]:
    return sorted(p.stem for p in DESCRIPTIONS.glob("*.toml"))


def bundled(name: str) -> RobotModel:
    """The bundled robot ``name``, derived on first use."""
    path = DESCRIPTIONS / f"{name}.toml"
    if not path.is_file():
        raise KeyError(f"unknown robot model {name!r}; expected one of {bundled_names()}")
    return load(cache.derived_folder(description.read(path)))


def _import(folder: Path, token: str):
    module_name = f"robocosim_robot_{token}"
    if module_name in sys.modules:
        return sys.modules[module_name]
    spec = importlib.util.spec_from_file_location(module_name, folder / "kernels.py")
    if spec is None or spec.loader is None:
        description.fail(str(folder), "kernels.py", "cannot import it")
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    spec.loader.exec_module(module)
    return module


def load(folder: Path | str) -> RobotModel:
    """The robot model of a derived folder (``robocosim robot derive ... --out DIR``)."""
    folder = Path(folder).resolve()
    for name in store.FILES:
        if not (folder / name).is_file():
            description.fail(str(folder), name, "missing; expected a folder written by "
                                                "`robocosim robot derive`")
    table = store.read_table(folder)
    token = table["token"]
    if token in _LOADED:
        return _LOADED[token]
    module = _import(folder, token)
    token_type = type(module.TOKEN)
    register(token_type, Kernels(module.fkine, module.jacobian, module.jacobian_dot,
                                 module.Y_k, module.Y_d, module.inertia, module.coriolis,
                                 module.gravity))
    defaults = {p["name"]: p["value"] for p in table["physical"]}

    def parameters(physical):
        a_d, a_k = module.parameters(physical)
        return np.asarray(a_d, float), np.asarray(a_k, float)

    model = RobotModel(
        name=table["name"], token=module.TOKEN,
        joint_names=tuple(j["name"] for j in table["joints"]),
        task_names=tuple(table["task"]),
        ak_names=tuple(e["name"] for e in table["a_k"]),
        ad_names=tuple(e["name"] for e in table["a_d"]),
        physical_defaults=defaults, parameters=parameters, folder=str(folder),
        joint_kinds=tuple("prismatic" if j["type"] == "prismatic" else "revolute"
                          for j in table["joints"]))
    _LOADED[token] = model
    return model
