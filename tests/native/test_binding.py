"""The ctypes binding refuses what the C kernels must not see, with errors that say what was
wrong; accepts any real array of the right shape; is safe to share between threads; and
gives compiled code the struct and the functions' addresses."""

from __future__ import annotations

import ctypes
import threading

import numpy as np
import pytest

from controller.native import NativeInputError, NativeRobot, RobotDataError, quaternion
from controller.native import library as native_library
from controller.robots import kernels
from tests.native.conftest import derived_arm


@pytest.fixture(scope="module")
def planar():
    return derived_arm("planar2r")


@pytest.fixture(scope="module")
def rp():
    return derived_arm("rp_arm")


@pytest.mark.parametrize("q, message", [
    (np.zeros(3), r"q: expected shape \(2,\), got \(3,\)"),
    (np.zeros((1, 2)), r"q: expected shape \(2,\), got \(1, 2\)"),
    (0.5, r"q: expected shape \(2,\), got \(\)"),
    (None, r"q: expected real numbers, got dtype object"),
    (["a", "b"], r"q: expected real numbers, got dtype <U1"),
    ([1.0, [2.0, 3.0]], r"q: expected an array of numbers"),
    (np.array([1 + 2j, 0]), r"q: expected real numbers, got dtype complex128"),
    ([0.1, np.nan], r"q: expected finite values, got nan at flat index 1"),
    ([np.inf, 0.0], r"q: expected finite values, got inf at flat index 0"),
])
def test_bad_joint_positions_are_refused_by_name(planar, q, message):
    with pytest.raises(NativeInputError, match=message):
        planar.native.jacobian(q, planar.a_k)


def test_the_first_bad_argument_is_named(planar):
    q = np.zeros(2)
    with pytest.raises(NativeInputError, match=r"zd: expected finite values, got -inf"):
        planar.native.Y_d(q, q, q, [0.0, -np.inf])
    with pytest.raises(NativeInputError, match=r"a_d: expected shape \(4,\), got \(3,\)"):
        planar.native.inertia(q, np.ones(3))
    with pytest.raises(NativeInputError, match=r"body: expected shape \(3, 10\), got \(3, 9\)"):
        planar.native.rnea(np.ones(4), np.ones((3, 9)), q, q, q, True)
    with pytest.raises(NativeInputError, match=r"R: expected shape \(3, 3\)"):
        quaternion(np.eye(4))
    with pytest.raises(NativeInputError, match=r"R: expected finite values"):
        quaternion(np.full((3, 3), np.nan))


def test_a_refused_call_leaves_the_robot_usable(planar):
    q = np.array([0.4, -1.1])
    expected = kernels.jacobian(planar.data, q, planar.a_k)
    with pytest.raises(NativeInputError):
        planar.native.jacobian([np.nan, 0.0], planar.a_k)
    assert np.array_equal(planar.native.jacobian(q, planar.a_k), expected)


def test_huge_finite_inputs_are_not_taken_for_non_finite(planar):
    q = np.array([1e308, 1e308])  # their sum overflows; each is finite
    J = planar.native.jacobian(q, planar.a_k)
    assert np.array_equal(J, kernels.jacobian(planar.data, q, planar.a_k))


def test_any_real_array_of_the_right_shape_is_accepted(rp):
    rng = np.random.default_rng(3)
    q, qd = rng.standard_normal(2), rng.standard_normal(2)
    expected = kernels.Y_d(rp.data, q, qd, qd, q)
    strided = np.empty(4)
    strided[::2] = qd
    frozen = q.copy()
    frozen.flags.writeable = False
    views = [list(q), strided[::2], np.asfortranarray(qd.reshape(2, 1))[:, 0], frozen]
    assert np.array_equal(rp.native.Y_d(*views), expected)
    ints = np.array([1, -2])
    assert np.array_equal(rp.native.Y_d(ints, ints, ints, ints),
                          kernels.Y_d(rp.data, *(ints.astype(float),) * 4))


def test_results_are_new_arrays(planar):
    q = np.array([0.1, 0.2])
    first = planar.native.jacobian(q, planar.a_k)
    second = planar.native.jacobian(q + 1.0, planar.a_k)
    assert not np.array_equal(first, second)
    assert np.array_equal(first, kernels.jacobian(planar.data, q, planar.a_k))


