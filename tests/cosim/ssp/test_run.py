"""``robocosim run SYSTEM.ssp``: the exported paper loop against ``robocosim run``, an extra
FMU wired in, the run folder and report, the order of a step."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from cosim import api
from cosim import ssp as systems
from cosim.cli import main
from cosim.ssp.model import Component, Connection, Connector, Parameter
from cosim.ssp.order import schedule
from cosim.ssp.read import open_ssp
from cosim.ssp.write import write_ssp
from robocosim.runfolder import RunFolder

#: robocosim's signal -> the exported system's connector
SIGNALS = {**{f"{s}{i}": f"plant.{s}{i}" for s in ("q", "qd", "x", "xd") for i in (1, 2)},
           **{f"{s}{i}": f"controller.{s}{i}" for s in ("x_d", "xd_d", "xdd_d", "dx", "dxd",
                                                       "s", "tau") for i in (1, 2)},
           "det_J_hat": "controller.det_J_hat"}


def test_the_step_is_ordered_by_the_declared_feedthrough(exported):
    bound = systems.open_system(exported().system)
    try:
        steps = [(a.kind, a.component) for a in schedule(bound)]
    finally:
        bound.archive.close()
    assert steps == [("get", "plant"), ("set", "controller"), ("get", "controller"),
                     ("set", "plant")]


@pytest.mark.parametrize("name, version", [("controller1", "2.0"), ("controller1", "3.0"),
                                           ("velocity_controller1", "2.0"),
                                           ("estimated_inertia", "2.0")])
def test_the_exported_loop_gives_what_robocosim_run_gives(name, version, exported,
                                                          master_runs, tmp_path):
    ssp = api.run_system(exported(name, version).system, tmp_path / "run", report=False)
    own = master_runs(name)
    a, b = ssp.timeseries(), own.timeseries()
    assert ssp.status == own.status == "ok" and len(a) == len(b) == 2001
    signals = {k: v for k, v in SIGNALS.items() if k in b.columns}
    signals.update({k.replace("tau", "qd_cmd"): v.replace("tau", "qd") + "_cmd"
                    for k, v in SIGNALS.items() if k.startswith("tau")
                    and k.replace("tau", "qd_cmd") in b.columns})
    worst = max(np.max(np.abs(a[v].to_numpy() - b[k].to_numpy())) for k, v in signals.items())
    assert worst <= 1e-12  # 1e-9 mm asked; the loops are the same arithmetic
    for key in ("max_err_m", "rms_err_m", "min_abs_det_Jhat"):
        assert ssp.metrics[key] == pytest.approx(own.metrics[key], abs=1e-12)
    # an SSP run's final estimates are those recorded at t_N (robocosim's own run also applies
    # the update of that last row, which no doStep follows)
    last = [c for c in b.columns if c.startswith("ahat_k")]
    assert ssp.metrics["final_ahat_k"] == b[last].iloc[-1].tolist()


def test_an_ssp_run_folder_is_read_like_any_run(exported, tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", str(exported().system), "--out", str(out)]) == 0
    summary = capsys.readouterr().out
    assert summary.startswith("controller1: ok; |x - x_d| over [6, 10] s: max 9.507 mm")
    run = RunFolder(out)
    columns = list(run.timeseries().columns)
    assert columns[:3] == ["step", "t", "plant.q1"] and "controller.tau1" in columns
    assert run.manifest["signals"]["dx1"] == "controller.dx1"
    assert run.manifest["law"]["name"] == "controller1"
    assert run.manifest["columns"]["plant.x1"] == "m"
    html = (out / "report.html").read_text()
    assert 'id="fig-error"' in html and 'id="fig-command"' in html and 'id="fig-det"' in html
    assert run.metrics["max_err_m"] == pytest.approx(0.009507, abs=5e-7)


def _with_gain(exported_system, gain_fmu, target, k: float):
    """The exported loop with a Gain FMU between the controller's torque and the plant."""
    with open_ssp(exported_system) as archive:
        s = archive.system
        gain = Component("actuator", "resources/gain.fmu",
                         tuple(Connector(n, kind, "Real", "N.m") for n, kind in (
                             ("u1", "input"), ("u2", "input"), ("y1", "output"),
                             ("y2", "output"))))
        links = [c for c in s.connections if c.start[0] == "plant"]
        links += [Connection(("controller", f"tau{i}"), ("actuator", f"u{i}")) for i in (1, 2)]
        links += [Connection(("actuator", f"y{i}"), ("plant", f"tau{i}")) for i in (1, 2)]
        gain = replace(gain, parameters=(Parameter("k", "Real", k),),
                       parameter_file="resources/gain.ssv")
        system = replace(s, components=(*s.components, gain), connections=tuple(links))
        fmus = {c.source: archive.path_of(c.source) for c in s.components}
        return write_ssp(system, {**fmus, "resources/gain.fmu": gain_fmu}, target)


