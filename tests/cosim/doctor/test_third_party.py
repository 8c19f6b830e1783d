"""The FMU doctor and inspect on what third-party FMUs declare (tests/cosim/doctor/crafted.py):
arrays, structural parameters, the Scheduled Execution interface, discrete inputs under
Model Exchange, maps that name a variable twice, non-SI units; and how the dynamic checks
behave after an FMU call fails."""

from __future__ import annotations

import pytest

from cosim import fmu
from cosim.cli import main
from cosim.doctor import FAIL, PASS, SKIP, Options, diagnose
from cosim.plant import portmap
from robocosim.errors import FmuOpenError, PortMapError
from tests.cosim.conftest import VENDOR_PORTS
from tests.cosim.doctor import crafted

FAST = Options(run_steps=40, cost_steps=100)


def by_check(rows):
    return {r.check: r for r in rows}


@pytest.fixture(scope="module")
def arrays(test_fmus, tmp_path_factory):
    return crafted.with_arrays(test_fmus["VendorArm"],
                               tmp_path_factory.mktemp("arrays") / "VendorArm.fmu")


def _ports(tmp_path, old: str, new: str, base=VENDOR_PORTS):
    text = base.read_text()
    assert old in text
    path = tmp_path / "ports.toml"
    path.write_text(text.replace(old, new))
    return path


# -- 12: arrays --------------------------------------------------------------------------

def test_inspect_shows_the_dimensions_of_arrays(arrays, capsys):
    assert main(["inspect", str(arrays)]) == 0
    lines = {line.split()[0]: line for line in capsys.readouterr().out.splitlines()
             if line.startswith("  ") and len(line.split()) > 1}
    assert "[2]" in lines["tcp.position"].split()
    assert "[nAxes]" in lines["axis.torques"].split()
    assert "[" not in lines["tcp.x"]


def test_check_explains_that_a_signal_cannot_be_an_array(arrays, tmp_path):
    ports = _ports(tmp_path, 'variables = ["tcp.x", "tcp.y"]',
                   'variables = ["tcp.position", "tcp.y"]')
    rows = by_check(diagnose(arrays, Options(ports=ports, run_steps=40, cost_steps=100)))
    row = rows["variables signals.x"]
    assert row.status == FAIL
    assert ("maps 'tcp.position', an array of size 2 (FMI 3.0 <Dimension>); a port map maps "
            "one scalar variable per joint, not an array or its elements") in row.detail
    assert row.todo.startswith("robocosim maps scalar variables only")
    assert rows["instantiate and initialise"].status == SKIP


def test_a_run_through_an_array_is_refused_before_loading_it(arrays, tmp_path):
    ports = _ports(tmp_path, 'variables = ["tcp.x", "tcp.y"]',
                   'variables = ["tcp.position", "tcp.y"]')
    assert main(["run", "controller1", "--plant", str(arrays), "--ports", str(ports),
                 "--out", str(tmp_path / "run")]) == 2
    with pytest.raises(FmuOpenError, match=r"variable 'tcp.position' is an array"):
        fmu.open_plant(fmu.read_info(arrays), ["axis[1].torque"], ["tcp.position"])


# -- 13, 14: after a failure ----------------------------------------------------------------

def test_after_a_failed_call_the_rest_is_skipped_and_nothing_passes_over_no_points(
        bundled_fmus, tmp_path):
    text = portmap.BUNDLED.read_text() + "\n[parameters]\ntool_mass = -1.0\n"
    ports = tmp_path / "ports.toml"
    ports.write_text(text)
    rows = diagnose(bundled_fmus["2.0"], Options(ports=ports, run_steps=40, cost_steps=100))
    dynamic = rows[-6:]
    assert dynamic[0].check == "instantiate and initialise" and dynamic[0].status == FAIL
    assert [r.status for r in dynamic[1:]] == [SKIP] * 5
    assert all(r.detail == "not run: after the failure above" for r in dynamic[1:])


def test_after_an_error_the_instance_is_only_freed(bundled_fmus):
    from tests.cosim.master.test_faults import _faulty_plant

    plant, freed = _faulty_plant(bundled_fmus, 3, at=0.01)
    terminated = []
    plant._fmu.terminate = lambda: terminated.append(True)
    plant.step(0.0, 0.005)
    plant.step(0.005, 0.005)
    with pytest.raises(Exception, match="returned ERROR"):
        plant.step(0.01, 0.005)
    with pytest.raises(Exception, match="returned ERROR before: only fmi2FreeInstance"):
        plant.restart()
    plant.close()
    assert freed == [True] and terminated == []


def test_a_failure_quotes_what_its_own_call_logged(bundled_fmus):
    from tests.cosim.master.test_faults import _faulty_plant

    plant, _ = _faulty_plant(bundled_fmus, 3, at=0.01)
    plant.step(0.0, 0.005)
    plant.log.add(1, b"earlier", b"a warning of an earlier call")
    plant.step(0.005, 0.005)
    with pytest.raises(Exception) as caught:
        plant.step(0.01, 0.005)
    plant.close()
    assert "step refused by the test" in str(caught.value)
    assert "earlier call" not in str(caught.value)


