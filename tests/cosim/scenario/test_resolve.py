"""Scenarios are checked before anything runs; a bad one exits 2 and names file and key."""

from __future__ import annotations

import pytest

from cosim import scenario
from cosim.cli import main
from robocosim.errors import ScenarioError

GOOD = """
name = "mine"
duration = 1.0
step = 0.005
[law]
name = "controller1"
K = 30.0
alpha = 10.0
beta = 0.5
Gamma_d = 200.0
Gamma_k = 300.0
[trajectory]
kind = "circle"
center = [1.6754, 3.9950]
radius = 0.3
omega = 3.141592653589793
[initial]
q = [0.2617993877991494, 1.0471975511965976]
ahat_k = [4.0, 5.0, 2.0]
"""


def write(tmp_path, text, name="s.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("edit, key, expected", [
    (("duration = 1.0", "duration = 1.0\ncolour = 1"), "colour", "unknown key"),
    (("K = 30.0", "K = \"thirty\""), "law.K", "expected a number"),
    (("step = 0.005", "step = -0.005"), "step", "expected a number > 0"),
    (("step = 0.005", "step = 0"), "step", "expected a number > 0"),
    (("name = \"controller1\"", "name = \"controller3\""), "law.name", "unknown 'controller3'; expected one of .*controller1"),
    (("q = [0.2617993877991494, 1.0471975511965976]", "q = [0.1]"), "initial.q",
     r"expected a list of 2 numbers, got a list \[0.1\]"),
    (("ahat_k = [4.0, 5.0, 2.0]", "ahat_k = \"4, 5, 2\""), "initial.ahat_k",
     "expected a list of 3 numbers"),
    (("kind = \"circle\"", "kind = \"spiral\""), "trajectory.kind", "expected one of"),
    (("Gamma_k = 300.0", "Gamma_k = 300.0\ngamma_k = 3.0"), "law.gamma_k", "not a gain"),
    (("alpha = 10.0\n", ""), "law.alpha", "missing"),
    (("duration = 1.0", "duration = 1.0\nerror_window = [0.5, 2.0]"), "error_window",
     "within the run"),
])
def test_bad_scenario_names_the_key_and_what_was_expected(tmp_path, edit, key, expected):
    path = write(tmp_path, GOOD.replace(*edit))
    with pytest.raises(ScenarioError, match=rf"s\.toml: {key}: .*{expected}"):
        scenario.load(path)


def test_valid_scenario_fills_its_defaults(tmp_path):
    sc = scenario.load(write(tmp_path, GOOD))
    assert sc.data["plant"] == {"fmu": "bundled", "fmi_version": "2.0", "ports": "bundled",
                                "parameters": {}}
    assert sc.data["error_window"] == [0.6, 1.0]
    assert sc.data["initial"]["ahat_d"] == [0.0] * 4
    assert sc.data["limits"] == {"max_task_error_m": 10.0, "max_joint_speed_rad_s": 1000.0,
                                 "max_abs_command": 1.0e6}
    assert sc.steps == 200


def test_overrides_set_nested_keys_and_are_checked():
    sc = scenario.load("controller1", {"law.K": [20.0, 40.0], "plant.parameters.tool_mass": 2.0})
    assert sc.params.K.tolist() == [[20.0, 0.0], [0.0, 40.0]]
    assert sc.plant["parameters"] == {"tool_mass": 2.0}
    with pytest.raises(ScenarioError, match="law.K: expected 2 diagonal entries, got 3"):
        scenario.load("controller1", {"law.K": [1.0, 2.0, 3.0]})


def test_not_toml_is_reported_with_the_file(tmp_path):
    with pytest.raises(ScenarioError, match=r"s\.toml: not valid TOML"):
        scenario.load(write(tmp_path, "duration = = 1"))


@pytest.mark.parametrize("sets, message", [
    (["plant.fmu=missing.fmu"], r"plant\.fmu: no such file .*missing\.fmu"),
    (["step=0.0015", "duration=3.0", "error_window=[2.0, 3.0]"],
     r"step: 0.0015 s is not a whole multiple of the FMU's solver_step = 0.001 s"),
    (["law.name=pid"], r"law\.name: unknown 'pid'; expected one of"),
    (["step=0"], r"step: expected a number > 0, got 0"),
    (["plant.parameters.tool_weight=1.0"], r"plant\.parameters\.tool_weight: Planar2R\.fmu "
                                           r"has no such variable"),
    (["law.K"], r"expected KEY=VALUE"),
])
def test_cli_exits_2_on_bad_input_with_one_error_line(tmp_path, capsys, sets, message):
    argv = ["run", "controller1", "--quiet", "--out", str(tmp_path / "run")]
    for item in sets:
        argv += ["--set", item]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ")
    assert __import__("re").search(message, err[0]), err[0]
    assert not (tmp_path / "run").exists()  # nothing ran, nothing was written


def test_unknown_scenario_lists_the_bundled_ones(capsys):
    assert main(["run", "no_such_scenario"]) == 2
    err = capsys.readouterr().err
    assert "no bundled scenario 'no_such_scenario'" in err and "controller1" in err


def test_bad_fmu_parameter_value_is_bad_input(tmp_path, capsys):
    argv = ["run", "controller1", "--quiet", "--out", str(tmp_path / "r"),
            "--set", "plant.parameters.tool_mass=-1.0"]
    assert main(argv) == 2
    assert "tool_mass = -1: expected a value > 0" in capsys.readouterr().err
