"""scenario init: on every arm it accepts, every law it offers converges, or it refuses.

Converged, as a user would judge a run (and as scenario init checks before it writes):
the run ends ok and the largest position error over the last quarter of the run is below a
fifth of the error at the start. Every scenario written here is run again by the test
itself and judged from its recorded time series, not from what init said of it.

The arms: four a new user would try first (a textbook planar 2R, example-robot-data's
double pendulum with the task y, z, the Unitree Z1 with its wrist locked, a URDF of the
paper's arm), the bundled robots, and random serial arms drawn by hypothesis.
"""

from __future__ import annotations

import math
import re
import tomllib

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from controller import laws
from controller.robots import description
from controller.robots.description import Options
from controller.robots.loading import DESCRIPTIONS
from cosim import api
from cosim.cli import main
from cosim.plant.derived import export
from cosim.scenario import load
from robocosim.errors import DescriptionError
from robocosim.runfolder import RunFolder
from tests.controller.robots.arms import URDFS, example_robot

LAWS = sorted(laws.LAWS)
#: The issue's four arms: (URDF, derive options); a tuple URDF is example-robot-data's.
ARMS = {
    "textbook_2r": ("textbook_2r.urdf", Options(task=("x", "y"))),
    "paper_arm": ("paper_arm.urdf", Options(task=("x", "y"))),
    "double_pendulum": (("double_pendulum_description/urdf/double_pendulum.urdf"),
                        Options(task=("y", "z"), tip_offset=(0.0, 0.0, 0.2))),
    "z1_wrist_locked": ("z1_description/urdf/z1.urdf",
                        Options(joints=("joint1", "joint2", "joint3"), task=("x", "y", "z"))),
}
EXAMPLE_ROBOT_DATA = ("double_pendulum", "z1_wrist_locked")


def urdf(name: str):
    path, options = ARMS[name]
    if name in EXAMPLE_ROBOT_DATA:
        found = example_robot(path)
        if found is None:
            pytest.skip("example-robot-data is not installed")
        return found, options
    return URDFS / path, options


_FOLDERS: dict[str, object] = {}


def derived(name: str, tmp_path_factory):
    """The arm's derived folder, once per session."""
    if name not in _FOLDERS:
        path, options = urdf(name)
        _FOLDERS[name] = export(description.read(path, options),
                                tmp_path_factory.mktemp(name) / "robot")
    return _FOLDERS[name]


def judged(scenario_file, out, overrides=None) -> tuple[bool, float, float, str]:
    """(converged, start error, largest error over the last quarter, status) of a run of
    the scenario, from its recorded time series."""
    sc = load(scenario_file, overrides)
    result = api.run(sc, out, report=False)
    df = result.timeseries()
    mp = sc.model.m_pos
    err = np.linalg.norm(df[[f"dx{i}" for i in range(1, mp + 1)]].to_numpy(), axis=1)
    t = df["t"].to_numpy()
    tail = err[t >= sc.start_time + 0.75 * sc.duration - 1e-9]
    ok = result.status == "ok" and tail.size > 0 and float(tail.max()) < 0.2 * err[0]
    return ok, float(err[0]), float(tail.max()) if tail.size else math.nan, result.status


def init(folder, law: str, out, *extra) -> None:
    assert main(["scenario", "init", str(folder), "--law", law, "--out", str(out),
                 *extra]) == 0


def refused(capsys, folder, law: str, out, *extra) -> str:
    """What scenario init says when it refuses (exit status 2, nothing written)."""
    capsys.readouterr()
    assert main(["scenario", "init", str(folder), "--law", law, "--out", str(out),
                 *extra]) == 2
    assert not out.exists()
    return " ".join(capsys.readouterr().err.split())


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("arm", sorted(ARMS))
def test_every_law_converges_on_the_arms_a_new_user_tries(arm, law, tmp_path,
                                                          tmp_path_factory):
    folder = derived(arm, tmp_path_factory)
    scenario_file = tmp_path / "scenario.toml"
    init(folder, law, scenario_file)
    ok, start, tail, status = judged(scenario_file, tmp_path / "run")
    assert ok, (arm, law, status, start, tail)
    text = scenario_file.read_text()
    assert "checked by a run on the robot's plant" in text
    assert 0.002 < start < 0.05          # millimetres to centimetres off the circle


