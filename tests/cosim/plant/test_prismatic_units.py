"""A robot with a prismatic joint runs through its port map: the map's ``joints`` key gives
each joint its SI units (N, m, m/s for the slide), and without it a length mapped to a joint
angle is refused, as is a map whose joints are not the robot's."""

from __future__ import annotations

import pytest

from controller.robots import description
from controller import robots
from cosim import api
from cosim.plant import fit, portmap, setup
from cosim.plant.derived import export
from cosim.fmu import read_info
from robocosim.errors import PortMapError
from robocosim.tomlio import load_toml
from tests.controller.robots.arms import CASES, URDFS


@pytest.fixture(scope="module")
def rp_arm(tmp_path_factory):
    urdf, options = CASES["rp_arm"]
    return export(description.read(URDFS / urdf, options), tmp_path_factory.mktemp("rp"))


def test_the_derived_map_names_the_joint_kinds_and_passes(rp_arm):
    ports = portmap.load(rp_arm / "ports.toml")
    assert ports.joints == ("revolute", "prismatic")
    info = read_info(next((rp_arm / "fmi2").glob("*.fmu")))
    assert fit.unit_problems(ports, info, "q") == []
    assert fit.unit_problems(ports, info, "tau") == []


def test_without_joint_kinds_the_slide_is_refused_as_an_angle(rp_arm):
    data = load_toml(rp_arm / "ports.toml", PortMapError)
    del data["joints"]
    ports = portmap.parse(data, "no-joints.toml")
    info = read_info(next((rp_arm / "fmi2").glob("*.fmu")))
    (problem,) = fit.unit_problems(ports, info, "q")
    assert "'q2' is in 'm'" in problem and "q needs rad (joint 2 is revolute" in problem


def test_a_swapped_map_is_refused_on_the_fmus_units(rp_arm, tmp_path):
    data = load_toml(rp_arm / "ports.toml", PortMapError)
    data["joints"] = ["prismatic", "revolute"]
    ports = portmap.parse(data, "swapped.toml")
    info = read_info(next((rp_arm / "fmi2").glob("*.fmu")))
    problems = fit.unit_problems(ports, info, "q")
    assert any("'q1' is in 'rad'" in p and "q needs m (joint 1 is prismatic" in p
               for p in problems), problems


def test_the_maps_joint_kinds_must_be_the_robot_models(rp_arm):
    model = robots.load(rp_arm)
    assert model.joint_kinds == ("revolute", "prismatic")
    right = portmap.load(rp_arm / "ports.toml")
    setup.check_joint_kinds(right, model)
    data = load_toml(rp_arm / "ports.toml", PortMapError)
    del data["joints"]
    with pytest.raises(PortMapError, match=r"no-joints.toml: joints: the map's joints are "
                                           r"\['revolute', 'revolute'\], the robot model "
                                           r"rp_arm's are \['revolute', 'prismatic'\]"):
        setup.check_joint_kinds(portmap.parse(data, "no-joints.toml"), model)


def test_the_slide_runs_with_its_own_units(rp_arm, tmp_path):
    from cosim.cli import main

    path = tmp_path / "rp.toml"
    assert main(["scenario", "init", str(rp_arm), "--law", "controller1", "--out",
                 str(path)]) == 0
    sc = api.load_scenario(path, {"duration": 1.0, "error_window": [0.5, 1.0]})
    result = api.run(sc, tmp_path / "run", report=False)
    assert result.status == "ok"
    columns = result.folder.joinpath("manifest.json").read_text()
    assert '"q2": "m"' in columns and '"tau2": "N"' in columns and '"q1": "rad"' in columns
