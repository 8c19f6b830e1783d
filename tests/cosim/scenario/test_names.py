"""A scenario's name names its default run folder runs/NAME, so it must be a plain
identifier: a name that climbs out with '..' or is an absolute path is refused before
anything is written, whether it comes from the file or from --set."""

from __future__ import annotations

import pytest

from cosim import scenario
from cosim.cli import main
from robocosim.errors import ScenarioError

SHORT = ["--set", "duration=0.05", "--set", "error_window=[0.0, 0.05]", "--quiet"]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A working folder one level inside tmp_path, so that an escape lands in tmp_path."""
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    return work


def _written(tmp_path):
    return sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*"))


@pytest.mark.parametrize("name", ["../escaped", "a/b", "..", ".hidden", "", "x" * 101])
def test_set_name_that_is_not_a_plain_identifier_exits_2_and_writes_nothing(
        name, workdir, tmp_path, capsys):
    code = main(["run", "controller1", "--set", f'name="{name}"', *SHORT])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "--set name=" in err and "name: expected a plain name" in err
    assert _written(tmp_path) == ["work"]


def test_absolute_name_in_a_scenario_file_is_refused(workdir, tmp_path, capsys):
    text = scenario.locate("controller1").read_text()
    target = tmp_path / "absolute"
    bad = workdir / "bad.toml"
    bad.write_text(text.replace('name = "controller1"', f'name = "{target}"'))
    code = main(["run", str(bad), *SHORT])
    err = capsys.readouterr().err
    assert code == 2
    assert f"{bad}: name: expected a plain name" in err and repr(str(target)) in err
    assert not target.exists() and not (workdir / "runs").exists()


def test_a_file_whose_stem_is_not_a_plain_name_says_to_set_name(workdir):
    text = scenario.locate("controller1").read_text().replace('name = "controller1"\n', "")
    odd = workdir / "my run.toml"
    odd.write_text(text)
    with pytest.raises(ScenarioError, match=r"my run.toml: name: expected a plain name .*"
                                            r"got the string 'my run' \(the file name\); "
                                            r"set name = \.\.\. in the file"):
        scenario.load(odd)


def test_plain_names_still_run_into_runs_name(workdir, capsys):
    assert main(["run", "controller1", "--set", "name=k50-v2.1", *SHORT]) == 0
    assert (workdir / "runs" / "k50-v2.1" / "metrics.json").is_file()
