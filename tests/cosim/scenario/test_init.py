"""scenario init on every example robot: Controller I converges on its generated scenario.

Example robots: the bundled planar2r and elbow3r and the test arms of
tests/controller/robots/urdfs, rp_arm's prismatic joint included. Converged: the run ends ok
and the largest task error over the error window (the last 40 % of 10 s) is below a third of
the initial one.
"""

from __future__ import annotations

import numpy as np
import pytest

from controller.robots import description
from controller.robots.loading import DESCRIPTIONS
from cosim import api
from cosim.cli import main
from cosim.plant.derived import export
from cosim.scenario import load
from tests.controller.robots.arms import CASES, URDFS

ROBOTS = {**{name: (URDFS / urdf, opts) for name, (urdf, opts) in CASES.items()},
          **{name: (DESCRIPTIONS / f"{name}.toml", None) for name in ("planar2r", "elbow3r")}}


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_controller1_converges_on_the_generated_scenario(name, tmp_path):
    path, options = ROBOTS[name]
    folder = export(description.read(path, options), tmp_path / name)
    scenario_file = tmp_path / "scenario.toml"
    assert main(["scenario", "init", str(folder), "--law", "controller1", "--out",
                 str(scenario_file)]) == 0
    sc = load(scenario_file)
    result = api.run(sc, tmp_path / "run", report=False)
    df = result.timeseries()
    n = sc.model.n
    e0 = float(np.sqrt(sum(df[f"dx{i + 1}"].iloc[0] ** 2 for i in range(n))))
    assert result.status == "ok"
    assert 0.005 < e0 < 0.05  # a few centimetres off the circle
    assert result.metrics["max_err_m"] < e0 / 3, (name, e0, result.metrics["max_err_m"])
