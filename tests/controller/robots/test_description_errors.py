"""Bad descriptions: each case is one DescriptionError whose one-line message names the
element (joint, link, key) and says what was expected. A file at its size limit reads; one
byte over is refused."""

from __future__ import annotations

import pytest

from controller.robots import description
from controller.robots.description import Options, urdf
from robocosim.errors import DescriptionError

INERTIAL = ('<inertial><origin xyz="0.2 0 0"/><mass value="{mass}"/>'
            '<inertia ixx="{ixx}" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>')


def link(name, mass=1.0, ixx=0.01, inertial=True):
    body = INERTIAL.format(mass=mass, ixx=ixx) if inertial else ""
    return f'<link name="{name}">{body}</link>'


def joint(name, parent, child, kind="revolute", xyz="0.5 0 0"):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}"/><axis xyz="0 0 1"/></joint>')


def two_link_arm(**changes):
    parts = {
        "links": [link("base", inertial=False), link("a"), link("b"),
                  link("tip", inertial=False)],
        "joints": [joint("j1", "base", "a", xyz="0 0 0"), joint("j2", "a", "b"),
                   joint("tip_fix", "b", "tip", kind="fixed")],
    }
    parts.update(changes)
    return "<robot name='arm'>" + "".join(parts["links"] + parts["joints"]) + "</robot>"


def read(tmp_path, text, options=None):
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    return description.read(path, options)


def refused(tmp_path, text, options=None) -> str:
    with pytest.raises(DescriptionError) as info:
        read(tmp_path, text, options)
    message = str(info.value)
    assert "\n" not in message
    return message


def test_the_good_arm_reads(tmp_path):
    chain = read(tmp_path, two_link_arm())
    assert chain.active == ("j1", "j2") and chain.tip == "tip"
    assert [p.name for p in chain.parameters][:1] == ["j2_x"]


def test_closed_kinematic_loop_names_the_link_and_both_joints(tmp_path):
    text = two_link_arm(joints=[joint("j1", "base", "a", xyz="0 0 0"), joint("j2", "a", "b"),
                                joint("j3", "base", "b"),
                                joint("tip_fix", "b", "tip", kind="fixed")])
    message = refused(tmp_path, text)
    assert "closed kinematic loop" in message and "'b'" in message and "j2" in message


def test_floating_base_is_refused_by_joint(tmp_path):
    text = two_link_arm(joints=[joint("free", "base", "a", kind="floating"),
                                joint("j2", "a", "b"), joint("tip_fix", "b", "tip", "fixed")])
    message = refused(tmp_path, text)
    assert "joint free" in message and "floating base" in message


def test_tip_that_is_not_a_link(tmp_path):
    message = refused(tmp_path, two_link_arm(), Options(tip="flange"))
    assert "tip flange" in message and "not a link" in message


def test_active_joint_off_the_chain_to_the_tip(tmp_path):
    message = refused(tmp_path, two_link_arm(), Options(tip="a", joints=("j1", "j2")))
    assert "j2" in message and "not on the chain" in message


def test_a_task_larger_than_the_joint_space_is_refused(tmp_path):
    message = refused(tmp_path, two_link_arm(), Options(task=("x", "y", "z")))
    assert "task: 3 components" in message and "expected at most 2" in message


def test_a_task_smaller_than_the_joint_space_is_a_redundant_arm(tmp_path):
    chain = read(tmp_path, two_link_arm(), Options(task=("y",)))
    assert chain.task_names == ("y",) and chain.m == 1 and len(chain.active) == 2


@pytest.mark.parametrize("task, problem", [
    (("x", "rx", "ry", "rz"), "larger than the joint space"),
    (("rx", "ry", "rz"), "at least one position component"),
    (("x", "rx"), "all three of rx, ry, rz"),
    (("rz", "ry", "rx", "x"), "position components first"),
    (("x", "q"), "expected components of"),
])
def test_orientation_components_come_three_together_after_a_position(tmp_path, task, problem):
    six = two_link_arm(joints=[joint("j1", "base", "a", xyz="0 0 0"), joint("j2", "a", "b"),
                               joint("tip_fix", "b", "tip", kind="fixed")])
    message = refused(tmp_path, six, Options(task=task))
    assert problem in message


def test_moving_link_whose_rigid_group_has_no_mass_is_refused_naming_it(tmp_path):
    text = two_link_arm(links=[link("base", inertial=False), link("a", inertial=False),
                               link("b"), link("tip", inertial=False)])
    message = refused(tmp_path, text)
    assert message.endswith("link a: moves, but it and every link rigidly attached to it (a) "
                            "have no mass; expected a mass in that group (a massless frame "
                            "must be fixed to a body)")


