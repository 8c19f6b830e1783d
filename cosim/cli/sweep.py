"""``robocosim sweep SWEEP``: many runs on Dask, an aggregate table and a sweep report."""

from __future__ import annotations

import argparse


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("sweep", help="run a sweep of scenario variations on Dask",
                       description="Run every member of a sweep file (grid and seeded random "
                                   "variations of scenario keys, see docs/sweep-keys.md) into "
                                   "OUT/runs/<member>/, write OUT/results.parquet and "
                                   "OUT/results.csv and the report OUT/report.html (with "
                                   "--record summary: the rows only, no member folder). "
                                   "Members finished by an earlier run into OUT are skipped.")
    p.add_argument("sweep", help="bundled sweep name (e.g. paper_sensitivity) or a .toml file")
    p.add_argument("--out", metavar="DIR", help="sweep folder (default runs/NAME)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="an existing Dask scheduler, e.g. tcp://127.0.0.1:8786 (default: a "
                        "local cluster on this machine)")
    p.add_argument("--workers", metavar="N", type=int,
                   help="worker processes of the local cluster (default: one per core; 0: "
                        "run in this process without Dask)")
    p.add_argument("--record", metavar="MODE",
                   help='what each member leaves: "folders" (its run folder OUT/runs/MEMBER/ '
                        'and its row) or "summary" (its row of OUT/results.parquet only, for '
                        'sweeps of 10^5 members); default: the sweep file\'s record key, '
                        'else "folders"')
    p.add_argument("--no-report", action="store_true", help="do not write OUT/report.html")
    p.add_argument("--run-reports", action="store_true",
                   help="also write each member's own report.html (about 5 MB each)")
    p.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    p.set_defaults(func=run)
    return p


def _cluster(args):
    from cosim.sweep.cluster import Cluster
    from robocosim.errors import SweepError

    if args.workers is not None and args.scheduler:
        raise SweepError("--workers: applies to the local cluster only; with --scheduler "
                         "the cluster's own workers run the sweep (drop one of the two)")
    if args.workers is not None and args.workers < 0:
        raise SweepError(f"--workers: expected an integer >= 0, got {args.workers}")
    return Cluster(workers=args.workers, scheduler=args.scheduler)


def _record(args) -> str | None:
    from cosim.sweep.definition import RECORDS
    from robocosim.errors import SweepError

    if args.record is not None and args.record not in RECORDS:
        raise SweepError(f"--record: unknown {args.record!r}; expected one of "
                         + ", ".join(f'"{r}"' for r in RECORDS))
    if args.record == "summary" and args.run_reports:
        raise SweepError("--run-reports: a report per member needs its run folder; expected "
                         "--record folders (summary writes no member folder)")
    return args.record


def summary(result, cluster) -> str:
    """What ran where, the status counts, and the worker start-up cost."""
    counts = result.counts()
    lines = [f"{len(result.table)} members: {counts['ok']} ok, {counts['diverged']} diverged, "
             f"{counts['failed']} failed; {result.ran} run now"
             + (f" on {cluster.describe()}" if result.ran else "")
             + f", {result.reused} reused from an earlier run"]
    cold = [s for s, first in result.task_s if first]
    warm = sorted(s for s, first in result.task_s if not first)
    if cold and warm:
        median = warm[len(warm) // 2]
        lines.append(f"first member per process: {sum(cold) / len(cold):.2f} s on average "
                     f"over {len(cold)} processes, against a median {median:.3f} s for the "
                     f"others (imports and compiled-kernel loading)")
    return "\n".join(lines)


def grouped(folder, limit: int = 60) -> str:
    """The outcome table per base and grid point (per base only for a large grid)."""
    from robocosim import sweepfolder

    meta, table = sweepfolder.read_folder(folder)
    gs = sweepfolder.groups(meta, table)
    if len(gs) > limit:
        gs = sweepfolder.groups(meta, table, by_grid=False)
    return sweepfolder.text_table(gs)


def run(args) -> int:
    from pathlib import Path

    from cosim import sweep as sweeps
    from cosim.sweep.runner import run_sweep

    cluster = _cluster(args)
    record = _record(args)
    definition = sweeps.load(args.sweep)
    out = Path(args.out) if args.out else Path("runs") / definition.name
    from reports import write_run_report

    result = run_sweep(definition, out, cluster, progress=not args.quiet,
                       after_run=write_run_report if args.run_reports else None,
                       record=record)
    if not args.no_report:
        from reports.sweep_report import write_report

        write_report(result.folder)
    if not args.quiet:
        print(grouped(result.folder))
        print(summary(result, cluster))
        print(f"table: {result.folder / 'results.parquet'} (and results.csv)")
        if not args.no_report:
            print(f"report: {result.folder / 'report.html'}")
    # a diverging member is a finding; a member that failed is reported by the exit code
    return 1 if result.counts()["failed"] else 0