@pytest.mark.parametrize("field, value, message", [
    ("slot_param", lambda d: d.slot_param + 10, r"slot_param\[0\]: 11 is not an index of mu"),
    ("frame_parent", lambda d: np.array([-1, 2, 1, 3, 3]), r"frame_parent\[1\]: 2 is not an "
                                                            r"earlier frame"),
    ("frame_R", lambda d: d.frame_R[:-1], r"frame_R: expected shape \(5, 3, 3\)"),
    ("frame_axis", lambda d: np.where(d.frame_axis == 1.0, np.nan, d.frame_axis),
     r"frame_axis: expected finite values"),
    ("task_rows", lambda d: np.array([0.0, 1.5]), r"task_rows: expected integers"),
    ("task_rows", lambda d: np.array([0, 3]), r"task_rows\[1\]: 3 is not a position"),
    ("tip", lambda d: 5, r"tip: 5 is not allowed \(expected 0..4\)"),
    ("n", lambda d: 2.0, r"n: expected an integer"),
    ("Tk_inv", lambda d: np.zeros((0, 0)), r"Tk_inv: expected shape \(3, 3\)"),
    ("ad_body", lambda d: np.full_like(d.ad_body, 3), r"ad_body\[0\]: 3 is not a body"),
    ("body_com", lambda d: d.body_com - 2,
     r"body_com\[0, 1\]: -3 is not a physical parameter or -1"),
    ("joint_frame", lambda d: np.zeros_like(d.joint_frame), r"joint_frame\[0\]: 0 is not a "
                                                            r"frame after the base"),
    ("frame_slots", lambda d: d.frame_slots[::-1].copy(), r"frame_slots"),
])
def test_inconsistent_data_is_refused_by_field(planar, field, value, message):
    data = planar.data._replace(**{field: value(planar.data)})
    with pytest.raises(RobotDataError, match=message):
        NativeRobot(data)


def test_a_prismatic_joint_without_its_travel_slot_is_refused(rp):
    joint_slot = rp.data.joint_slot.copy()
    joint_slot[joint_slot >= 0] = -1
    with pytest.raises(RobotDataError, match=r"joint_slot\[1\]: -1 is not a slot \(the "
                                             r"joint does not turn\)"):
        NativeRobot(rp.data._replace(joint_slot=joint_slot))


def test_a_sliding_frame_whose_joint_has_no_travel_slot_is_refused(rp):
    """The frame slides, its joint's own frame (joint_frame) turns: poses would read the
    joint's travel slot, which it does not have."""
    kind = rp.data.frame_kind.copy()
    prismatic = int(np.flatnonzero(kind == 2)[0])
    revolute = int(np.flatnonzero(kind == 1)[0])
    frame_joint = rp.data.frame_joint.copy()
    frame_joint[prismatic] = frame_joint[revolute]
    with pytest.raises(RobotDataError, match=r"joint_slot\[0\]: -1 is not a slot \(the "
                                             r"joint's frame slides\)"):
        NativeRobot(rp.data._replace(frame_joint=frame_joint))


def test_threads_sharing_one_robot_get_their_own_results(rp):
    rng = np.random.default_rng(11)
    inputs = [tuple(rng.standard_normal(2) for _ in range(4)) for _ in range(8)]
    expected = [kernels.Y_d(rp.data, *x) for x in inputs]
    failures = []

    def work(k):
        for _ in range(300):
            if not np.array_equal(rp.native.Y_d(*inputs[k]), expected[k]):
                failures.append(k)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(inputs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert failures == []


def test_compiled_code_can_call_a_kernel_through_its_address(planar):
    """What the lead's compiled loop does: the struct's address, a workspace, a function
    pointer with robot.h's prototype."""
    addresses = planar.native.functions
    assert set(addresses) >= {"jacobian", "Y_d", "rnea", "sensor", "workspace_size"}
    P = ctypes.c_void_p
    size = ctypes.CFUNCTYPE(ctypes.c_int64, P)(addresses["workspace_size"])(planar.native.handle)
    assert size == planar.native.workspace_size > 0
    jacobian = ctypes.CFUNCTYPE(None, P, P, P, P, P)(addresses["jacobian"])
    q, J, work = np.array([0.7, -0.2]), np.empty((2, 2)), np.empty(size)
    jacobian(planar.native.handle, q.ctypes.data, planar.a_k.ctypes.data, J.ctypes.data,
             work.ctypes.data)
    assert np.array_equal(J, kernels.jacobian(planar.data, q, planar.a_k))


def test_a_struct_layout_unlike_the_bindings_is_refused():
    class Library:
        @staticmethod
        def rc_robot_layout(out, capacity):
            out[0] = 8  # a struct of 8 bytes
            return 1

    with pytest.raises(native_library.LayoutError, match="layout"):
        native_library._check_layout(Library())
