"""Self-contained HTML reports built from run folders (never reruns anything).

    write_run_report(RUN)     RUN/report.html: header, the paper's figures, estimates,
                              det(J_hat), |s|, the linear analysis (analysis.json), metrics
    write_suite_report(DIR)   DIR/index.html: every run linked and compared, the paper's
                              claims against what was measured
    write_report(PATH)        whichever of these PATH is (a sweep folder gets the sweep
                              report of :mod:`reports.sweep_report`)

Pages embed plotly.js and their data: they open offline, from any folder.
"""

from __future__ import annotations

from pathlib import Path

from reports.loading import is_run_folder
from reports.run_report import write_run_report
from reports.suite_report import write_suite_report


def write_report(path: str | Path, *, rebuild_runs: bool = False) -> Path:
    """The report of a run folder, of a sweep folder (``sweep.json``), or the index of a
    suite folder; returns the page written."""
    from robocosim.errors import RunFolderError

    path = Path(path)
    if not path.is_dir():
        raise RunFolderError(f"{path}: no such folder (expected a run, suite or sweep folder)")
    if is_run_folder(path):
        return write_run_report(path)
    if (path / "sweep.json").is_file():
        from reports import sweep_report

        return sweep_report.write_report(path)
    return write_suite_report(path, rebuild_runs=rebuild_runs)


__all__ = ["write_report", "write_run_report", "write_suite_report"]
