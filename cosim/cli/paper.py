"""``robocosim paper``: every run of the paper's Sec. V, and a summary table."""

from __future__ import annotations

import argparse


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("paper", help="run all of the paper's scenarios and summarise them",
                       description="Run the paper's Sec. V scenarios (Controller I and II, "
                                   "the transpose-Jacobian baseline, estimated-inertia "
                                   "feedback, and the two kinematic schemes on a velocity "
                                   "servo) into OUT/<scenario>/ and print a summary.")
    p.add_argument("--out", metavar="DIR", default="runs/paper",
                   help="suite folder (default runs/paper)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    from pathlib import Path

    from cosim import api
    from cosim.cli.summary import table
    from robocosim.runfolder import write_json

    results = api.run_paper(args.out, progress=not args.quiet)
    window = results[0].metrics["error_window_s"] if results else None
    print(table(results, window))
    write_json(Path(args.out) / "summary.json", {"runs": [r.metrics for r in results]})
    index = Path(args.out) / "index.html"
    print(f"suite folder: {args.out}" + (f"; open {index} for the paper's claims against these "
                                         f"numbers" if index.is_file() else ""))
    # a law that diverges is a finding, not an error; a run that failed is
    return 1 if any(r.status == "failed" for r in results) else 0
