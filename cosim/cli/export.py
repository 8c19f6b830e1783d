"""``robocosim export SCENARIO --out DIR``: the scenario as controller.fmu, plant.fmu and the
SSP system that wires them, for other FMI masters."""

from __future__ import annotations

import argparse
import sys


def note_windows() -> None:
    """One ``note:`` line on stderr when no Windows DLL can be built here."""
    from fmus import windows

    if windows.compiler() is None:
        print(f"note: no Windows binaries: the MinGW-w64 cross-compiler {windows.COMPILER} is "
              f"not installed (`{windows.INSTALL_HINT}`); each FMU's sources/ builds one",
              file=sys.stderr)


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "export", help="write the scenario as controller.fmu, plant.fmu and system.ssp",
        description="Write DIR/controller.fmu (the scenario's law in C, Co-Simulation, its "
                    "gains, initial estimates and trajectory as parameters), DIR/plant.fmu and "
                    "DIR/system.ssp (both wired, the scenario's parameter values, the default "
                    "experiment). Run it with `robocosim run DIR/system.ssp` or another master. "
                    "Each FMU carries its C sources; it has a Linux binary, and a Windows one "
                    "where the MinGW-w64 cross-compiler is installed.")
    p.add_argument("scenario", help="bundled scenario name or a .toml file")
    p.add_argument("--out", metavar="DIR", required=True, help="folder to write into")
    p.add_argument("--fmi", choices=("2.0", "3.0"), default="2.0",
                   help="FMI version of the FMUs built (default 2.0, which more masters read)")
    p.add_argument("--set", dest="sets", metavar="KEY=VALUE", action="append", default=[],
                   help="override a scenario key first, as for `robocosim run`")
    p.add_argument("--reference-inputs", action="store_true",
                   help="the controller takes x_d, xd_d, xdd_d as inputs instead of computing "
                        "the scenario's trajectory (the exported system then has no source "
                        "for them: wire one in)")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    from cosim import api
    from cosim.scenario import parse_assignments

    scenario = api.load_scenario(args.scenario, parse_assignments(args.sets))
    exported = api.export(scenario, args.out, fmi_version=args.fmi,
                          reference_inputs=args.reference_inputs)
    for path in (exported.controller, exported.plant, exported.system):
        print(path)
    note_windows()
    return 0
