"""``robocosim check FMU [--ports MAP]``: the FMU doctor (:mod:`cosim.doctor`)."""

from __future__ import annotations

import argparse
import textwrap

WIDTH = 100


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("check", help="check that a plant FMU runs here through its port map",
                       description="Static checks (archive, fmpy validation, interface, "
                                   "binary, mapped variables, units) and dynamic ones (in a "
                                   "worker process: instantiate, step, free and instantiate "
                                   "again, identical runs, cost per step, finite outputs). "
                                   "Exit 0 only when all pass.")
    p.add_argument("fmu", help="path to an .fmu file")
    p.add_argument("--ports", metavar="MAP", help="its port map (default: the bundled plant's)")
    p.add_argument("--interface", choices=("auto", "CoSimulation", "ModelExchange"),
                   default="auto", help="which interface to check (default: Co-Simulation "
                                        "when the FMU has it)")
    p.add_argument("--mode", choices=("torque", "velocity"),
                   help="command to drive it with (default: torque when the map has tau)")
    p.add_argument("--step", type=float, metavar="S",
                   help="communication step in seconds (default: the FMU's, else 0.005)")
    p.add_argument("--cost-steps", type=int, default=1000, metavar="N",
                   help="steps timed for the cost per step (default 1000)")
    p.set_defaults(func=run)
    return p


def render(rows) -> str:
    """The report: one line per check, what to do under each failure, a summary line."""
    name_w = max(len(r.check) for r in rows)
    lines = [f"{'result':<6}  {'check':<{name_w}}  detail"]
    indent = " " * (8 + name_w + 2)
    for r in rows:
        body = textwrap.wrap(r.detail, WIDTH - len(indent)) or [""]
        lines.append(f"{r.status:<6}  {r.check:<{name_w}}  {body[0]}")
        lines += [indent + more for more in body[1:]]
        if r.todo:
            todo = textwrap.wrap("what to do: " + r.todo, WIDTH - len(indent))
            lines += [indent + t for t in todo]
    counts = {s: sum(r.status == s for r in rows) for s in ("pass", "FAIL", "skip")}
    lines.append(f"{counts['pass']} passed, {counts['FAIL']} failed, {counts['skip']} skipped")
    return "\n".join(lines)


def run(args) -> int:
    from pathlib import Path

    from cosim.doctor import Options, diagnose, passed
    from robocosim.errors import ScenarioError

    if args.step is not None and not args.step > 0:
        raise ScenarioError(f"--step {args.step}: expected a positive number of seconds")
    if args.cost_steps < 1:
        raise ScenarioError(f"--cost-steps {args.cost_steps}: expected at least 1")
    options = Options(ports=Path(args.ports) if args.ports else None,
                      interface=args.interface, mode=args.mode, step=args.step,
                      cost_steps=args.cost_steps)
    rows = diagnose(args.fmu, options)
    print(render(rows))
    return 0 if passed(rows) else 1