@pytest.mark.parametrize("name", ["planar2r", "elbow3r"])
def test_controller1_converges_on_the_bundled_robots(name, tmp_path):
    folder = export(description.read(DESCRIPTIONS / f"{name}.toml"), tmp_path / name)
    init(folder, "controller1", tmp_path / "scenario.toml")
    ok, start, tail, status = judged(tmp_path / "scenario.toml", tmp_path / "run")
    assert ok, (name, status, start, tail)


def test_a_task_point_on_the_last_joint_axis_is_refused_with_the_joint(tmp_path):
    path, _ = urdf("double_pendulum")
    with pytest.raises(DescriptionError, match=r"joint joint2 does not move the task point "
                                               r"\(the origin of link2 lies on its axis\).*"
                                               r"--tip-offset"):
        export(description.read(path, Options(task=("y", "z"))), tmp_path / "robot")


def test_a_task_singular_everywhere_is_refused_at_derive_time(tmp_path):
    # the paper's arm moves in x, y: the task x, z has rank 1 everywhere
    with pytest.raises(DescriptionError, match=r"\['x', 'z'\] is singular at every "
                                               r"configuration"):
        export(description.read(URDFS / "paper_arm.urdf", Options(task=("x", "z"))),
               tmp_path / "robot")


def test_the_transpose_jacobian_law_damps_a_redundant_arms_null_space_and_converges(
        tmp_path):
    """elbow3r with the task x, z (3 joints, m = 2): the baseline's J^T K J s leaves one
    direction of s undamped; scenario init adds K_null = kappa M(q_s), positive definite,
    and the run converges."""
    folder = export(description.read(DESCRIPTIONS / "elbow3r.toml",
                                     Options(task=("x", "z"))), tmp_path / "redundant")
    init(folder, "transpose_jacobian", tmp_path / "s.toml")
    law = tomllib.loads((tmp_path / "s.toml").read_text())["law"]
    K_null = np.asarray(law["K_null"])
    assert K_null.shape == (3, 3) and np.linalg.eigvalsh(K_null)[0] > 0
    ok, start, tail, status = judged(tmp_path / "s.toml", tmp_path / "run")
    assert ok, (status, start, tail)


def test_a_law_that_does_not_converge_is_refused_with_each_try(tmp_path, monkeypatch,
                                                               capsys):
    """A run that does not converge is never written: here every try is judged a miss
    (the criterion asks for an error below 0 of the start), and each is listed."""
    monkeypatch.setattr(api, "CONVERGED_RATIO", 0.0)
    folder = export(description.read(URDFS / "textbook_2r.urdf", Options(task=("x", "y"))),
                    tmp_path / "arm")
    message = refused(capsys, folder, "controller1", tmp_path / "s.toml")
    assert re.search(r"controller1 does not converge on textbook_2r .*gains x1: ok, .* mm "
                     r"over the last quarter .*gains x0.168: ok", message), message


# -- random serial arms ---------------------------------------------------------------

AXES = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1)}