# -- 15: discrete inputs under Model Exchange ------------------------------------------------

@pytest.mark.parametrize("model, hint", [
    ("Planar2R", "use its Co-Simulation interface (--interface CoSimulation)"),
    ("Planar2RME", "map continuous inputs, or get a Co-Simulation build of it"),
])
def test_a_discrete_input_under_model_exchange_is_refused_statically(
        model, hint, bundled_fmus, test_fmus, tmp_path):
    source = bundled_fmus["2.0"] if model == "Planar2R" else test_fmus[model]
    fmu_path = crafted.discrete_torques(source, tmp_path / f"{model}.fmu")
    rows = by_check(diagnose(fmu_path, Options(interface="ModelExchange", run_steps=40,
                                               cost_steps=100)))
    row = rows["variables signals.tau"]
    assert row.status == FAIL
    assert ("'tau1' is a discrete input: under Model Exchange it can be set only in event "
            "mode, and robocosim sets inputs in continuous-time mode") in row.detail
    assert hint in row.todo
    if model == "Planar2RME":
        assert "--interface" not in row.todo
    assert rows["instantiate and initialise"].status == SKIP
    if model == "Planar2R":
        assert by_check(diagnose(fmu_path, FAST))["variables signals.tau"].status == PASS


# -- 16: interfaces robocosim does not support ---------------------------------------------

def test_scheduled_execution_is_named_and_no_useless_option_is_suggested(test_fmus, tmp_path,
                                                                          capsys):
    path = crafted.scheduled_only(test_fmus["VendorArm"], tmp_path / "VendorArm.fmu")
    assert main(["inspect", str(path)]) == 0
    out = capsys.readouterr().out
    assert ("interfaces: ScheduledExecution (not supported: robocosim steps an FMU at fixed "
            "communication points; a Scheduled Execution FMU is run by an external "
            "scheduler's clock ticks)") in out
    row = by_check(diagnose(path, Options(ports=VENDOR_PORTS)))["interface"]
    assert row.status == FAIL
    assert "declares only the Scheduled Execution interface" in row.detail
    assert "--interface" not in row.todo and "Co-Simulation or Model Exchange" in row.todo


# -- 17: structural parameters ---------------------------------------------------------------

def test_a_structural_parameter_gets_a_true_hint(arrays, tmp_path):
    ports = _ports(tmp_path, '[modes.torque]', '[parameters]\nnAxes = 3\n\n[modes.torque]')
    row = by_check(diagnose(arrays, Options(ports=ports)))["parameters"]
    assert row.status == FAIL
    assert "'nAxes' (a structural parameter)" in row.detail
    assert ("structural parameters can be set only in FMI 3.0's configuration mode, which "
            "robocosim does not use: remove it and leave the FMU's start value") in row.todo


# -- 18: a variable mapped twice --------------------------------------------------------------

@pytest.mark.parametrize("old, new, message", [
    ('variables = ["tcp.vx", "tcp.vy"]', 'variables = ["tcp.x", "tcp.vy"]',
     "signals.x and signals.xd both map 'tcp.x'; a variable carries one signal"),
    ('variables = ["tcp.x", "tcp.y"]', 'variables = ["tcp.x", "tcp.x"]',
     "signals.x: maps 'tcp.x' twice"),
    ('q = ["axis[1].angle0", "axis[2].angle0"]', 'q = ["axis[1].speed0", "axis[2].angle0"]',
     "start.q and start.qd both map 'axis[1].speed0'"),
])
def test_a_variable_mapped_twice_is_refused(old, new, message, tmp_path):
    with pytest.raises(PortMapError, match=message.replace("[", r"\[").replace("]", r"\]")):
        portmap.load(_ports(tmp_path, old, new))


def test_one_input_for_both_command_kinds_is_allowed(tmp_path):
    ports = _ports(tmp_path, 'variables = ["axis[1].speedCmd", "axis[2].speedCmd"]',
                   'variables = ["axis[1].torque", "axis[2].torque"]')
    assert portmap.load(ports).signals["qd_cmd"].variables == ("axis[1].torque",
                                                               "axis[2].torque")


# -- 19: units with their factors --------------------------------------------------------------

def test_inspect_shows_each_units_factor_and_offset_to_si(test_fmus, capsys):
    assert main(["inspect", str(test_fmus["VendorArm"])]) == 0
    out = capsys.readouterr().out
    assert "  units (SI value = factor * value + offset):" in out
    assert "    mm     = 0.001 m" in out
    assert "    deg    = 0.0174533 rad" in out
    assert "    N.mm   = 0.001 kg.m2.s-2" in out
