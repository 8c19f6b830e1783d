"""Fuzzing `robocosim robot derive` with URDFs and robot TOMLs: the textbook 2R arm with one
attribute set to any text, or a robot TOML with keys set to values of any TOML type. Whatever
the input, derive ends with exit 0 or 2, an error is one line with no traceback, and nothing
is written but the --out folder."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from cosim.cli import main
from robocosim.tomlio import dumps_toml
from tests.controller.robots.arms import URDFS
from tests.cosim.cli.test_fuzz import VALUES

TEMPLATE = ET.parse(URDFS / "textbook_2r.urdf")
#: (element path, attribute) of every attribute of the template.
ATTRIBUTES = [(i, attr) for i, element in enumerate(TEMPLATE.getroot().iter())
              for attr in element.attrib]
TEXT = st.one_of(
    st.text(max_size=24),
    st.sampled_from(["", "0", "-0", "nan", "inf", "-inf", "1e308", "-1e308", "1e-320",
                     "1 2", "1 2 3 4", "0 0 0", "1e999 0 0", "nan 0 1", "base", "link1",
                     "link2", "tip", "joint1", "fixed", "floating", "planar", "prismatic",
                     "continuous", "..", "/", "a\nb", "x" * 200, '"/><x a="', "&amp;"]),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=1, max_size=4)
    .map(lambda xs: " ".join(repr(x) for x in xs)))
ROBOT_KEYS = ("name", "urdf", "joints", "lock", "lock.joint1", "tip", "tip_offset", "task",
              "gravity", "parameters", "parameters.joint2_x", "parameters.link1_mass",
              "basis", "basis.a_k", "basis.a_k.l1", "basis.a_d", "joint", "link", "extra")
SETTINGS = settings(max_examples=12, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])


def _derive(description, out, capsys) -> int:
    code = main(["robot", "derive", str(description), "--out", str(out)])
    err = capsys.readouterr().err
    assert code in (0, 2), err
    assert "Traceback" not in err
    if code == 2:
        lines = [line for line in err.splitlines() if line.startswith("error:")]
        assert len(lines) == 1 and err.strip().count("\n") == 0, err
    event(f"exit {code}")
    return code


def _written(folder, keep) -> set[str]:
    return {p.name for p in folder.iterdir()} - set(keep)


@SETTINGS
@given(where=st.sampled_from(ATTRIBUTES), value=TEXT)
def test_any_urdf_attribute_ends_in_an_exit_code_and_writes_only_out(where, value,
                                                                      tmp_path_factory,
                                                                      capsys):
    work = tmp_path_factory.mktemp("urdf")
    tree = ET.ElementTree(ET.fromstring(ET.tostring(TEMPLATE.getroot())))
    index, attr = where
    list(tree.getroot().iter())[index].set(attr, value)
    path = work / "arm.urdf"
    tree.write(path, encoding="unicode")
    _derive(path, work / "out", capsys)
    assert _written(work, ["arm.urdf", "out"]) == set()


def _set(table: dict, key: str, value) -> None:
    *parents, last = key.split(".")
    for part in parents:
        if not isinstance(table.get(part), dict):
            table[part] = {}
        table = table[part]
    table[last] = value


@SETTINGS
@given(changes=st.lists(st.tuples(st.sampled_from(ROBOT_KEYS), VALUES), min_size=1,
                        max_size=3))
def test_any_robot_toml_ends_in_an_exit_code_and_writes_only_out(changes, tmp_path_factory,
                                                                 capsys):
    work = tmp_path_factory.mktemp("toml")
    (work / "arm.urdf").write_text((URDFS / "textbook_2r.urdf").read_text(encoding="utf-8"),
                                   encoding="utf-8")
    table = {"urdf": "arm.urdf", "task": ["x", "y"]}
    for key, value in changes:
        _set(table, key, value)
    try:
        text = dumps_toml(table)
    except (TypeError, ValueError):
        return                              # not a TOML value at all (a nan key, ...)
    (work / "robot.toml").write_text(text, encoding="utf-8")
    _derive(work / "robot.toml", work / "out", capsys)
    assert _written(work, ["arm.urdf", "robot.toml", "out"]) == set()
