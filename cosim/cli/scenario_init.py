"""``robocosim scenario init DIR --law LAW [--out FILE]``: a runnable scenario for a derived
robot (the circle, initial pose, estimates and gains of :mod:`cosim.scenario.init`)."""

from __future__ import annotations

import argparse
import os
from pathlib import Path


def add_action(actions) -> argparse.ArgumentParser:
    p = actions.add_parser(
        "init", help="write a runnable scenario for a derived robot",
        description="A scenario for the robot of DIR (a folder robot derive wrote) on its own "
                    "plant FMU: a circle inside the workspace away from singularities (in the "
                    "plane of the first two task coordinates), a start a few centimetres off "
                    "it, kinematic estimates off by a stated fraction, dynamic ones 0 (half the "
                    "truth for the estimated-inertia law), and gains from the linear "
                    "analysis for --rate; the scenario is run on DIR's plant before it is "
                    "written, and one that does not converge is tried with lower gains, "
                    "then refused.")
    p.add_argument("robot", metavar="DIR", help="a folder written by robocosim robot derive")
    p.add_argument("--law", required=True, help="the control law (robocosim scenario show ... "
                   "lists them in docs/scenario-keys.md)")
    p.add_argument("--out", metavar="FILE", help="write the scenario here (default: print it)")
    p.add_argument("--rate", type=float, default=5.0, help="decay rate of the task error the "
                   "gains are designed for (1/s, default 5)")
    p.add_argument("--kinematic-error", type=float, default=0.2, metavar="FRACTION",
                   help="each initial kinematic estimate off by +-FRACTION (default 0.2)")
    p.add_argument("--offset", type=float, default=0.03, metavar="M",
                   help="initial distance from the trajectory's start (m, default 0.03)")
    p.add_argument("--duration", type=float, default=10.0, help="run length (s, default 10)")
    p.add_argument("--fmi-version", choices=("2.0", "3.0"), default="2.0",
                   help="which of DIR's plant FMUs the scenario runs (default 2.0)")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    from cosim import api
    from cosim.plant.derived import PORTS, fmu_path
    from cosim.scenario import init, loads
    from cosim.scenario.resolve import is_path
    from robocosim.errors import ScenarioError

    folder = Path(args.robot).resolve()
    if not (folder / "model.toml").is_file():
        raise ScenarioError(f"{args.robot}: expected a folder written by robocosim robot "
                            "derive (with model.toml)")
    for name in ("rate", "offset", "duration"):
        if not getattr(args, name) > 0:
            raise ScenarioError(f"--{name}: expected a positive number, got "
                                f"{getattr(args, name)}")
    if not 0 <= args.kinematic_error < 1:
        raise ScenarioError(f"--kinematic-error: expected a fraction in [0, 1), got "
                            f"{args.kinematic_error}")
    out = Path(args.out).resolve() if args.out else None
    base = out.parent if out else Path.cwd()
    def rel(p) -> str:
        """A path relative to the scenario, in a form that cannot be read as a bundled
        robot's name (cosim.scenario.resolve.is_path)."""
        text = os.path.relpath(p, base)
        return text if is_path(text) else f"./{text}"

    options = init.InitOptions(args.law, args.rate, args.kinematic_error, args.offset,
                               args.duration)
    refs = (rel(folder), rel(fmu_path(folder, args.fmi_version)), rel(folder / PORTS))
    text, check = api.init_scenario(folder, options, refs, base)
    loads(text, str(out or "<scenario init>"), base)  # refuse what would not run
    if out is None:
        print(text, end="")
    else:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text)
        print(f"wrote {out}: checked by a run on the robot's plant, "
              f"{1e3 * check['start_err_m']:.3g} mm at the start, at most "
              f"{1e3 * check['tail_err_m']:.3g} mm over the last quarter")
    return 0
