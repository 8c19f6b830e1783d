"""Fuzzing the command line with scenario files and port maps: the bundled ones with keys
set to values of any TOML type, added or removed. Whatever the input, `robocosim run` ends
with exit 0, 1 or 2 and no traceback, and writes nothing but its --out folder."""

from __future__ import annotations

import copy
import itertools
import os
import sys

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from cosim import scenario
from cosim.cli import main
from cosim.plant import portmap
from robocosim.tomlio import dumps_toml

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SCALARS = st.one_of(st.booleans(), st.integers(-10**20, 10**20),
                    st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from([0.0, -1.0, 1e-9, 1e9, 0.3, 2.0, 200.0]),
                    st.text(max_size=12),
                    st.sampled_from(["bundled", "auto", "CoSimulation", "ModelExchange", "..",
                                     "/", "controller1", "circle", "tau1", "q1", "3.0"]))
VALUES = st.one_of(SCALARS, st.lists(SCALARS, max_size=4),
                   st.lists(st.lists(st.floats(-5, 5), min_size=2, max_size=2), max_size=3),
                   st.dictionaries(st.text(max_size=6), SCALARS, max_size=3))
SCENARIO_KEYS = ("name", "description", "robot", "duration", "step", "start_time",
                 "error_window", "plant", "plant.fmu", "plant.fmi_version", "plant.ports",
                 "plant.interface", "plant.isolate", "plant.step_timeout_s", "plant.parameters",
                 "plant.parameters.tool_mass", "plant.parameters.input_mode", "law", "law.name",
                 "law.K", "law.alpha", "law.Gamma_k", "trajectory", "trajectory.kind",
                 "trajectory.radius", "trajectory.center", "trajectory.omega", "initial",
                 "initial.q", "initial.qd", "initial.ahat_k", "initial.ahat_d", "limits",
                 "limits.max_task_error_m", "limits.max_abs_command", "realtime",
                 "realtime.spin_s", "realtime.on_overrun", "realtime.max_overruns_in_row",
                 "serve", "serve.timeout_s", "serve.on_silence", "surprise",
                 "plant.surprise", "law.surprise")
PORTMAP_KEYS = ("description", "signals", "signals.tau", "signals.tau.variables",
                "signals.q.variables", "signals.q.scale", "signals.q.offset", "signals.x.unit",
                "signals.qd_cmd", "signals.surprise", "start", "start.q", "start.qd",
                "parameters", "parameters.tool_mass", "modes", "modes.torque",
                "modes.torque.input_mode", "modes.surprise", "parameter_units",
                "parameter_units.tool_mass", "parameter_units.tool_mass.scale", "surprise")
#: Each mutation sets a key (None: removes it).
MUTATIONS = st.lists(st.tuples(st.sampled_from(SCENARIO_KEYS), st.none() | VALUES),
                     min_size=1, max_size=3)
MAP_MUTATIONS = st.lists(st.tuples(st.sampled_from(PORTMAP_KEYS), st.none() | VALUES),
                         min_size=1, max_size=3)
FUZZ = settings(max_examples=40, deadline=None, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])
_examples = itertools.count()


def _mutate(data: dict, mutations) -> dict:
    data = copy.deepcopy(data)
    for dotted, value in mutations:
        *path, last = dotted.split(".")
        node = data
        for part in path:
            child = node.get(part)
            if not isinstance(child, dict):
                child = node[part] = {}
            node = child
        if value is None:
            node.pop(last, None)
        else:
            node[last] = value
    return data


def _base_scenario() -> dict:
    data = tomllib.loads(scenario.locate("controller1").read_text())
    # short and small: a valid mutant runs 10 steps, and a long one is refused
    data.update(duration=0.05, error_window=[0.0, 0.05], max_data_bytes=1.0e6)
    return data


def _run(tmp_path, files: dict[str, dict], argv: list[str], capsys) -> None:
    work = tmp_path / f"example{next(_examples)}"
    work.mkdir()
    for name, data in files.items():
        try:
            text = dumps_toml(data)
        except (TypeError, ValueError):          # not representable in TOML: nothing to run
            return
        (work / name).write_text(text, encoding="utf-8")
    here = os.getcwd()
    os.chdir(work)
    try:
        code = main([*argv, "--out", "out", "--quiet"])
    finally:
        os.chdir(here)
    err = capsys.readouterr().err
    event(f"exit {code}")
    assert code in (0, 1, 2), err
    assert "Traceback" not in err
    if code == 2:
        assert err.startswith("error: ") and err.count("\n") == 1, err
    written = {p.relative_to(work).parts[0] for p in work.rglob("*")}
    assert written <= set(files) | {"out"}, written


@FUZZ
@given(mutations=MUTATIONS)
def test_any_scenario_file_ends_in_an_exit_code_without_a_traceback(mutations, tmp_path,
                                                                    capsys):
    data = _mutate(_base_scenario(), mutations)
    _run(tmp_path, {"scenario.toml": data}, ["run", "scenario.toml"], capsys)


@FUZZ
@given(mutations=MAP_MUTATIONS)
def test_any_port_map_ends_in_an_exit_code_without_a_traceback(mutations, tmp_path, capsys):
    ports = _mutate(tomllib.loads(portmap.BUNDLED.read_text()), mutations)
    files = {"scenario.toml": {**_base_scenario(), "plant": {"ports": "ports.toml"}},
             "ports.toml": ports}
    _run(tmp_path, files, ["run", "scenario.toml"], capsys)


@pytest.mark.parametrize("text", ["duration = ", "[plant\nfmu = 1", "\x00", "a = 1\na = 2",
                                  "[[law]]\nname = 1"])
def test_a_file_that_is_not_toml_is_one_error_line(text, tmp_path, capsys):
    (tmp_path / "bad.toml").write_text(text)
    assert main(["run", str(tmp_path / "bad.toml"), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1


def test_an_error_naming_a_key_with_a_newline_stays_one_line(tmp_path, capsys):
    text = scenario.locate("controller1").read_text()
    (tmp_path / "bad.toml").write_text('"a\\nb" = 1\n' + text)
    assert main(["run", str(tmp_path / "bad.toml"), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "a\\nb: unknown key" in err
