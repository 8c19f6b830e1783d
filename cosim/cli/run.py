"""``robocosim run SCENARIO|FILE``: one run, one run folder."""

from __future__ import annotations

import argparse


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("run", help="run one scenario and write its run folder",
                       description="Run a bundled scenario (by name) or a scenario file.")
    p.add_argument("scenario", help="bundled scenario name (see `robocosim scenarios`) or a "
                                    ".toml file")
    p.add_argument("--out", metavar="DIR", help="run folder to write (default runs/NAME)")
    p.add_argument("--set", dest="sets", metavar="KEY=VALUE", action="append", default=[],
                   help="override a scenario key, e.g. --set law.K=50 --set "
                        "initial.q='[0.3, 1.0]' (TOML values; repeatable)")
    p.add_argument("--quiet", action="store_true", help="no progress bar, no summary line")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    from cosim import api
    from cosim.cli.summary import one_line
    from cosim.scenario import parse_assignments

    scenario = api.load_scenario(args.scenario, parse_assignments(args.sets))
    result = api.run(scenario, args.out, progress=not args.quiet)
    if not args.quiet:
        print(one_line(result))
        print(f"run folder: {result.folder}")
    return 0 if result.status == "ok" else 1
