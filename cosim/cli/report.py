"""``robocosim report RUN_DIR|SUITE_DIR``: rebuild a report from what is on disk."""

from __future__ import annotations

import argparse


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("report", help="rebuild the HTML report of a run or a suite folder",
                       description="Write RUN_DIR/report.html from a run folder, or "
                                   "SUITE_DIR/index.html (and any missing run report) from a "
                                   "folder of runs such as `robocosim paper` leaves (a sweep "
                                   "folder gets its sweep report). Nothing is rerun.")
    p.add_argument("folder", metavar="RUN_DIR|SUITE_DIR",
                   help="a run folder, a suite folder or a sweep folder")
    p.add_argument("--all", dest="rebuild_runs", action="store_true",
                   help="for a suite, also rewrite every run's report.html")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    import sys

    from reports import write_report
    from reports.loading import is_run_folder, load_run

    page = write_report(args.folder, rebuild_runs=args.rebuild_runs)
    if is_run_folder(args.folder):
        for warning in load_run(args.folder).warnings:
            print(f"warning: {warning}", file=sys.stderr)
    print(f"report: {page}")
    return 0
