"""The laws' binding refuses what the C must not see, with errors that name the field or the
argument: parameters of a law it does not know or that do not fit the robot, inputs of the
wrong shape or not finite, outputs it cannot write; it converts a parameters object once,
accepts strided outputs, leaves a law usable after a refused call, runs on threads, and
never imports numba."""

from __future__ import annotations

import collections
import subprocess
import sys
import threading

import numpy as np
import pytest

from controller.laws import kernels
from controller.native import laws as native
from controller.native.laws import (
    LawParametersError, NativeLaw, UnknownLawError, law_step, native_law,
)
from controller.native.robot import NativeInputError
from controller.native.robotdata import RobotDataError
from tests.native import lawcases
from tests.native.conftest import derived_arm


@pytest.fixture(scope="module")
def case():
    return lawcases.random_cases(derived_arm("planar2r"), "controller1", 1, 9)[0]


def _outputs(law):
    return np.empty(law.n), np.empty(law.n_theta), np.empty(law.ndiag)


def test_parameters_of_an_unknown_law_are_refused(case):
    Mine = collections.namedtuple("Mine", case.params._fields)
    with pytest.raises(UnknownLawError, match=r"law parameters of type Mine have no C law; "
                                              r"expected one of Controller1, Controller2"):
        law_step(Mine(*case.params), case.theta, case.y, case.r, 0.005, *_outputs(
            native_law(case.params)))
    with pytest.raises(UnknownLawError, match="of type tuple"):
        NativeLaw(tuple(case.params))


@pytest.mark.parametrize("change, message", [
    (lambda p: p._replace(K=np.eye(3)), r"Controller1.K: expected shape \(2, 2\), got \(3, 3\)"),
    (lambda p: p._replace(K=[["a", "b"], ["c", "d"]]), r"Controller1.K: expected an array"),
    (lambda p: p._replace(Gamma_d=np.full((4, 4), np.nan)),
     r"Controller1.Gamma_d: expected finite values, got nan"),
    (lambda p: p._replace(Gamma_k=np.eye(4)), r"Controller1.Gamma_k: expected shape \(3, 3\)"),
    (lambda p: p._replace(alpha=np.inf), r"Controller1.alpha: expected a finite number"),
    (lambda p: p._replace(beta="0.5"), r"Controller1.beta: expected a number, got '0.5'"),
    (lambda p: p._replace(alpha=True), r"Controller1.alpha: expected a number, got True"),
    (lambda p: p._replace(projection=p.projection._replace(lower=np.array([0.0, np.nan, 0.0]))),
     r"Controller1.projection.lower: expected numbers, got nan"),
    (lambda p: p._replace(projection=p.projection._replace(upper=np.ones(2))),
     r"Controller1.projection.upper: expected shape \(3,\), got \(2,\)"),
    (lambda p: p._replace(projection=p.projection._replace(det_floor=np.nan)),
     r"Controller1.projection.det_floor: expected a finite number"),
    (lambda p: p._replace(null_space=p.null_space._replace(posture=7)),
     r"Controller1.null_space.posture: expected 0 \(damping\) or 1 \(posture\), got 7"),
    (lambda p: p._replace(null_space=p.null_space._replace(q_posture=np.zeros(3))),
     r"Controller1.null_space.q_posture: expected shape \(2,\)"),
    (lambda p: p._replace(null_space=p.null_space._replace(floor=None)),
     r"Controller1.null_space.floor: expected a number, got None"),
])
def test_parameters_that_do_not_fit_are_refused_by_field(case, change, message):
    with pytest.raises(LawParametersError, match=message):
        NativeLaw(change(case.params))


def test_robot_data_that_does_not_fit_is_refused(case):
    data = case.params.robot._replace(task_rows=np.array([0, 7]))
    with pytest.raises(RobotDataError, match=r"RobotData.task_rows\[1\]: 7 is not"):
        NativeLaw(case.params._replace(robot=data))


@pytest.mark.parametrize("which, value, message", [
    ("theta", np.zeros(6), r"theta: expected shape \(7,\), got \(6,\)"),
    ("theta", "abc", r"theta: expected real numbers, got dtype <U3"),
    ("y", np.r_[np.zeros(7), np.nan], r"y: expected finite values, got nan at index 7"),
    ("y", [0.0] * 8 + [1.0], r"y: expected shape \(8,\), got \(9,\)"),
    ("r", np.full(6, np.inf), r"r: expected finite values, got inf at index 0"),
    ("r", np.zeros((2, 3)), r"r: expected shape \(6,\), got \(2, 3\)"),
    ("h", 0.0, r"h: expected a positive finite number \(s\), got 0.0"),
    ("h", np.nan, r"h: expected a positive finite number"),
    ("h", True, r"h: expected a positive finite number \(s\), got True"),
    ("u", np.zeros(2, dtype=np.float32), r"u: expected a writeable float64 array of shape "
                                         r"\(2,\), got shape \(2,\), dtype float32"),
    ("u", [0.0, 0.0], r"u: expected a writeable float64 array of shape \(2,\), got list"),
    ("theta_next", np.zeros(6), r"theta_next: expected .* shape \(7,\), got shape \(6,\)"),
    ("diag", np.zeros(8)[::2], r"diag: expected .* shape \(8,\), got shape \(4,\)"),
])
def test_bad_inputs_and_outputs_are_refused_by_name(case, which, value, message):
    law = native_law(case.params)
    u, nxt, diag = _outputs(law)
    args = dict(theta=case.theta, y=case.y, r=case.r, h=0.005, u=u, theta_next=nxt, diag=diag)
    args[which] = value
    with pytest.raises(NativeInputError, match=message):
        law_step(case.params, **args)


