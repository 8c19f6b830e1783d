"""``robocosim robot derive DESCRIPTION --out DIR`` and ``robocosim robot show DIR``."""

from __future__ import annotations

import argparse
from pathlib import Path

from robocosim.errors import DescriptionError

RULE = ("Parameters: every translation written as a nonzero number (joint origins, centres of "
        "mass) and every mass and nonzero inertia entry is a physical parameter; a component "
        "that is exactly 0, every rotation (rpy, joint axes), the joint types and the lock "
        "values are structure. A prismatic joint has an axis scale (true value 1).")


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("robot", help="derive a robot model from a URDF or robot TOML; show one",
                       description="Robots from descriptions: " + RULE)
    actions = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    derive = actions.add_parser(
        "derive", help="derive the model, kernels, C library and plant FMUs into DIR",
        description="Derive a_k, a_d, Y_k, Y_d, M, C, g from DESCRIPTION (a .urdf or a robot "
                    ".toml) and write DIR: the resolved description, model.toml (the robot's "
                    "tables: frames, slots, bases, the maps to a_k and a_d), the plant FMU's "
                    "sources and DIR/fmi2/NAME.fmu, DIR/fmi3/NAME.fmu, and a port map. The same content is derived once "
                    "(cached in $ROBOCOSIM_CACHE_DIR or ~/.cache/robocosim). " + RULE)
    derive.add_argument("description", help="a .urdf file or a robot .toml file")
    derive.add_argument("--out", required=True, metavar="DIR", help="the folder to write")
    derive.add_argument("--joints", metavar="A,B,C", help="the active joints, in chain order "
                        "(default: every movable joint from the base to the tip)")
    derive.add_argument("--lock", metavar="NAME=VALUE,...", help="joints frozen at these "
                        "values (rad or m); other non-active joints are frozen at 0")
    derive.add_argument("--tip", metavar="LINK", help="the link whose origin is the task point")
    derive.add_argument("--tip-offset", metavar="X,Y,Z", help="a task point off the tip's "
                        "origin, in the tip's frame (m): a fixed frame TIP_point is added "
                        "there")
    derive.add_argument("--task", metavar="x,y,z", help="base-frame components of the task "
                        "space: some of x, y, z, then optionally rx,ry,rz (the tip's "
                        "orientation); at most as many as active joints (fewer: a redundant "
                        "arm)")
    derive.add_argument("--gravity", metavar="GX,GY,GZ", help="gravity in the base frame "
                        "(m/s2, default 0,0,-9.81)")
    derive.add_argument("--name", help="the robot's name (default: the description's)")
    derive.set_defaults(func=run_derive)
    show = actions.add_parser("show", help="joints, task and every parameter of a robot",
                              description="Print a derived robot: joints, task, every "
                                          "physical parameter and every a_k and a_d entry with "
                                          "its expression and true value. " + RULE)
    show.add_argument("robot", help="a folder written by robot derive, or a bundled robot")
    show.set_defaults(func=run_show)
    return p


def _names(flag: str, text: str | None):
    if text is None:
        return None
    names = tuple(v.strip() for v in text.split(",") if v.strip())
    if not names:
        raise DescriptionError(f"--{flag}: expected a comma-separated list, got {text!r}")
    return names


def _numbers(flag: str, text: str, count: int | None = None) -> list[float]:
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if not values or (count is not None and len(values) != count):
        raise DescriptionError(f"--{flag}: expected {count or 'some'} comma-separated numbers, "
                               f"got {text!r}")
    return values


def _locks(text: str | None) -> dict[str, float]:
    out = {}
    for item in (text or "").split(","):
        if not item.strip():
            continue
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise DescriptionError(f"--lock: expected NAME=VALUE,..., got {item!r}")
        out[name.strip()] = _numbers("lock", value, 1)[0]
    return out


def options(args):
    from controller.robots.description import Options

    return Options(name=args.name, joints=_names("joints", args.joints), lock=_locks(args.lock),
                   tip=args.tip, task=_names("task", args.task),
                   tip_offset=(tuple(_numbers("tip-offset", args.tip_offset, 3))
                               if args.tip_offset else None),
                   gravity=tuple(_numbers("gravity", args.gravity, 3)) if args.gravity
                   else None)


def run_derive(args) -> int:
    from controller.robots import description
    from cosim.plant.derived import export

    chain = description.read(args.description, options(args))
    out = export(chain, args.out)
    print(f"derived {chain.name} into {out}")
    for line in show_lines(out):
        print(line)
    return 0


def show_lines(folder) -> list[str]:
    from controller import robots
    from controller.robots.derive import store

    # through the checked path: the folder's model.toml must be what its description
    # derives; what is shown is the cache's table, checked field by field
    t = store.read_table(Path(robots.load(folder).folder))
    joints = ", ".join(f"{j['name']} ({j['type']})" for j in t["joints"])
    lines = [f"robot {t['name']} (digest {t['digest']}): {len(t['joints'])} joints {joints}",
             f"  task: the origin of {t['tip']}, components {', '.join(t['task'])} of the base "
             f"frame; gravity {t['gravity']} m/s2",
             f"  p_k = {len(t['a_k'])} (of {t['raw']['a_k']} raw), p_d = {len(t['a_d'])} (of "
             f"{t['raw']['a_d']} raw), basis {t['basis']}",
             "  " + RULE, "physical parameters:"]
    lines += [f"  {p['name']:<20} {p['kind']:<8} {p['value']!r:>22} {p['unit']:<6} "
              f"{p['where']}" for p in t["physical"]]
    for part in ("a_k", "a_d"):
        lines.append(f"{part}:")
        lines += [f"  {i + 1:>2}. {e['name']:<32} = {e['value']!r:<22} = {e['expression']}"
                  for i, e in enumerate(t[part])]
    return lines


def run_show(args) -> int:
    from pathlib import Path

    from controller import robots

    folder = Path(args.robot)
    if not folder.is_dir():
        if args.robot not in robots.bundled_names():
            raise DescriptionError(f"{args.robot}: expected a folder written by robot derive "
                                   f"or a bundled robot ({', '.join(robots.bundled_names())})")
        folder = Path(robots.get(args.robot).folder)
    for line in show_lines(folder):
        print(line)
    return 0