@st.composite
def serial_arms(draw):
    """A URDF of a random serial arm: 2-4 joints, revolute or prismatic, links of 0.1-1 m
    and 0.1-10 kg (uniform rods), planar (in x, y; gravity in the plane or none) or spatial
    (gravity along -z or none), its task and the name of what it is."""
    n = draw(st.integers(2, 4))
    planar = draw(st.booleans())
    gravity = draw(st.booleans())
    joints, links = [], ['<link name="base"/>']
    parent = "base"
    for i in range(n):
        kind = "revolute" if i == 0 else draw(st.sampled_from(["revolute", "prismatic"]))
        length = draw(st.floats(0.1, 1.0))
        mass = draw(st.floats(0.1, 10.0))
        if planar:
            axis = "z" if kind == "revolute" else "x"
        else:
            axis = draw(st.sampled_from(sorted(AXES)))
        origin = "0 0 0" if i == 0 else f"{joints[-1][1]} 0 0"
        rod = mass * length * length / 12.0
        links.append(
            f'<link name="l{i}"><inertial><origin xyz="{length / 2} 0 0"/>'
            f'<mass value="{mass}"/><inertia ixx="{1e-3 * mass}" ixy="0" ixz="0" '
            f'iyy="{rod}" iyz="0" izz="{rod}"/></inertial></link>')
        joints.append((f'<joint name="j{i}" type="{kind}"><parent link="{parent}"/>'
                       f'<child link="l{i}"/><origin xyz="{origin}"/>'
                       f'<axis xyz="{" ".join(map(str, AXES[axis]))}"/>'
                       f'<limit lower="-3" upper="3" effort="100" velocity="5"/></joint>',
                       length))
        parent = f"l{i}"
    links.append('<link name="tip"/>')
    tip = (f'<joint name="tip_mount" type="fixed"><parent link="{parent}"/>'
           f'<child link="tip"/><origin xyz="{joints[-1][1]} 0 0"/></joint>')
    text = ('<?xml version="1.0"?><robot name="random_arm">' + "".join(links)
            + "".join(j for j, _ in joints) + tip + "</robot>")
    if planar:
        task, g = ("x", "y"), ((0.0, -9.81, 0.0) if gravity else (0.0, 0.0, 0.0))
    else:
        task, g = (("x", "z") if n == 2 else ("x", "y", "z")), \
            ((0.0, 0.0, -9.81) if gravity else (0.0, 0.0, 0.0))
    return text, Options(task=task, gravity=g)


@settings(max_examples=3, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(arm=serial_arms())
def test_random_arms_converge_or_are_refused_with_a_reason(arm, tmp_path_factory, capsys):
    text, options = arm
    base = tmp_path_factory.mktemp("random")
    (base / "arm.urdf").write_text(text)
    try:
        folder = export(description.read(base / "arm.urdf", options), base / "robot")
    except DescriptionError as exc:            # a task these joints cannot move
        assert "singular at every configuration" in str(exc), str(exc)
        return
    for law in LAWS:
        out = base / f"{law}.toml"
        capsys.readouterr()
        status = main(["scenario", "init", str(folder), "--law", law, "--out", str(out),
                       "--duration", "6"])
        if status:                                  # a refusal, with its reason
            err = capsys.readouterr().err
            assert status == 2 and not out.exists(), err
            assert err.startswith(f"error: scenario init: {law} "), err
            assert "Traceback" not in err
            continue
        ok, start, tail, status = judged(out, base / f"{law}.run")
        assert ok, (law, status, start, tail, text)


def test_the_circle_and_the_start_keep_inside_the_joints_ranges(tmp_path):
    """The textbook arm with both joints given narrow ranges (the unconstrained choice,
    q_c = (-2.12, -1.49) rad, lies outside them): the circle and the start stay inside the
    ranges less 10 % at each end, and the run, judged from its time series, converges with q
    inside the ranges all along."""
    text = (URDFS / "textbook_2r.urdf").read_text(encoding="utf-8")
    text = text.replace('<limit lower="-3.14" upper="3.14"', '<limit lower="0.2" upper="1.4"', 1)
    text = text.replace('<limit lower="-3.14" upper="3.14"', '<limit lower="0.6" upper="2.2"', 1)
    path = tmp_path / "limited.urdf"
    path.write_text(text, encoding="utf-8")
    folder = export(description.read(path, Options(task=("x", "y"))), tmp_path / "arm")
    init(folder, "controller1", tmp_path / "s.toml")
    sc = load(tmp_path / "s.toml")
    assert 0.32 <= sc.q0[0] <= 1.28 and 0.76 <= sc.q0[1] <= 2.04
    ok, start, tail, status = judged(tmp_path / "s.toml", tmp_path / "run")
    assert ok, (status, start, tail)
    series = RunFolder(tmp_path / "run").timeseries()
    assert series["q1"].between(0.2, 1.4).all() and series["q2"].between(0.6, 2.2).all()

