"""Errors name where the bad value came from: the override (--set KEY=VALUE) when one set
it, the scenario file otherwise; trajectory keys are checked like the others."""

from __future__ import annotations

import pytest

from cosim import scenario
from cosim.cli import main
from robocosim.errors import ScenarioError

BUNDLED = str(scenario.locate("controller1"))


@pytest.mark.parametrize("item, message", [
    ("law.K=nan", "--set law.K=nan: law.K: expected finite entries"),
    ("initial.q=[0.1]", "--set initial.q=[0.1]: initial.q: expected a list of 2 numbers"),
    ("trajectory.radius=[0.3]", "--set trajectory.radius=[0.3]: trajectory.radius: expected "
                                "a number > 0, got a list [0.3]"),
    ('trajectory.omega="fast"', "--set trajectory.omega=fast: trajectory.omega: expected a "
                                "number, got the string 'fast'"),
    ("trajectory.radius=-0.3", "--set trajectory.radius=-0.3: trajectory.radius: expected a "
                               "number > 0, got -0.3"),
])
def test_an_error_in_an_overridden_key_names_the_override(item, message, tmp_path, capsys):
    code = main(["run", "controller1", "--set", item, "--out", str(tmp_path / "run")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith(f"error: {message}"), err
    assert BUNDLED not in err
    assert not (tmp_path / "run").exists()


def test_an_error_in_the_file_still_names_the_file(tmp_path):
    text = scenario.locate("controller1").read_text().replace("K = 30.0", "K = -1.0")
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(ScenarioError, match=rf"^{bad}: law.K: ") as caught:
        scenario.load(bad, {"law.alpha": 5.0})
    assert "--set" not in str(caught.value)
