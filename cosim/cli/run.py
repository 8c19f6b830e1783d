"""``robocosim run SCENARIO|FILE|SYSTEM.ssp``: one run, one run folder."""

from __future__ import annotations

import argparse


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("run", help="run one scenario (or SSP system) and write its run folder",
                       description="Run a bundled scenario (by name), a scenario file, or an "
                                   "SSP system of FMUs (a .ssp file, in the order of its "
                                   "connections and the FMUs' declared dependencies).")
    p.add_argument("scenario", help="bundled scenario name (see `robocosim scenarios`), a "
                                    ".toml file or a .ssp file")
    p.add_argument("--out", metavar="DIR", help="run folder to write (default runs/NAME)")
    p.add_argument("--set", dest="sets", metavar="KEY=VALUE", action="append", default=[],
                   help="override a scenario key, e.g. --set law.K=50 --set "
                        "initial.q='[0.3, 1.0]' (TOML values; repeatable)")
    p.add_argument("--plant", metavar="FMU", help="plant FMU instead of the scenario's "
                                                  "(plant.fmu)")
    p.add_argument("--ports", metavar="MAP", help="port map of the plant FMU (plant.ports; "
                                                  "see `robocosim check`)")
    p.add_argument("--isolate", action="store_true",
                   help="run the FMU in a worker process: a crash of its binary ends the run "
                        "as failed, with the data up to it kept (plant.isolate)")
    p.add_argument("--realtime", nargs="?", const="1", metavar="FACTOR",
                   help="pace the run to the wall clock: FACTOR simulated seconds per second "
                        "(1 real time, the default; 0.5 half speed); each step's lateness and "
                        "compute time are recorded, overruns counted (realtime.factor; the "
                        "other [realtime] keys by --set)")
    p.add_argument("--step", type=float, metavar="S",
                   help="SSP systems only: communication step (s) instead of the system's")
    p.add_argument("--stop-time", type=float, metavar="S",
                   help="SSP systems only: stop time (s) instead of the system's")
    p.add_argument("--max-data-bytes", type=float, metavar="B",
                   help="SSP systems only: refuse to start a run whose time series would "
                        "take more (default 2e9; a scenario's key max_data_bytes)")
    p.add_argument("--quiet", action="store_true", help="no progress bar, no summary line")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    from cosim import api
    from cosim.cli.summary import one_line
    from cosim.scenario import parse_assignments

    if args.scenario.endswith(".ssp"):
        from cosim.cli.run_system import run_system

        return run_system(args)
    if args.step is not None or args.stop_time is not None or args.max_data_bytes is not None:
        from robocosim.errors import ScenarioError

        raise ScenarioError("--step, --stop-time and --max-data-bytes apply to SSP systems; "
                            "for a scenario use --set step=..., --set duration=... or --set "
                            "max_data_bytes=...")
    overrides = parse_assignments(args.sets)
    overrides.update(plant_overrides(args, overrides))
    overrides.update(realtime_overrides(args.realtime, overrides))
    scenario = api.load_scenario(args.scenario, overrides)
    result = api.run(scenario, args.out, progress=not args.quiet)
    if not args.quiet:
        print(one_line(result))
        print(f"run folder: {result.folder}")
    return 0 if result.status == "ok" else 1


def realtime_overrides(value: str | None, sets: dict) -> dict:
    """realtime.factor from --realtime FACTOR, checked as the scenario key is."""
    from cosim.scenario.keys import REALTIME_FACTOR
    from robocosim.errors import ScenarioError

    if value is None:
        return {}
    if "realtime.factor" in sets or "realtime" in sets:
        raise ScenarioError("--realtime and --set realtime.factor=... both set "
                            "realtime.factor; give only one")
    try:
        return {"realtime.factor": REALTIME_FACTOR.kind.parse(float(value), {})}
    except ValueError:
        raise ScenarioError(f"--realtime: expected {REALTIME_FACTOR.kind.describe()} (1 is "
                            f"real time, 0.5 half speed), got {value!r}") from None


def plant_overrides(args, sets: dict) -> dict:
    """The scenario keys that --plant, --ports and --isolate set; each at most once."""
    from robocosim.errors import ScenarioError

    flags = (("--plant", "plant.fmu", args.plant), ("--ports", "plant.ports", args.ports),
             ("--isolate", "plant.isolate", True if args.isolate else None))
    out = {}
    for flag, key, value in flags:
        if value is None:
            continue
        if key in sets:
            raise ScenarioError(f"{flag} and --set {key}=... both set {key}; give only one")
        out[key] = value
    return out
