"""``robocosim run SYSTEM.ssp``: an SSP system of FMUs run by robocosim's master."""

from __future__ import annotations

import math

from robocosim.errors import SspError

#: run options that belong to scenarios, with the flag that gives them
SCENARIO_ONLY = (("sets", "--set"), ("plant", "--plant"), ("ports", "--ports"),
                 ("isolate", "--isolate"))


def run_system(args) -> int:
    """Run the system, print the summary line and the run folder; 0 if it ended ok."""
    from cosim import api
    from cosim.cli.summary import one_line

    if getattr(args, "realtime", None) is not None:
        raise SspError(f"--realtime applies to scenarios; an SSP system ({args.scenario}) "
                       f"runs as fast as it can")
    for attribute, flag in SCENARIO_ONLY:
        if getattr(args, attribute):
            raise SspError(f"{flag} applies to scenarios, not to an SSP system "
                           f"({args.scenario}); set parameters in its .ssv files instead")
    if args.max_data_bytes is not None and not (args.max_data_bytes > 0
                                                and math.isfinite(args.max_data_bytes)):
        raise SspError(f"--max-data-bytes: expected a positive number of bytes, got "
                       f"{args.max_data_bytes:g}")
    result = api.run_system(args.scenario, args.out, step=args.step, stop_time=args.stop_time,
                            max_data_bytes=args.max_data_bytes)
    if not args.quiet:
        print(one_line(result))
        print(f"run folder: {result.folder}")
    return 0 if result.status == "ok" else 1
