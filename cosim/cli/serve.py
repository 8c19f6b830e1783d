"""``robocosim serve SCENARIO --udp HOST:PORT``: the scenario's controller as a UDP service."""

from __future__ import annotations

import argparse
import signal


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "serve", help="serve the scenario's controller over UDP, one datagram per step",
        description="Answer each request (sequence number, t, y = [q, qd, x, xd] in SI) with "
                    "the scenario's command (sequence number, u, status) at once, for one "
                    "session: from the first well-formed request to the scenario's end time, "
                    "a divergence, or a silence of serve.end_after_s. Every exchange is a "
                    "row of the run folder, as in a run; malformed, duplicate and "
                    "out-of-order requests are counted and dropped. Packet format: "
                    "docs/serve.md.")
    p.add_argument("scenario", help="bundled scenario name or a .toml file")
    p.add_argument("--udp", required=True, metavar="HOST:PORT",
                   help="address to listen on: an IPv4 address or localhost, and a port (0: "
                        "a free one, printed)")
    p.add_argument("--out", metavar="DIR", help="run folder to write (default runs/NAME)")
    p.add_argument("--set", dest="sets", metavar="KEY=VALUE", action="append", default=[],
                   help="override a scenario key first, as for `robocosim run` (the [serve] "
                        "keys too: --set serve.timeout_s=0.02)")
    p.add_argument("--no-report", action="store_true", help="do not write report.html")
    p.add_argument("--quiet", action="store_true", help="no summary line at the end")
    p.set_defaults(func=run)
    return p


def _terminated(signum, frame):
    raise KeyboardInterrupt("terminated (SIGTERM)")


def run(args) -> int:
    from cosim import api
    from cosim.cli.summary import one_line
    from cosim.scenario import parse_assignments

    scenario = api.load_scenario(args.scenario, parse_assignments(args.sets))

    def ready(service) -> None:
        info = service.info
        print(f"serving {scenario.name} on udp {service.address}: requests of "
              f"{info['request_bytes']} bytes (y: {info['n_y']} values), replies of "
              f"{info['reply_bytes']} bytes (u: {info['n_u']} values); run folder "
              f"{service.session.folder}", flush=True)

    previous = signal.signal(signal.SIGTERM, _terminated)
    try:
        result = api.serve(scenario, args.udp, args.out, report=not args.no_report,
                           on_ready=ready)
    finally:
        signal.signal(signal.SIGTERM, previous)
    if not args.quiet:
        print(one_line(result))
        print(f"run folder: {result.folder}")
    return 0 if result.status == "ok" else 1
