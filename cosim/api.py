"""The Python API: the same engine as the CLI, for notebooks and scripts.

>>> import cosim.api as rc
>>> sc = rc.load_scenario("controller1", {"law.K": 50.0})
>>> result = rc.run(sc, "runs/k50")
>>> result.metrics["max_err_m"], result.status
>>> df = result.timeseries()          # pandas DataFrame, one row per step
>>> rc.export(sc, "out/k50")           # out/k50/controller.fmu, plant.fmu, system.ssp
>>> rc.run_system("out/k50/system.ssp", "runs/k50-ssp")
>>> ctrl = rc.controller(sc)           # u = ctrl.step(t, y): the run's commands, to the bit
>>> rc.serve(sc, "127.0.0.1:9000")     # the same controller as a UDP service, one session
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


def export(scenario: Scenario, out: str | Path, *, fmi_version: str = "2.0",
           reference_inputs: bool = False):
    """Write ``out/controller.fmu``, ``out/plant.fmu`` and ``out/system.ssp`` for
    ``scenario`` (:mod:`cosim.ssp.export`); with ``reference_inputs`` the controller takes
    x_d, xd_d, xdd_d as inputs instead of computing its trajectory."""
    from cosim.ssp.export import export as export_system

    return export_system(scenario, out, fmi_version, reference_inputs)


def run_system(ssp: str | Path, out: str | Path | None = None, *, step: float | None = None,
               stop_time: float | None = None, report: bool = True) -> RunResult:
    """Run the SSP system ``ssp`` with robocosim's master into the run folder ``out``
    (default ``runs/<file name>``); with ``report``, its report.html.

    The step and stop time come from the system's default experiment unless given (s).
    """
    from cosim import ssp as systems

    bound = systems.open_system(ssp)
    try:
        tm = systems.timing(bound, step, stop_time)
        result = systems.run_system(bound, out or Path("runs") / Path(ssp).stem, tm)
    finally:
        bound.archive.close()
    if report:
        from reports import write_run_report

        write_run_report(result.folder)
    return result


def controller(scenario: Scenario):
    """The controller of ``scenario`` as a step function: ``u = ctrl.step(t, y)`` with y =
    [q, qd, x, xd] in SI at t, ``ctrl.reset()``; the commands of a run for the same y, to
    the bit (:class:`cosim.service.controller.Controller`)."""
    from cosim.service import Controller

    return Controller(scenario)


def serve(scenario: Scenario, udp: str, out: str | Path | None = None, *,
          report: bool = True, on_ready=None) -> RunResult:
    """Serve the controller of ``scenario`` over UDP at ``udp`` (HOST:PORT) for one session
    (docs/serve.md), logged into the run folder ``out`` (default ``runs/<name>``); with
    ``report``, its report.html. ``on_ready(service)`` is called once it listens."""
    from cosim.service import serve as serve_session

    result = serve_session(scenario, udp, out or default_out(scenario), on_ready=on_ready)
    if report:
        from reports import write_run_report

        write_run_report(result.folder)
    return result
