"""``robocosim scenario show NAME``: print a scenario to copy and edit (and the ``scenario``
command, whose ``init`` action is :mod:`cosim.cli.scenario_init`)."""

from __future__ import annotations

import argparse


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("scenario", help="show a bundled scenario's TOML (to copy and edit); "
                       "write one for a derived robot")
    actions = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    show = actions.add_parser("show", help="print the scenario file")
    show.add_argument("name", help="bundled scenario name or a .toml file")
    show.add_argument("--resolved", action="store_true",
                      help="print it with every default filled in, as a run folder keeps it")
    show.set_defaults(func=run)
    from cosim.cli import scenario_init

    scenario_init.add_action(actions)
    return p


def run(args) -> int:
    from cosim import scenario

    path = scenario.locate(args.name)
    if args.resolved:
        print(scenario.load(path).to_toml(), end="")
    else:
        print(path.read_text(encoding="utf-8"), end="")
    return 0
