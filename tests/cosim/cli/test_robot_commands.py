"""robocosim robot derive / robot show / scenario init: the folder, the printout, a scenario
that runs, and bad input refused before anything is written."""

from __future__ import annotations

import pytest

from controller import robots
from cosim.cli import main
from tests.controller.robots.arms import URDFS

ARM = URDFS / "vertical_2r.urdf"


@pytest.fixture(scope="module")
def derived_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("derived") / "vertical"
    assert main(["robot", "derive", str(ARM), "--task", "x,z", "--out", str(out)]) == 0
    return out


def test_derive_writes_the_model_plant_sources_and_both_fmus_and_no_code(derived_dir):
    names = {p.relative_to(derived_dir).as_posix() for p in derived_dir.rglob("*")
             if p.is_file()}
    for expected in ("description.toml", "model.toml", "ports.toml", ".robocosim-robot",
                     "fmu/model.c", "fmu/config.h", "fmu/robot_data.c", "fmu/robot_data.h",
                     "fmu/variables.toml", "fmi2/vertical_2r.fmu", "fmi3/vertical_2r.fmu"):
        assert expected in names
    # the model is data: no Python of the robot's own, nothing to import
    assert not [n for n in names if n.endswith(".py")]
    model = robots.load(derived_dir)
    assert model.joint_names == ("shoulder", "elbow") and model.task_names == ("x", "z")


def test_show_prints_joints_task_the_parameter_rule_and_every_entry(derived_dir, capsys):
    assert main(["robot", "show", str(derived_dir)]) == 0
    out = capsys.readouterr().out
    model = robots.load(derived_dir)
    assert "shoulder (revolute), elbow (revolute)" in out
    assert "components x, z" in out and "exactly 0" in out
    for name in model.ad_names + model.ak_names + ("upper_mass", "elbow_x", "fore_ixy"):
        assert name in out
    a_d, _ = model.true_parameters()
    assert repr(float(a_d[0])) in out


def test_show_a_bundled_robot_by_name(capsys):
    assert main(["robot", "show", "planar2r"]) == 0
    assert "A3" in capsys.readouterr().out


@pytest.mark.parametrize("flags, message", [
    (["--task", "x,y,z"], "expected at most 2"),
    (["--task", "x,y"], "is singular at every configuration"),
    (["--lock", "elbow=nan"], "lock: elbow"),
    (["--gravity", "nan,0,0"], "gravity: expected 3 finite numbers"),
    (["--name", "a" * 300], "a name of 300 characters"),
    (["--name", "two\nlines"], "holds a control character"),
    (["--tip", "nowhere"], "tip nowhere: not a link"),
    (["--lock", "shoulder"], "--lock: expected NAME=VALUE"),
    (["--gravity", "0,0"], "--gravity: expected 3 comma-separated numbers"),
])
def test_bad_derive_input_is_one_error_line_and_writes_nothing(tmp_path, capsys, flags,
                                                               message):
    out = tmp_path / "never"
    assert main(["robot", "derive", str(ARM), "--out", str(out), *flags]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and message in err[0]
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_scenario_init_writes_a_scenario_that_names_the_derived_robot(derived_dir, tmp_path):
    target = tmp_path / "s.toml"
    assert main(["scenario", "init", str(derived_dir), "--law", "controller1", "--out",
                 str(target)]) == 0
    from cosim.scenario import load

    sc = load(target)
    assert sc.model.name == "vertical_2r" and sc.law.name == "controller1"
    assert sc.fmu_path().name == "vertical_2r.fmu"


def test_scenario_init_refuses_a_folder_that_robot_derive_did_not_write(tmp_path, capsys):
    assert main(["scenario", "init", str(tmp_path), "--law", "controller1"]) == 2
    assert "expected a folder written by robocosim robot derive" in capsys.readouterr().err


def test_a_scenario_names_a_derived_robot_by_a_path_relative_to_its_file(derived_dir,
                                                                         tmp_path):
    from cosim.scenario import loads

    text = ('robot = "{robot}"\nduration = 0.1\n[law]\nname = "controller1"\nK = 10.0\n'
            'alpha = 5.0\nbeta = 0.5\nGamma_d = 0.0\nGamma_k = 0.0\n[trajectory]\n'
            'kind = "circle"\ncenter = [0.5, 0.5]\nradius = 0.05\nomega = 1.0\n[initial]\n'
            'q = [0.3, 0.3]\nahat_k = [0.45, 0.8, 0.7, 0.05]\n')
    import os

    rel = os.path.relpath(derived_dir, tmp_path)
    sc = loads(text.format(robot=rel), "s.toml", tmp_path)
    assert sc.model.name == "vertical_2r"
    from robocosim.errors import ScenarioError

    with pytest.raises(ScenarioError, match="robot: 'nowhere' is not a bundled robot"):
        loads(text.format(robot="nowhere"), "s.toml", tmp_path)


def test_a_bare_name_is_a_bundled_robot_and_a_path_is_a_folder(derived_dir, tmp_path):
    """A folder named like a bundled robot is refused as ambiguous by its bare name and
    read by its path form; a bare name that is only a folder says how to write it."""
    import shutil

    from cosim.scenario import loads
    from robocosim.errors import ScenarioError

    shutil.copytree(derived_dir, tmp_path / "planar2r")
    shutil.copytree(derived_dir, tmp_path / "mine")
    text = ('robot = "{robot}"\nduration = 0.1\n[law]\nname = "velocity_controller1"\n'
            'alpha = 5.0\nbeta = 0.5\nGamma_k = 0.0\n[trajectory]\nkind = "circle"\n'
            'center = [0.5, 0.5]\nradius = 0.05\nomega = 1.0\n[initial]\nq = [0.3, 0.3]\n'
            'ahat_k = {ahat_k}\n')
    with pytest.raises(ScenarioError, match=r"'planar2r' is a bundled robot, and .*planar2r is "
                                            r"a derived folder too; write \"./planar2r\""):
        loads(text.format(robot="planar2r", ahat_k="[1, 1, 1]"), "s.toml", tmp_path)
    sc = loads(text.format(robot="./planar2r", ahat_k="[0.45, 0.8, 0.7, 0.05]"), "s.toml",
               tmp_path)
    assert sc.model.name == "vertical_2r"
    with pytest.raises(ScenarioError, match=r"for the folder .*mine, write \"./mine\""):
        loads(text.format(robot="mine", ahat_k="[1]"), "s.toml", tmp_path)


@pytest.mark.parametrize("edit, code", [
    (lambda text: "\n".join(l for l in text.splitlines() if not l.startswith("digest")), 0),
    (lambda text: text.replace('type = "revolute"', 'type = "prismatic"', 1), 2),
])
def test_show_reads_the_folder_through_the_checked_path(edit, code, derived_dir, tmp_path,
                                                       capsys):
    """A model.toml missing a key the cache's has (its digest) shows the cache's checked
    table; one that says something else than its description is refused in one line."""
    import shutil

    folder = tmp_path / "copy"
    shutil.copytree(derived_dir, folder)
    model = folder / "model.toml"
    model.write_text(edit(model.read_text(encoding="utf-8")), encoding="utf-8")
    capsys.readouterr()
    assert main(["robot", "show", str(folder)]) == code
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    assert ("digest" in out) if code == 0 else ("does not match what its description.toml "
                                                "derives" in err and err.count("\n") == 1)
