"""python -m benchmarks.robots [--quick]: robots from descriptions, as ratios in one run.

Targets (issue 12): deriving a 3-DOF spatial arm under 60 s and instant from the cache; the
generated 2-DOF kernels no slower than the hand-written ones; a 3-DOF Controller I step
within 2x a 2-DOF one; a generated plant FMU step within 2x the hand-written one. Nothing
here asserts: the machine is shared; read the ratios, measured side by side.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.per_step import H, median_us, raw_fmpy

ROOT = Path(__file__).resolve().parents[1]


def derive_times() -> dict[str, float]:
    """Wall time (s) of deriving the bundled elbow3r (3-DOF spatial, under gravity) into an
    empty cache, and of the same call again (served from the cache)."""
    from controller.robots import description
    from controller.robots.derive import cache
    from controller.robots.loading import DESCRIPTIONS

    with tempfile.TemporaryDirectory() as tmp:
        os.environ[cache.CACHE_VARIABLE] = tmp
        chain = description.read(DESCRIPTIONS / "elbow3r.toml")
        t0 = time.perf_counter()
        cache.derived_folder(chain)
        cold = time.perf_counter() - t0
        t0 = time.perf_counter()
        cache.derived_folder(description.read(DESCRIPTIONS / "elbow3r.toml"))
        warm = time.perf_counter() - t0
        del os.environ[cache.CACHE_VARIABLE]
    return {"cold_s": cold, "cached_s": warm}


def _loop(kernel, nargs: int):
    """A compiled loop calling ``kernel`` n times (q nudged each time, so that nothing is
    hoisted out of the loop); returns a sum of one output entry, so nothing is dropped."""
    import numba

    if nargs == 2:
        @numba.njit
        def loop(q, b, n):
            q = q.copy()
            acc = 0.0
            for _ in range(n):
                q[0] += 1e-9
                acc += kernel(q, b).ravel()[0]
            return acc
    elif nargs == 3:
        @numba.njit
        def loop(q, b, c, n):
            q = q.copy()
            acc = 0.0
            for _ in range(n):
                q[0] += 1e-9
                acc += kernel(q, b, c).ravel()[0]
            return acc
    else:
        @numba.njit
        def loop(q, b, c, d, n):
            q = q.copy()
            acc = 0.0
            for _ in range(n):
                q[0] += 1e-9
                acc += kernel(q, b, c, d).ravel()[0]
            return acc
    return loop


def kernel_costs(number: int, repeat: int) -> dict[str, dict[str, float]]:
    """Each kernel of the generated planar2r and of the hand-written oracle, called from a
    compiled loop with the same arguments (ns per call, median over ``repeat`` loops)."""
    from controller import robots
    from controller.robots.base import _kernels_of
    sys.path.insert(0, str(ROOT))
    from tests.controller.robots.oracles import planar2r as hand

    derived = robots.get("planar2r")
    rng = np.random.default_rng(0)
    q, qd, z, zd = (rng.normal(size=2) for _ in range(4))
    a_d, a_k = derived.true_parameters()
    args = {"fkine": (q, a_k), "jacobian": (q, a_k), "jacobian_dot": (q, qd, a_k),
            "Y_k": (q, z), "Y_d": (q, qd, z, zd), "inertia": (q, a_d),
            "coriolis": (q, qd, a_d), "gravity": (q, a_d)}
    out = {}
    calls = 100 * number
    for name, a in args.items():
        costs = {}
        for label, kernel in (("generated", getattr(_kernels_of(derived.token), name)),
                              ("hand", getattr(hand.KERNELS, name))):
            loop = _loop(kernel, len(a))
            loop(*a, 10)
            costs[f"{label}_ns"] = 1e3 * median_us(lambda: loop(*a, calls), 1, repeat) / calls
        out[name] = costs
    return out


def law_step(robot, number: int, repeat: int) -> float:
    """Controller I's compiled step on ``robot`` (a bundled name or a RobotModel) at a
    generic state (us)."""
    from controller import laws, robots
    from controller._jit import compiled_for

    model = robots.get(robot) if isinstance(robot, str) else robot
    n = model.n
    params = laws.get("controller1").make_params(model, K=30.0, alpha=10.0, beta=0.5,
                                                 Gamma_d=200.0, Gamma_k=300.0)
    a_d, a_k = model.true_parameters()
    q = np.linspace(0.3, 0.9, n)
    y = np.r_[q, np.zeros(n), robots.fkine(model.token, q, a_k) + 0.01, np.zeros(n)]
    r = np.r_[robots.fkine(model.token, q, a_k), 0.1 * np.ones(n), np.zeros(n)]
    theta = np.r_[np.zeros(model.n_ad), 1.2 * a_k]
    nxt, u, diag = np.empty_like(theta), np.empty(n), np.empty(3 * n + 2)
    call = (params, theta, y, r, H, u, nxt, diag)
    entry = compiled_for(laws.base._KERNELS[type(params)], *call)
    return median_us(lambda: entry(*call), number, repeat)


def plant_steps(number: int, repeat: int) -> dict[str, float]:
    """Raw fmpy stepping of the generated bundled plant and of the hand-written one (us)."""
    from fmus.build import build_fmu
    from fmus.bundled import ensure_bundled

    with tempfile.TemporaryDirectory() as tmp:
        hand = build_fmu(ROOT / "tests" / "fmus" / "models" / "Planar2RHand", tmp, "2.0")
        generated = ensure_bundled("2.0")
        return {"generated_us": raw_fmpy(generated, number, repeat),
                "hand_us": raw_fmpy(hand, number, repeat),
                "generated_again_us": raw_fmpy(generated, number, repeat)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.robots", description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args(argv)
    number, repeat = (2000, 5) if args.quick else (20000, 15)
    d = derive_times()
    print(f"derive elbow3r (3-DOF spatial): {d['cold_s']:.2f} s cold, {d['cached_s']:.4f} s "
          f"from the cache ({d['cold_s'] / d['cached_s']:.0f}x) (target < 60 s, instant)")
    print("planar2r kernels, generated vs hand-written (ns per call in a compiled loop)")
    for name, t in kernel_costs(number, repeat).items():
        print(f"  {name:14s} {t['generated_ns']:7.1f} {t['hand_ns']:7.1f}   "
              f"{t['generated_ns'] / t['hand_ns']:5.2f}x (target <= 1x)")
    sys.path.insert(0, str(ROOT))
    from tests.controller.robots.oracles import planar2r as hand

    two, three = law_step("planar2r", number, repeat), law_step("elbow3r", number, repeat)
    by_hand = law_step(hand.MODEL, number, repeat)
    print(f"Controller I step: 2-DOF {two:.3f} us, 3-DOF {three:.3f} us, "
          f"{three / two:.2f}x (target <= 2x); 2-DOF on the hand-written kernels "
          f"{by_hand:.3f} us ({two / by_hand:.2f}x)")
    p = plant_steps(number // 4, repeat)
    gen = 0.5 * (p["generated_us"] + p["generated_again_us"])
    print(f"plant FMU step (raw fmpy, 5 ms = 5 RK4 steps): generated {gen:.2f} us "
          f"({p['generated_us']:.2f}, {p['generated_again_us']:.2f}), hand-written "
          f"{p['hand_us']:.2f} us, {gen / p['hand_us']:.2f}x (target <= 2x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
