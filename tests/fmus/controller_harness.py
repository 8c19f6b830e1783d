"""Build controller FMUs from the bundled scenarios and drive them through fmpy, for the tests
of fmus/controller. Each (scenario, overrides, trajectory, FMI version) is built once per
session (:class:`ControllerBuilds`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description

from cosim import scenario as scenarios
from cosim.ssp.export import controller_spec as spec_of
from fmus.controller import build_controller
from fmus.controller.table import command_names, measurement_names, reference_names
from tests.fmus.harness import BuiltFmu, Plant


class ControllerBuilds:
    """Controller FMUs built on demand into one folder, each once."""

    def __init__(self, root: Path):
        self.root, self._built = root, {}

    def get(self, name: str, version: str = "2.0", overrides: dict | None = None,
            reference_inputs: bool = False) -> "BuiltController":
        key = (name, version, repr(sorted((overrides or {}).items())), reference_inputs)
        if key not in self._built:
            sc = scenarios.load(name, overrides or {})
            folder = self.root / f"c{len(self._built)}"
            path = build_controller(spec_of(sc, reference_inputs), folder, version)
            unzipdir = extract(str(path), unzipdir=str(folder / "x"))
            self._built[key] = BuiltController(version, path, Path(unzipdir),
                                               read_model_description(str(path)), sc)
        return self._built[key]


class BuiltController(BuiltFmu):
    """A built controller FMU and the scenario it came from."""

    def __init__(self, version, path, unzipdir, description, scenario):
        super().__init__(version, path, unzipdir, description)
        object.__setattr__(self, "scenario", scenario)

    @property
    def n(self) -> int:
        return self.scenario.model.n

    @property
    def command(self) -> list[str]:
        return command_names(self.n, self.scenario.law.command)

    @property
    def estimates(self) -> list[str]:
        return [v.name for v in self.description.modelVariables
                if v.causality == "output" and v.name.startswith("ahat_")]


class Controller(Plant):
    """One controller instance: set y (and r), read the command and the estimates, step."""

    def set_y(self, y) -> None:
        self.set_reals(dict(zip(measurement_names(self.fmu.n), map(float, y))))

    def set_r(self, r) -> None:
        self.set_reals(dict(zip(reference_names(self.fmu.n), map(float, r))))

    def command(self) -> np.ndarray:
        return self.get_reals(self.fmu.command)

    def estimates(self) -> np.ndarray:
        return self.get_reals(self.fmu.estimates)

    def diagnostics(self) -> np.ndarray:
        n = self.fmu.n
        names = ([f"dx{i}" for i in range(1, n + 1)] + [f"dxd{i}" for i in range(1, n + 1)]
                 + [f"s{i}" for i in range(1, n + 1)] + ["det_J_hat"])
        return np.r_[self.get_reals(names), self.get_integers(["projected"])]

    def get_integers(self, names) -> np.ndarray:
        getter = self.slave.getInteger if self.fmu.version == "2.0" else self.slave.getInt32
        return np.array(getter(self._vrs(names)))

    def status(self) -> int:
        return int(self.get_integers(["status"])[0])
