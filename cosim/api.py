"""The Python API: the same engine as the CLI, for notebooks and scripts.

>>> import cosim.api as rc
>>> sc = rc.load_scenario("controller1", {"law.K": 50.0})
>>> result = rc.run(sc, "runs/k50")
>>> result.metrics["max_err_m"], result.status
>>> df = result.timeseries()          # pandas DataFrame, one row per step
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from cosim import master
from cosim import scenario as scenarios
from cosim.master import RunResult
from cosim.scenario import Scenario

#: The paper's Sec. V runs, in the order the summary lists them.
PAPER_SCENARIOS = ("controller1", "controller2", "transpose_jacobian", "estimated_inertia",
                   "velocity_controller1", "velocity_controller2")


def load_scenario(name_or_path: str | Path, overrides: Mapping[str, Any] | None = None
                  ) -> Scenario:
    """A bundled scenario by name or a TOML file, with dotted-key overrides, checked."""
    return scenarios.load(name_or_path, overrides)


def default_out(scenario: Scenario) -> Path:
    return Path("runs") / scenario.name


def run(scenario: Scenario, out: str | Path | None = None, *, progress: bool = False,
        report: bool = True) -> RunResult:
    """Run ``scenario`` into the folder ``out`` (default ``runs/<name>``).

    With ``report`` (the default) the run folder gets its report.html, whatever the run's
    status: a diverged or failed run is reported too.
    """
    result = master.run(scenario, out or default_out(scenario), progress=progress)
    if report:
        from reports import write_run_report

        write_run_report(result.folder)
    return result


def run_paper(out: str | Path = "runs/paper", *, progress: bool = False,
              report: bool = True) -> list[RunResult]:
    """Every scenario of the paper's Sec. V into ``out/<name>``; with ``report``, each run's
    report.html and ``out/index.html`` comparing them against the paper's claims."""
    out = Path(out)
    results = [run(load_scenario(name), out / name, progress=progress, report=report)
               for name in PAPER_SCENARIOS]
    if report:
        from reports import write_suite_report

        write_suite_report(out, [r.folder for r in results])
    return results
