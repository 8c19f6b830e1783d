"""Generated plant FMUs and C libraries of the test arms (tests/controller/robots/urdfs):
fmpy validates both FMI versions, FMI 2.0 and 3.0 agree, the open loop agrees with
Pinocchio's ABA under the same held torques (RK4 at 1 ms) over 2 s, the Python twin agrees
with the FMU, and the C library computes what the numba kernels compute."""

from __future__ import annotations

import ctypes
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.validation import validate_fmu

from controller import robots
from fmus.build import find_compiler
from fmus.generate import identifier, plant_folder
from fmus.generate.bundled import BUNDLED, generate
from fmus.twin import PlantTwin
from tests.controller.robots.arms import CASES, derived
from tests.fmus.harness import BuiltFmu, Plant

H, SOLVER = 0.005, 0.001
DURATION = 2.0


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


def test_open_loop_agrees_with_pinocchio_aba_over_2_s(arm):
    y = run_fmu(arm, "2.0")
    ref = run_aba(arm)
    n = arm.d.model.n
    assert np.ptp(y[:, :n], axis=0).max() > 0.1  # the torques really move the arm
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


def test_c_library_computes_what_the_numba_kernels_compute(arm, tmp_path):
    lib = tmp_path / f"lib{arm.ident}.so"
    subprocess.run([*find_compiler(), "-O2", "-shared", "-fPIC", "-Wall", "-Wextra", "-Werror",
                    str(arm.folder / "c" / f"{arm.ident}.c"), "-o", str(lib), "-lm"],
                   check=True, timeout=120)
    c = ctypes.CDLL(str(lib))
    m, tok = arm.d.model, arm.d.model.token
    n, pk, pd = m.n, m.n_ak, m.n_ad
    a_d, a_k = arm.d.a_d, arm.d.a_k
    rng = np.random.default_rng(3)

    def call(name, shape, *args):
        out = np.zeros(shape)
        arrays = [np.ascontiguousarray(a, float) for a in args]
        getattr(c, f"{arm.ident}_{name}")(*[a.ctypes.data_as(ctypes.c_void_p)
                                            for a in arrays + [out]])
        return out

    for _ in range(5):
        q, qd, z, zd = (rng.normal(size=n) for _ in range(4))
        pairs = [
            (call("fkine", n, q, a_k), robots.fkine(tok, q, a_k)),
            (call("jacobian", (n, n), q, a_k), robots.jacobian(tok, q, a_k)),
            (call("jacobian_dot", (n, n), q, qd, a_k), robots.jacobian_dot(tok, q, qd, a_k)),
            (call("Y_k", (n, pk), q, z), robots.Y_k(tok, q, z)),
            (call("Y_d", (n, pd), q, qd, z, zd), robots.Y_d(tok, q, qd, z, zd)),
            (call("inertia", (n, n), q, a_d), robots.inertia(tok, q, a_d)),
            (call("coriolis", (n, n), q, qd, a_d), robots.coriolis(tok, q, qd, a_d)),
            (call("gravity", n, q, a_d), robots.gravity(tok, q, a_d)),
        ]
        for got, expected in pairs:  # the same operations: the same bits
            np.testing.assert_array_equal(got, expected)
    physical = np.array([p.value for p in arm.d.chain.parameters])
    got_d, got_k = np.zeros(pd), np.zeros(pk)
    c[f"{arm.ident}_parameters"](*[x.ctypes.data_as(ctypes.c_void_p)
                                   for x in (physical, got_d, got_k)])
    np.testing.assert_allclose(got_d, a_d, rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(got_k, a_k, rtol=1e-14, atol=1e-14)


@pytest.mark.parametrize("name", sorted(BUNDLED))
def test_bundled_model_folders_are_what_the_generator_prints(name, tmp_path):
    """fmus/Planar2R is generated (python -m fmus.generate.bundled): it must not drift."""
    generate(name, tmp_path)
    folder = Path(__file__).resolve().parents[2] / "fmus" / name
    assert sorted(p.name for p in folder.iterdir()) == sorted(p.name for p in tmp_path.iterdir())
    for path in tmp_path.iterdir():
        assert (folder / path.name).read_bytes() == path.read_bytes(), (
            f"fmus/{name}/{path.name} is stale: run python -m fmus.generate.bundled")
