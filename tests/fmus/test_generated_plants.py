"""Generated plant FMUs of the test arms (tests/controller/robots/arms.py, the UR5 and the
Panda included): fmpy validates both FMI versions, FMI 2.0 and 3.0 agree, the open loop
agrees with Pinocchio's ABA under the same held torques (RK4 at 1 ms) over DURATION, the
Python twin agrees with the FMU, generation is deterministic and no name of the description
reaches the C but through its escaping."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from tests.validation import validate_fmu

from controller.robots.derive import store
from controller.robots.loading import model_of
from fmus.generate import identifier, plant_folder, write_sources
from fmus.twin import PlantTwin
from tests.controller.robots.arms import CASES, derived
from tests.fmus.harness import BuiltFmu, Plant

H, SOLVER = 0.005, 0.001
DURATION = 0.5


class Arm:
    """A test arm with its plant folder and both FMUs, extracted."""

    def __init__(self, name: str, tmp: Path):
        self.d = derived(name)
        _, self.folder = plant_folder(self.d.chain)
        self.ident = identifier(self.d.chain.name)
        self.fmus = {}
        for version, sub in (("2.0", "fmi2"), ("3.0", "fmi3")):
            path = self.folder / sub / f"{self.ident}.fmu"
            unzip = extract(str(path), unzipdir=str(tmp / f"{name}-{sub}"))
            self.fmus[version] = BuiltFmu(version, path, unzip, read_model_description(str(path)))

    def names(self, prefix: str) -> list[str]:
        """tau1.., q1.., qd1.. of this arm's plant."""
        return [f"{prefix}{i + 1}" for i in range(self.d.model.n)]


_ARMS: dict[str, Arm] = {}


@pytest.fixture(params=sorted(CASES), scope="module")
def arm(request, tmp_path_factory) -> Arm:
    if request.param not in _ARMS:
        _ARMS[request.param] = Arm(request.param, tmp_path_factory.mktemp(request.param))
    return _ARMS[request.param]


def torques(arm: Arm, k: int) -> np.ndarray:
    """Held torques of step k: gravity at the start pose plus a slow swing (N.m or N)."""
    n = arm.d.model.n
    q0 = np.full(n, 0.3)
    base = arm.d.oracle.gravity(q0)
    t = k * H
    return base + 0.5 * np.sin(1.3 * t + np.arange(n)) * np.maximum(1.0, np.abs(base).max() / 10)


def run_fmu(arm: Arm, version: str) -> np.ndarray:
    n = arm.d.model.n
    starts = {f"q{i + 1}_start": 0.3 for i in range(n)}
    plant = Plant(arm.fmus[version], reals=starts).initialize()
    rows = []
    for k in range(round(DURATION / H)):
        plant.set_reals(dict(zip(arm.names("tau"), torques(arm, k))))
        plant.step(k * H, H)
        rows.append(plant.get_reals(arm.names("q") + arm.names("qd")))
    return np.array(rows)


def run_aba(arm: Arm) -> np.ndarray:
    """The same held torques through Pinocchio's ABA, RK4 at the FMU's solver step."""
    n, oracle = arm.d.model.n, arm.d.oracle
    x = np.concatenate([np.full(n, 0.3), np.zeros(n)])
    rows = []

    def f(x, tau):
        return np.concatenate([x[n:], oracle.aba(x[:n], x[n:], tau)])

    for k in range(round(DURATION / H)):
        tau = torques(arm, k)
        for _ in range(round(H / SOLVER)):
            k1 = f(x, tau)
            k2 = f(x + 0.5 * SOLVER * k1, tau)
            k3 = f(x + 0.5 * SOLVER * k2, tau)
            k4 = f(x + SOLVER * k3, tau)
            x = x + SOLVER / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        rows.append(x.copy())
    return np.array(rows)


def test_fmpy_validates_both_fmi_versions(arm):
    for version in ("2.0", "3.0"):
        assert validate_fmu(str(arm.fmus[version].path)) == []


def test_open_loop_agrees_with_pinocchio_aba_over_half_a_second(arm):
    y = run_fmu(arm, "2.0")
    ref = run_aba(arm)
    n = arm.d.model.n
    assert np.ptp(y[:, :n], axis=0).max() > 0.05  # the torques really move the arm
    assert np.abs(y[:, :n] - ref[:, :n]).max() < 1e-8
    assert np.abs(y[:, n:] - ref[:, n:]).max() < 1e-7


def test_fmi2_and_fmi3_give_the_same_trajectory(arm):
    np.testing.assert_array_equal(run_fmu(arm, "2.0"), run_fmu(arm, "3.0"))


def test_twin_agrees_with_the_fmu(arm):
    n = arm.d.model.n
    starts = {f"q{i + 1}_start": 0.3 for i in range(n)}
    twin = PlantTwin(arm.folder / "fmu", arm.d.model, starts)
    y = run_fmu(arm, "3.0")
    for k in range(40):
        twin.set_inputs(tau=torques(arm, k))
        twin.do_step(k * H, H)
        assert np.abs(twin.outputs()[:2 * n] - y[k]).max() < 1e-12


def test_generation_prints_the_same_bytes_twice(arm, tmp_path):
    model, table = model_of(arm.d.folder), store.read_table(arm.d.folder)
    first = write_sources(model, table, tmp_path / "a")
    second = write_sources(model, table, tmp_path / "b")
    names = sorted(p.name for p in first.iterdir())
    assert names == sorted(p.name for p in second.iterdir())
    for name in names:
        assert (first / name).read_bytes() == (second / name).read_bytes(), name


def test_the_generated_c_holds_no_name_of_the_description(arm):
    """Names reach the C only as escaped string literals (the bodies' names, for messages):
    no joint or link name is an identifier, a comment or a field of the generated files."""
    folder = arm.folder / "fmu"
    generated = {p: p.read_text() for p in folder.iterdir()
                 if p.name in ("config.h", "robot_data.h", "robot_data.c")}
    for link in arm.d.chain.links:
        for path, text in generated.items():
            body = text.replace('"' + link.name + '"', "")   # its escaped literal, if any
            assert f" {link.name} " not in body and f"{link.name}_" not in body, (path, link)