def test_a_massless_link_between_bodies_joined_by_fixed_joints_is_a_frame_of_them(tmp_path):
    """The Panda's panda_link8: mass 0, fixed between link 7 and the hand."""
    text = two_link_arm(
        links=[link("base", inertial=False), link("a"), link("b"),
               link("flange", mass=0.0, ixx=0.0).replace(
                   'iyy="0.02" izz="0.02"', 'iyy="0" izz="0"'), link("hand"),
               link("tip", inertial=False)],
        joints=[joint("j1", "base", "a", xyz="0 0 0"), joint("j2", "a", "b"),
                joint("f", "b", "flange", kind="fixed"), joint("h", "flange", "hand",
                                                                kind="fixed"),
                joint("tip_fix", "hand", "tip", kind="fixed")])
    chain = read(tmp_path, text)
    assert chain.link("flange").inertial is None and chain.link("hand").inertial is not None


def test_a_massless_group_at_the_end_of_the_chain_is_refused(tmp_path):
    text = two_link_arm(links=[link("base", inertial=False), link("a"),
                               link("b", inertial=False), link("tip", inertial=False)])
    message = refused(tmp_path, text)
    assert "link b: moves, but it and every link rigidly attached to it (b, tip)" in message


def test_a_mimic_joint_that_would_move_is_refused_naming_it(tmp_path):
    mimic = joint("j2", "a", "b").replace("</joint>", '<mimic joint="j1"/></joint>')
    text = two_link_arm(joints=[joint("j1", "base", "a", xyz="0 0 0"), mimic,
                                joint("tip_fix", "b", "tip", kind="fixed")])
    message = refused(tmp_path, text)
    assert "joint j2: mimics joint j1 (a coupled joint)" in message


def test_a_locked_mimic_joint_follows_its_locked_leader(tmp_path):
    mimic = joint("j3", "b", "c").replace("</joint>", '<mimic joint="j2" multiplier="-2" '
                                                       'offset="0.1"/></joint>')
    text = two_link_arm(links=[link("base", inertial=False), link("a"), link("b"), link("c"),
                               link("tip", inertial=False)],
                        joints=[joint("j1", "base", "a", xyz="0 0 0"), joint("j2", "a", "b"),
                                mimic, joint("tip_fix", "a", "tip", kind="fixed")])
    chain = read(tmp_path, text, Options(joints=("j1",), lock={"j2": 0.25}, tip="tip"))
    assert chain.locks["j3"] == -2 * 0.25 + 0.1
    message = refused(tmp_path, text, Options(joints=("j1",), lock={"j2": 0.25, "j3": 0.0},
                                              tip="tip"))
    assert "lock: j3: the joint mimics j2, which puts it at -0.4" in message


def test_massless_tip_frame_is_accepted(tmp_path):
    assert read(tmp_path, two_link_arm()).link("tip").inertial is None


def test_negative_mass(tmp_path):
    text = two_link_arm(links=[link("base", inertial=False), link("a"), link("b", mass=-1.0),
                               link("tip", inertial=False)])
    message = refused(tmp_path, text)
    assert "link b mass" in message and "expected a mass > 0" in message


def test_mass_zero_with_an_inertia_is_refused(tmp_path):
    text = two_link_arm(links=[link("base", inertial=False), link("a"), link("b", mass=0.0),
                               link("tip", inertial=False)])
    message = refused(tmp_path, text)
    assert "link b inertia: mass 0 with a nonzero inertia" in message


def test_inertia_that_is_not_positive_definite(tmp_path):
    text = two_link_arm(links=[link("base", inertial=False), link("a", ixx=-0.01), link("b"),
                               link("tip", inertial=False)])
    message = refused(tmp_path, text)
    assert "link a inertia" in message and "positive definite" in message


def test_joint_named_twice(tmp_path):
    text = two_link_arm(joints=[joint("j1", "base", "a", xyz="0 0 0"), joint("j1", "a", "b"),
                                joint("tip_fix", "b", "tip", kind="fixed")])
    assert "joint j1: named twice" in refused(tmp_path, text)


def test_xml_entities_are_refused(tmp_path):
    text = ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaa">]>'
            '<robot name="x">&a;</robot>')
    assert "refused" in refused(tmp_path, text)