def test_read_only_outputs_are_refused(case):
    law = native_law(case.params)
    u, nxt, diag = _outputs(law)
    u.flags.writeable = False
    with pytest.raises(NativeInputError, match="u: expected a writeable float64 array"):
        law_step(case.params, case.theta, case.y, case.r, 0.005, u, nxt, diag)


def _reference(case):
    law = native_law(case.params)
    out = _outputs(law)
    status = kernels.law_step(case.params, case.theta, case.y, case.r, 0.005, *out)
    return int(status), out


def test_strided_outputs_and_other_real_inputs_get_the_same_bits(case):
    status, expected = _reference(case)
    wide = [np.full(2 * a.size, -1.0) for a in expected]
    views = [w[::2] for w in wide]
    got = law_step(case.params, list(case.theta), case.y.astype(np.longdouble).astype(float),
                   tuple(case.r), np.float64(0.005), *views)
    assert got == status
    for v, w, e in zip(views, wide, expected):
        assert np.array_equal(v.view(np.uint64), e.view(np.uint64))
        assert (w[1::2] == -1.0).all()          # only the view's entries were written


def test_a_refused_call_leaves_the_law_usable(case):
    status, expected = _reference(case)
    law = native_law(case.params)
    with pytest.raises(NativeInputError):
        law_step(case.params, case.theta, np.full(8, np.nan), case.r, 0.005, *_outputs(law))
    out = _outputs(law)
    assert law_step(case.params, case.theta, case.y, case.r, 0.005, *out) == status
    assert all(np.array_equal(a, b) for a, b in zip(out, expected))


def test_parameters_are_converted_once_and_cached_by_identity(case, monkeypatch):
    first = native_law(case.params)
    assert native_law(case.params) is first
    copy = case.params._replace()
    assert native_law(copy) is not first        # another object: its own conversion
    monkeypatch.setattr(native, "CACHED", 2)
    others = [case.params._replace() for _ in range(3)]
    for p in others:
        native_law(p)
    assert len(native._CACHE) <= 2 and native_law(others[-1]) is native._CACHE[id(others[-1])]


def test_threads_sharing_a_law_get_the_serial_bits():
    arm = derived_arm("ur5")
    cases = lawcases.random_cases(arm, "controller2", 4, 21)
    params = cases[0].params
    inputs = [(c.theta, c.y, c.r) for c in cases]
    law = native_law(params)
    expected = []
    for theta, y, r in inputs:
        out = _outputs(law)
        expected.append((law.step(theta, y, r, 0.005, *out), out))
    failures = []

    def work():
        for _ in range(50):
            for (theta, y, r), (status, want) in zip(inputs, expected):
                out = _outputs(law)
                if law.step(theta, y, r, 0.005, *out) != status or not all(
                        np.array_equal(a.view(np.uint64), b.view(np.uint64))
                        for a, b in zip(out, want)):
                    failures.append(1)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not failures


SCRIPT = """
import sys
import numpy as np
from cosim import scenario
from controller.native.laws import law_step

sc = scenario.load(sys.argv[1])
n, p = sc.model.n, sc.theta0.size
saved = np.load(sys.argv[2])
u, nxt, diag = np.empty(n), np.empty(p), np.empty(saved["diag"].size)
status = law_step(sc.params, sc.theta0, saved["y"], saved["r"], sc.step, u, nxt, diag)
assert status == saved["status"] and np.array_equal(u, saved["u"]), "u"
assert np.array_equal(nxt, saved["theta_next"]) and np.array_equal(diag, saved["diag"])
loaded = sorted(m for m in sys.modules if m.split(".")[0] in ("numba", "llvmlite"))
assert not loaded, loaded
print("ok")
"""


@pytest.mark.parametrize("name", ["controller1", "velocity_controller2"])
def test_the_c_laws_run_without_numba(name, tmp_path):
    from cosim import scenario
    from tests.native.conftest import ROOT

    sc = scenario.load(name)
    x0 = np.array([1.6, 4.0])
    y = np.concatenate([sc.q0, sc.qd0, x0, [0.01, -0.02]])
    r = sc.trajectory.sample(0.0)[0]
    n, p = sc.model.n, sc.theta0.size
    u, nxt, diag = np.empty(n), np.empty(p), np.empty(3 * n + 2)
    status = kernels.law_step(sc.params, sc.theta0, y, r, sc.step, u, nxt, diag)
    np.savez(tmp_path / "case.npz", y=y, r=r, u=u, theta_next=nxt, diag=diag, status=status)
    done = subprocess.run([sys.executable, "-c", SCRIPT, name, str(tmp_path / "case.npz")],
                          capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr


def test_the_binding_knows_every_law_of_the_catalog_and_the_null_space_kinds():
    from controller.laws import base, catalog

    codes = []
    for spec in catalog.SPECS:
        params = spec.params_type(*([None] * len(spec.params_type._fields)))
        codes.append(native.law_of(params)[0])
    assert codes == list(range(6))
    assert (native.NULL_DAMPING, native.NULL_POSTURE) == (base.NULL_DAMPING, base.NULL_POSTURE)
    Other = collections.namedtuple("Controller1", catalog.Controller1._fields)
    assert native.law_of(Other(*([None] * len(Other._fields)))) is None  # another module's
