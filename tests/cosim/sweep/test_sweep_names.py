"""A sweep's name names its default folder runs/NAME: it must be a plain name."""

from __future__ import annotations

import pytest

from cosim.cli import main

SWEEP = """
name = "{name}"
base = "controller1"
[set]
duration = 0.05
error_window = [0.0, 0.05]
[grid]
"law.K" = [30.0]
"""


@pytest.mark.parametrize("name", ["../up", "{tmp}/absolute", ".."])
def test_a_sweep_name_that_would_leave_runs_is_refused(name, tmp_path, monkeypatch, capsys):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    (work / "s.toml").write_text(SWEEP.format(name=name.format(tmp=tmp_path)))
    assert main(["sweep", "s.toml", "--workers", "0", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "s.toml: name: expected a plain name" in err
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["s.toml", "work"]