def test_an_extra_fmu_in_the_loop_is_ordered_between_controller_and_plant(
        exported, master_runs, test_fmus, tmp_path):
    ssp = _with_gain(exported().system, test_fmus["Gain"], tmp_path / "gain.ssp", 1.0)
    bound = systems.open_system(ssp)
    try:
        order = [(a.kind, a.component) for a in schedule(bound)]
    finally:
        bound.archive.close()
    assert order == [("get", "plant"), ("set", "controller"), ("get", "controller"),
                     ("set", "actuator"), ("get", "actuator"), ("set", "plant")]
    unit = api.run_system(ssp, tmp_path / "k1", report=False).timeseries()
    own = master_runs("controller1").timeseries()
    assert np.array_equal(unit["plant.x1"], own["x1"])          # k = 1: the same loop
    assert np.array_equal(unit["actuator.y2"], own["tau2"])
    weak = api.run_system(_with_gain(exported().system, test_fmus["Gain"],
                                     tmp_path / "half.ssp", 0.5), tmp_path / "k05",
                          report=False).timeseries()
    assert np.array_equal(weak["actuator.y1"], 0.5 * weak["controller.tau1"])
    rows = min(len(weak), len(own))
    assert np.max(np.abs(weak["plant.x1"][:rows] - own["x1"][:rows])) > 1e-3


def test_a_non_finite_command_ends_the_run_as_diverged_before_it_is_applied(
        exported, tmp_path):
    """ahat_k = 0 makes J_hat singular at once: the command is not a number."""
    from tests.cosim.ssp.conftest import rewrite_ssp

    zero = '<ssv:Parameter name="initial.ahat_k[{i}]">\n      <ssv:Real value="{v}" />'
    values = {1: "4.0", 2: "5.0", 3: "2.0"}
    ssp = tmp_path / "singular.ssp"
    source = exported().system
    for i, v in values.items():
        ssp = rewrite_ssp(source, tmp_path / f"s{i}.ssp", {"resources/controller.ssv": (
            zero.format(i=i, v=v), zero.format(i=i, v="0.0"))})
        source = ssp
    result = api.run_system(ssp, tmp_path / "run", report=True)
    assert result.status == "diverged" and result.metrics["diverged_at_s"] == 0.0
    assert result.metrics["message"] == "a non-finite value on controller.tau1"
    assert result.metrics["steps"] == 0 and (tmp_path / "run" / "report.html").is_file()


def test_a_vendor_plant_in_degrees_and_millimetres_is_wired_through_its_port_map(
        test_fmus, tmp_path):
    from tests.cosim.conftest import VENDOR_PORTS

    sc = api.load_scenario("controller1", {"plant.fmu": str(test_fmus["VendorArm"]),
                                           "plant.ports": str(VENDOR_PORTS), "duration": 2.0,
                                           "error_window": [1.0, 2.0]})
    e = api.export(sc, tmp_path / "export")
    with open_ssp(e.system) as archive:
        links = {c.label(): c for c in archive.system.connections}
    q2 = links["plant.axis[2].angle -> controller.q2"]
    assert (q2.factor, q2.offset) == (0.017453292519943295, 1.5707963267948966)
    tau = links["controller.tau1 -> plant.axis[1].torque"]
    assert tau.factor == pytest.approx(1000.0) and tau.offset == 0.0
    ssp = api.run_system(e.system, tmp_path / "ssp", report=False)
    own = api.run(sc, tmp_path / "own", report=False)
    a, b = ssp.timeseries(), own.timeseries()
    assert ssp.status == own.status == "ok" and len(a) == len(b) == 401
    assert np.max(np.abs(a["controller.dx1"] - b["dx1"])) < 1e-12     # m; 1e-9 mm asked
    assert ssp.metrics["max_err_m"] == pytest.approx(own.metrics["max_err_m"], abs=1e-12)
