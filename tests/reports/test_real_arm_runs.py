"""Runs of real arms through the analysis and the report: the UR5 with a pose task (6 joints,
m = 6, three rotation rows in rad) and the Panda with a position task (7 joints, m = 3).

What a pose task changes: the task error has rows in m and rows in rad, the linear model
works in the m task coordinates, and every figure, floor and metric in mm is of the position
rows alone; the orientation error gets its own figure in mrad. What redundancy changes: the
linear model is m-dimensional while q has n > m entries; Controller I's K acts on all n
joints of s, so its V1 bound on s stays positive (the transpose-Jacobian law's J^T K J is
singular there; its bound is positive only with its null-space damping K_null).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from controller.robots import description
from cosim import analysis, api
from cosim.cli import main
from cosim.plant.derived import export
from cosim.scenario import load
from reports import write_run_report
from robocosim.runfolder import RunFolder
from tests.controller.robots.arms import CASES, urdf_of
from tests.reports import pages

#: A short run is enough: the shapes and units are what is checked here.
SHORT = {"duration": 2.0, "error_window": [1.0, 2.0]}


def _run(tmp_path_factory, arm: str, law: str):
    _, options = CASES[arm]
    base = tmp_path_factory.mktemp(arm)
    folder = export(description.read(urdf_of(arm), options), base / "robot")
    scenario_file = base / "scenario.toml"
    assert main(["scenario", "init", str(folder), "--law", law, "--out",
                 str(scenario_file)]) == 0
    scenario = load(scenario_file, SHORT)
    result = api.run(scenario, base / "run", report=False)
    analysis.analyze(result.folder)
    write_run_report(result.folder)
    return scenario, RunFolder(result.folder)


@pytest.fixture(scope="module")
def ur5_pose(tmp_path_factory):
    return _run(tmp_path_factory, "ur5_pose", "controller1")


@pytest.fixture(scope="module")
def panda_c1(tmp_path_factory):
    return _run(tmp_path_factory, "panda", "controller1")


def test_a_pose_run_records_rotation_rows_in_rad_and_metrics_of_both(ur5_pose):
    scenario, run = ur5_pose
    units = run.manifest["columns"]
    assert [units[f"dx{i}"] for i in range(1, 7)] == ["m"] * 3 + ["rad"] * 3
    assert run.manifest["robot"]["task"] == ["x", "y", "z", "rx", "ry", "rz"]
    df = run.timeseries()
    lo, hi = run.metrics["error_window_s"]
    inside = (df["t"] >= lo - 1e-9) & (df["t"] <= hi + 1e-9)
    pos = np.linalg.norm(df.loc[inside, ["dx1", "dx2", "dx3"]].to_numpy(), axis=1)
    rot = np.linalg.norm(df.loc[inside, ["dx4", "dx5", "dx6"]].to_numpy(), axis=1)
    assert run.metrics["max_err_m"] == pytest.approx(pos.max(), rel=1e-12)
    assert run.metrics["max_err_rad"] == pytest.approx(rot.max(), rel=1e-12)


def test_the_linear_model_of_a_pose_task_has_six_coordinates(ur5_pose):
    scenario, run = ur5_pose
    a = json.loads((run.path / "analysis.json").read_text())
    assert len(a["poles"]["continuous"]) == 2 * 6           # x'' = u per task coordinate
    for key in ("predicted_rate_per_s", "sampled_rate_per_s", "predicted_floor_m",
                "continuous_floor_m"):
        assert np.isfinite(a[key]), key
    # the envelope's errors are of the position rows (m), like the run's metrics
    df = run.timeseries()
    first = np.linalg.norm(df[["dx1", "dx2", "dx3"]].to_numpy()[0])
    assert a["envelope"]["run_err_m"][0] == pytest.approx(first, rel=1e-12)
    assert a["envelope"]["err_m"][0] == pytest.approx(first, rel=1e-9)   # same start
    # with exact parameters the frozen model decays at the designed rate alpha
    assert a["predicted_rate_per_s"] == pytest.approx(scenario.params.alpha, rel=1e-6)


def test_the_report_of_a_pose_run_draws_the_orientation_error_in_mrad(ur5_pose):
    _, run = ur5_pose
    page = pages.read(run.path / "report.html")
    df = run.timeseries()
    assert {"fig-error", "fig-orientation", "fig-error-norm"} <= set(page.figures)
    error = page.figures["fig-error"]
    assert [t["name"] for t in error["data"]] == [f"Δx{i} = x{i} − x_d{i}" for i in (1, 2, 3)]
    _, phi_x = pages.trace(page.figures["fig-orientation"], "φx (Δx4)")
    np.testing.assert_allclose(phi_x.max(), 1e3 * df["dx4"].max(), rtol=1e-5)
    _, angle = pages.trace(page.figures["fig-orientation"], "|φ|, the angle")
    rot = np.linalg.norm(df[["dx4", "dx5", "dx6"]].to_numpy(), axis=1)
    np.testing.assert_allclose(angle.max(), 1e3 * rot.max(), rtol=1e-5)
    _, norm = pages.trace(page.figures["fig-error-norm"], "|Δx|")
    pos = np.linalg.norm(df[["dx1", "dx2", "dx3"]].to_numpy(), axis=1)
    np.testing.assert_allclose(norm.max(), 1e3 * pos.max(), rtol=1e-5)
    assert f"max_err_rad {1e3 * run.metrics['max_err_rad']:.4g} mrad" in page.text
    # a 6 x 6 K and a 20 x 20 Gamma_d are summarised, not printed entry by entry
    assert "symmetric 6 × 6, eigenvalues" in page.text
    assert "Gamma_d symmetric" in page.text or "Gamma_d diagonal" in page.text


def test_a_redundant_arm_is_analysed_in_its_three_task_coordinates(panda_c1):
    scenario, run = panda_c1
    assert run.manifest["robot"]["joints"] == 7 and run.manifest["robot"]["redundant"]
    a = json.loads((run.path / "analysis.json").read_text())
    assert len(a["poles"]["continuous"]) == 2 * 3
    assert len(a["model_configuration_rad"]) == 7
    # lambda_min(K) / lambda_max(M) over the trajectory: K damps s on all 7 joints
    assert 0.0 < a["rate_bound"]["s_rate_per_s"] <= scenario.params.alpha
    assert a["rate_bound"]["outer_rate_per_s"] == scenario.params.alpha
    page = pages.read(run.path / "report.html")
    assert "fig-orientation" not in page.figures
    assert "manipulability" in page.text
