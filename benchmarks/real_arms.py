"""python -m benchmarks.real_arms [--quick]: the UR5 and the Panda as example-robot-data ships
them, one table row per arm, measured in one run.

For each arm: `robocosim robot derive` in a fresh process into an empty cache (cold) and
again (cached), with the child's peak RSS; p_k and p_d; the largest difference from
Pinocchio (needs ``pin``) over random states of f, J, M, C qd + g, g and
Y_d(q, qd, qd, qdd) a_d against RNEA; Controller I's C law step (through its Python
binding) against the paper's 2-joint arm; and `robocosim scenario init --law controller1`
with the run it checks: the task error at the start and its largest value over the last
quarter. Nothing here asserts: the machine is shared; read the ratios.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.per_step import H, median_us

ARMS = {
    "ur5 (position)": ("ur_description/urdf/ur5_robot.urdf", ["--tip", "tool0", "--task", "x,y,z"]),
    "ur5 (pose)": ("ur_description/urdf/ur5_robot.urdf",
                   ["--tip", "tool0", "--task", "x,y,z,rx,ry,rz"]),
    "panda (position)": ("panda_description/urdf/panda.urdf",
                         ["--tip", "panda_hand_tcp", "--task", "x,y,z"]),
}


def _erd() -> Path:
    import cmeel

    return Path(cmeel.__file__).resolve().parent.parent / "cmeel.prefix" / "share" / \
        "example-robot-data" / "robots"


def _robocosim() -> list[str]:
    return [str(Path(sys.executable).with_name("robocosim"))]


def derive(urdf: Path, flags: list[str], out: Path, cache: Path) -> tuple[float, float]:
    """(wall s, peak RSS MB) of `robocosim robot derive` in a fresh process."""
    env = dict(os.environ, ROBOCOSIM_CACHE_DIR=str(cache))
    code = ("import resource, subprocess, sys, time; t = time.perf_counter(); "
            "subprocess.run(sys.argv[1:], check=True, capture_output=True); "
            "print(time.perf_counter() - t, "
            "resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    out_text = subprocess.run([sys.executable, "-c", code, *_robocosim(), "robot", "derive",
                               str(urdf), *flags, "--out", str(out)], env=env, check=True,
                              capture_output=True, text=True).stdout.split()
    return float(out_text[0]), float(out_text[1]) / 1024.0


def oracle_errors(urdf: Path, folder: Path, samples: int) -> dict[str, float] | None:
    try:
        from tests.controller.robots.pinocchio_oracle import Oracle
    except ImportError:
        return None
    from controller import robots
    from controller.robots import description

    model = robots.load(folder)
    chain = description.read(folder / "description.toml")
    oracle = Oracle(str(urdf), chain)
    a_d, a_k = model.true_parameters()
    rng = np.random.default_rng(3)
    worst = dict.fromkeys(("f", "J", "M", "C qd + g", "g", "Y_d a_d - RNEA"), 0.0)
    for _ in range(samples):
        q, qd, qdd = (rng.uniform(-np.pi, np.pi, model.n), rng.normal(size=model.n),
                      rng.normal(size=model.n))
        got = {"f": model.fkine(q, a_k)[:model.m_pos], "J": model.jacobian(q, a_k),
               "M": model.inertia(q, a_d),
               "C qd + g": model.coriolis(q, qd, a_d) @ qd + model.gravity(q, a_d),
               "g": model.gravity(q, a_d), "Y_d a_d - RNEA": model.Y_d(q, qd, qd, qdd) @ a_d}
        want = {"f": oracle.fkine(q), "J": oracle.jacobian(q), "M": oracle.inertia(q),
                "C qd + g": oracle.bias(q, qd), "g": oracle.gravity(q),
                "Y_d a_d - RNEA": oracle.rnea(q, qd, qdd)}
        for key in worst:
            worst[key] = max(worst[key], float(np.abs(np.asarray(got[key])
                                                      - np.asarray(want[key])).max()))
    return worst


def law_step_us(scenario_file: Path, number: int, repeat: int) -> float:
    from controller.native.laws import law_step
    from cosim import api

    sc = api.load_scenario(scenario_file)
    n, m = sc.model.n, sc.model.m
    y = np.zeros(sc.params.robot.n * 2 + sc.model.m_pos + 4 * sc.model.orientation + m)
    y[:n] = sc.q0
    y[2 * n:2 * n + sc.model.m_pos] = sc.model.fkine(sc.q0, sc.theta0[-sc.model.data.p_k:])[
        :sc.model.m_pos]
    if sc.model.orientation:
        y[2 * n + sc.model.m_pos] = 1.0
    r = sc.trajectory.sample(0.0)[0]
    theta, nxt = sc.theta0.copy(), np.empty_like(sc.theta0)
    u, diag = np.empty(n), np.empty(2 * m + n + 2)
    return median_us(lambda: law_step(sc.params, theta, y, r, H, u, nxt, diag), number, repeat)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.real_arms", description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer states and repetitions")
    args = parser.parse_args(argv)
    number, repeat, samples = (2000, 3, 5) if args.quick else (20000, 7, 20)
    erd = _erd()
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        base = law_step_us("controller1", number, repeat)
        for label, (relative, flags) in ARMS.items():
            urdf = erd / relative
            key = label.split()[0] + ("_pose" if "pose" in label else "")
            cache = tmp / f"cache-{key}"
            cold, cold_mb = derive(urdf, flags, tmp / key, cache)
            cached, cached_mb = derive(urdf, flags, tmp / f"{key}-again", cache)
            from controller import robots

            model = robots.load(tmp / key)
            scen = tmp / f"{key}.toml"
            t0 = time.perf_counter()
            init = subprocess.run([*_robocosim(), "scenario", "init", str(tmp / key), "--law",
                                   "controller1", "--out", str(scen)], capture_output=True,
                                  text=True, env=dict(os.environ, ROBOCOSIM_CACHE_DIR=str(cache)))
            init_s = time.perf_counter() - t0
            rows[label] = {
                "joints": model.n, "task": model.m, "p_k": model.data.p_k, "p_d": model.data.p_d,
                "derive_cold_s": cold, "derive_cold_mb": cold_mb, "derive_cached_s": cached,
                "derive_cached_mb": cached_mb, "oracle": oracle_errors(urdf, tmp / key, samples),
                "law_step_us": law_step_us(scen, number, repeat) if scen.exists() else None,
                "init": (init.stdout + init.stderr).strip().splitlines()[-1:],
                "init_s": init_s}
    print(f"Controller I law step on the paper's 2-joint arm: {base:.2f} us (C, from Python)")
    for label, row in rows.items():
        print(f"{label}: {row['joints']} joints, m = {row['task']}, p_k {row['p_k']}, "
              f"p_d {row['p_d']}")
        print(f"  derive cold {row['derive_cold_s']:.2f} s ({row['derive_cold_mb']:.0f} MB), "
              f"cached {row['derive_cached_s']:.2f} s ({row['derive_cached_mb']:.0f} MB)")
        if row["oracle"]:
            print("  against Pinocchio, max |difference|: " + ", ".join(
                f"{k} {v:.1e}" for k, v in row["oracle"].items()))
        if row["law_step_us"] is not None:
            print(f"  Controller I law step {row['law_step_us']:.2f} us, "
                  f"{row['law_step_us'] / base:.2f}x the 2-joint arm")
        print(f"  scenario init ({row['init_s']:.1f} s): {' '.join(row['init'])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
