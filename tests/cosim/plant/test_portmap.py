"""Port-map files: the bundled map parses; every malformed key is named with what was expected."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from cosim.plant import portmap
from robocosim.errors import PortMapError
from robocosim.tomlio import load_toml


def bundled() -> dict:
    return load_toml(portmap.BUNDLED, PortMapError)


def test_bundled_map_has_every_signal_with_si_scaling():
    ports = portmap.parse(bundled(), "bundled")
    assert set(ports.signals) == set(portmap.SIGNALS) - set(portmap.ORIENTATION_OUTPUTS)
    assert not ports.orientation and ports.n == 2 and ports.m_pos == 2
    assert ports.start == {"q": ("q1_start", "q2_start"), "qd": ("qd1_start", "qd2_start")}
    assert np.all(ports.output_scaling()[0] == 1.0) and np.all(ports.output_scaling()[1] == 0)
    assert ports.parameters_for("velocity") == {"input_mode": 1}


def edited(path: list[str], value) -> dict:
    data = copy.deepcopy(bundled())
    node = data
    for part in path[:-1]:
        node = node[part]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


@pytest.mark.parametrize("path, value, match", [
    (["colour"], 1, r"colour: unknown key; expected one of"),
    (["signals", "torque"], {"variables": ["a", "b"]}, r"signals.torque: unknown key"),
    (["signals", "q", "variables"], "q1", r"signals.q.variables: expected a list of one or "
                                          r"more FMU variable names, got the string 'q1'"),
    (["signals", "q", "scale"], 0.0, r"signals.q.scale: expected a finite nonzero number"),
    (["signals", "q", "offset"], [0.0, 0.0, 0.0], r"signals.q.offset: expected a finite "
                                                  r"number or 2 of them"),
    (["signals", "q", "unit"], 3, r"signals.q.unit: expected a string, got 3"),
    (["signals", "q", "gain"], 3, r"signals.q.gain: unknown key"),
    (["signals", "xd"], KeyError, r"signals: missing output signal\(s\) \['xd'\]"),
    (["signals", "x", "variables"], ["x1"], r"signals: x has 1 variables and xd 2; expected "
                                            r"the same number"),
    (["signals", "q", "variables"], ["q1"], r"signals: the joint signals have different sizes"),
    (["signals", "orientation"], {"variables": ["a", "b", "c", "d"]},
     r"signals: orientation without omega; expected both"),
    (["start", "q"], ["q1_start"], r"start.q: expected a list of 2 FMU variable names"),
    (["start", "x"], ["a", "b"], r"start.x: unknown key"),
    (["modes", "servo"], {"input_mode": 1}, r"modes.servo: unknown key"),
    (["modes", "velocity"], 1, r"modes.velocity: expected a table of parameter overrides"),
    (["description"], 7, r"description: expected a string"),
])
def test_bad_port_map_names_the_key(path, value, match):
    with pytest.raises(PortMapError, match=r"^edited.toml: " + match):
        portmap.parse(edited(path, value), "edited.toml")


@pytest.mark.parametrize("joints, match", [
    (["revolute"], r"joints: expected 2 joint kinds \(one per variable of the signals\), got 1"),
    (["revolute", "sliding"], r'joints: expected a list of "revolute" or "prismatic"'),
    ("prismatic", r'joints: expected a list of "revolute" or "prismatic"'),
])
def test_bad_joint_kinds_are_named(joints, match):
    with pytest.raises(PortMapError, match=r"^edited.toml: " + match):
        portmap.parse(edited(["joints"], joints), "edited.toml")


def test_joint_kinds_give_each_joint_its_si_units():
    ports = portmap.parse(edited(["joints"], ["revolute", "prismatic"]), "edited.toml")
    assert [ports.si_unit("q", i) for i in range(2)] == ["rad", "m"]
    assert [ports.si_unit("tau", i) for i in range(2)] == ["N.m", "N"]
    assert [ports.si_unit("qd_cmd", i) for i in range(2)] == ["rad/s", "m/s"]
    assert [ports.si_unit("x", i) for i in range(2)] == ["m", "m"]
    assert portmap.parse(bundled(), "bundled").si_unit("q", 1) == "rad"