def test_unknown_robot_toml_key_is_named(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text('urdf = "arm.urdf"\ntipp = "tip"\n')
    (tmp_path / "arm.urdf").write_text(two_link_arm())
    with pytest.raises(DescriptionError, match="tipp: unknown key"):
        description.read(path)


def test_inline_chain_names_an_unknown_parameter(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text('[[joint]]\nname = "j"\ntype = "revolute"\nparent = "b"\nchild = "l"\n'
                    'origin = ["len", 0, 0]\n[[link]]\nname = "b"\n[[link]]\nname = "l"\n')
    with pytest.raises(DescriptionError, match="joint j origin x: parameter 'len' is not in"):
        description.read(path)


def test_an_inline_parameter_nothing_uses_is_named(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_text('[parameters]\nlen = 0.5\nspare = 2.0\n[[joint]]\nname = "j"\n'
                    'type = "revolute"\nparent = "b"\nchild = "l"\norigin = ["len", 0, 0]\n'
                    '[[link]]\nname = "b"\n[[link]]\nname = "l"\nmass = 1.0\n'
                    'inertia = {ixx = 0.1, iyy = 0.1, izz = 0.1}\n')
    with pytest.raises(DescriptionError, match=r"parameters.spare: not used by any joint "
                                               r"origin, centre of mass, mass or inertia"):
        description.read(path)


def padded(text: str, size: int, padding: tuple[str, str, str]) -> bytes:
    """``text`` padded to ``size`` bytes: ``padding`` is (opening, filler, closing)."""
    opening, filler, closing = padding
    room = size - len(text.encode()) - len(opening) - len(closing)
    data = (text + opening + filler * room + closing).encode()
    assert len(data) == size
    return data


#: White space after the root element (the fastest for the XML parser); a TOML comment.
XML_PADDING, TOML_PADDING = ("", " ", ""), ("\n# ", "x", "\n")
OVER = pytest.mark.parametrize("past", [0, 1], ids=["at the limit", "one byte over"])


@OVER
def test_a_urdf_of_the_size_limit_reads_and_one_byte_over_is_refused(past, tmp_path):
    assert urdf.MAX_BYTES == 16 * 1024 * 1024
    path = tmp_path / "arm.urdf"
    path.write_bytes(padded(two_link_arm(), urdf.MAX_BYTES + past, XML_PADDING))
    if past:
        with pytest.raises(DescriptionError, match=rf"arm.urdf: file: {urdf.MAX_BYTES + 1} "
                                                   rf"bytes; expected at most {urdf.MAX_BYTES}"):
            description.read(path)
    else:
        assert description.read(path).active == ("j1", "j2")


@OVER
def test_the_urdf_size_limit_holds_for_a_urdf_named_by_a_robot_toml(past, tmp_path):
    (tmp_path / "arm.urdf").write_bytes(padded(two_link_arm(), urdf.MAX_BYTES + past,
                                               XML_PADDING))
    path = tmp_path / "robot.toml"
    path.write_text('urdf = "arm.urdf"\ntip = "tip"\n')
    if past:
        with pytest.raises(DescriptionError, match=rf"arm.urdf: file: {urdf.MAX_BYTES + 1} "
                                                   rf"bytes; expected at most {urdf.MAX_BYTES}"):
            description.read(path)
    else:
        assert description.read(path).tip == "tip"


def test_a_robot_toml_of_the_urdfs_size_limit_reads(tmp_path):
    (tmp_path / "arm.urdf").write_text(two_link_arm())
    path = tmp_path / "robot.toml"
    path.write_bytes(padded('urdf = "arm.urdf"\ntip = "tip"\n', urdf.MAX_BYTES, TOML_PADDING))
    assert description.read(path).active == ("j1", "j2")


def test_a_robot_toml_one_byte_over_the_size_limit_is_refused(tmp_path):
    (tmp_path / "arm.urdf").write_text(two_link_arm())
    path = tmp_path / "robot.toml"
    path.write_bytes(padded('urdf = "arm.urdf"\ntip = "tip"\n', urdf.MAX_BYTES + 1,
                            TOML_PADDING))
    with pytest.raises(DescriptionError, match=rf"robot.toml: file: {urdf.MAX_BYTES + 1} "
                                               rf"bytes; expected at most {urdf.MAX_BYTES}"):
        description.read(path)


def _limited(lower: str, upper: str) -> str:
    limited = joint("j2", "a", "b").replace(
        "</joint>", f'<limit lower="{lower}" upper="{upper}" effort="1" velocity="1"/></joint>')
    return two_link_arm(joints=[joint("j1", "base", "a", xyz="0 0 0"), limited,
                                joint("tip_fix", "b", "tip", kind="fixed")])


def test_a_joints_limits_are_read_and_kept_in_the_resolved_description(tmp_path):
    chain = read(tmp_path, _limited("-0.5", "1.25"))
    assert chain.joint("j2").limits == (-0.5, 1.25) and chain.joint("j1").limits is None
    from controller.robots.description import resolved
    again = tmp_path / "resolved.toml"
    again.write_text(resolved.to_toml(chain))
    assert description.read(again).joint("j2").limits == (-0.5, 1.25)


@pytest.mark.parametrize("lower, upper, problem", [
    ("nan", "1", "joint j2 limit lower: expected 1 finite numbers"),
    ("0", "inf", "joint j2 limit upper: expected 1 finite numbers"),
    ("1", "-1", "joint j2 limits: expected lower <= upper"),
    ("-2e3", "1", "joint j2 limits: expected lower <= upper, each within +-1000"),
])
def test_bad_joint_limits_are_refused_naming_the_joint(lower, upper, problem, tmp_path):
    assert problem in refused(tmp_path, _limited(lower, upper))


def test_the_resolved_description_of_a_prismatic_arm_reads_back(tmp_path):
    """A prismatic joint's scale is a [parameters] entry of the resolved description that
    no slot names (its joint does): it is used, not refused as unused."""
    from controller.robots.description import resolved
    from tests.controller.robots.arms import URDFS

    chain = description.read(URDFS / "rp_arm.urdf")
    again = tmp_path / "resolved.toml"
    again.write_text(resolved.to_toml(chain))
    back = description.read(again)
    assert [p.name for p in back.parameters] == [p.name for p in chain.parameters]
    assert any(p.name.endswith("_scale") for p in back.parameters)
