"""The hand-written planar2r library (tests/fmus/oracles/planar2r_c) gives the bits of the
hand-written Python model (tests/controller/robots/oracles): each function, on random states
and parameters. The controller FMU links the generated library instead."""

from __future__ import annotations

import ctypes
import subprocess
from pathlib import Path

import numpy as np
import pytest

from controller import robots
from tests.controller.robots.oracles import planar2r
from fmus.build import find_compiler

STANDIN_DIR = Path(__file__).resolve().parent / "oracles" / "planar2r_c"
DOUBLES = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    out = tmp_path_factory.mktemp("robotlib") / "libplanar2r.so"
    subprocess.run([*find_compiler(), "-O2", "-shared", "-fPIC", "-ffp-contract=off",
                    "-Wall", "-Wextra", "-Werror", str(STANDIN_DIR / "planar2r.c"), "-o", str(out),
                    "-lm"], check=True, capture_output=True, timeout=120)
    return ctypes.CDLL(str(out))


def call(library, name, shape, *args):
    fn = getattr(library, f"planar2r_{name}")
    fn.argtypes = [DOUBLES] * (len(args) + 1)
    fn.restype = None
    out = np.empty(shape)
    fn(*[np.ascontiguousarray(a, float) for a in args], out)
    return out


def test_every_function_gives_the_python_models_bits(library):
    token, rng = planar2r.MODEL.token, np.random.default_rng(3)
    for _ in range(200):
        q, qd, z, zd = (rng.uniform(-4, 4, 2) for _ in range(4))
        a_k, a_d = rng.uniform(-3, 5, 3), rng.uniform(-10, 50, 4)
        pairs = [
            (call(library, "fkine", 2, q, a_k), robots.fkine(token, q, a_k)),
            (call(library, "jacobian", (2, 2), q, a_k), robots.jacobian(token, q, a_k)),
            (call(library, "jacobian_dot", (2, 2), q, qd, a_k),
             robots.jacobian_dot(token, q, qd, a_k)),
            (call(library, "Y_k", (2, 3), q, z), robots.Y_k(token, q, z)),
            (call(library, "Y_d", (2, 4), q, qd, z, zd), robots.Y_d(token, q, qd, z, zd)),
            (call(library, "inertia", (2, 2), q, a_d), robots.inertia(token, q, a_d)),
            (call(library, "coriolis", (2, 2), q, qd, a_d), robots.coriolis(token, q, qd, a_d)),
            (call(library, "gravity", 2, q, a_d), robots.gravity(token, q, a_d)),
        ]
        for got, want in pairs:
            np.testing.assert_array_equal(got, want)


def test_the_parameter_map_gives_the_python_models_a_d_and_a_k(library):
    fn = library.planar2r_parameters
    fn.argtypes, fn.restype = [DOUBLES] * 3, None
    rng = np.random.default_rng(5)
    names = list(planar2r.PHYSICAL_DEFAULTS)
    for scale in [np.ones(len(names))] + [rng.uniform(0.5, 2.0, len(names)) for _ in range(20)]:
        physical = {k: planar2r.PHYSICAL_DEFAULTS[k] * s for k, s in zip(names, scale)}
        a_d, a_k = np.empty(4), np.empty(3)
        fn(np.array([physical[k] for k in names]), a_d, a_k)
        want_d, want_k = planar2r.MODEL.true_parameters(physical)
        np.testing.assert_array_equal(a_d, want_d)
        np.testing.assert_array_equal(a_k, want_k)
