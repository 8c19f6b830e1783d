"""Remark 4 projection: it keeps |det J_hat| above its floor where the paper's plant goes
singular without it (Controller I with Gamma_d = 20, sampled at 5 ms on the Python twin)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from controller import laws, robots
from controller.laws.kernels import projection
from controller.trajectories import Circle
from fmus.twin import Planar2RTwin

MODEL = robots.get("planar2r")
CIRCLE = Circle((1.6754, 3.9950), 0.3, math.pi)
GAINS = dict(K=30, alpha=10, beta=0.5, Gamma_d=20, Gamma_k=300)


def sampled_run(params, t_end=10.0, h=0.005):
    """The paper's 5 ms loop on the twin; stops at the first non-OK step."""
    twin = Planar2RTwin()
    state = laws.Estimates(np.zeros(4), np.array([4.0, 5.0, 2.0]))
    dets, flags = [], []
    for k in range(int(round(t_end / h))):
        res = laws.step(params, state, twin.outputs(), CIRCLE.sample(k * h)[0], h)
        if res.status != laws.OK:
            return res.status, k * h, np.array(dets), np.array(flags)
        dets.append(res.diagnostics.det_J_hat)
        flags.append(res.diagnostics.projected)
        twin.set_inputs(tau=res.command)
        twin.do_step(k * h, h)
        state = res.state
    return laws.OK, t_end, np.array(dets), np.array(flags)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # the twin overflows as the arm runs away
def test_without_projection_the_estimate_goes_singular():
    params = laws.get("controller1").make_params(MODEL, **GAINS)
    status, t, dets, _ = sampled_run(params, t_end=3.0)
    # |det J_hat| falls to about 0.02, the command through J_hat^-1 grows, and the arm's
    # state is no longer finite at 0.28 s: the step given NaN measurements says NONFINITE
    assert status == laws.NONFINITE and t < 1.0
    assert np.abs(dets).min() < 0.05


def test_projection_keeps_det_above_its_floor_and_says_when_it_acted():
    floor = 2.0
    params = laws.get("controller1").make_params(MODEL, **GAINS,
                                                 projection={"det_floor": floor})
    status, t, dets, flags = sampled_run(params)
    assert status == laws.OK and t == 10.0
    assert np.abs(dets).min() >= floor * (1 - 1e-9)
    assert np.any(flags & laws.PROJECTED_DET)        # it had to act
    assert not np.all(flags & laws.PROJECTED_DET)    # and not all the time


def test_box_projection_clips_the_estimates_and_flags_it():
    spec = {"lower": [1.0, 3.0, 0.0], "upper": [4.5, 5.5, 2.5]}
    params = laws.get("controller1").make_params(MODEL, **dict(GAINS, Gamma_d=200),
                                                 projection=spec)
    res = laws.step(params, laws.Estimates(np.zeros(4), np.array([5.0, 5.0, 2.0])),
                    Planar2RTwin().outputs(), CIRCLE.sample(0.0)[0], 0.005)
    assert res.diagnostics.projected & laws.PROJECTED_BOX
    assert res.state.ahat_k[0] <= 4.5


def test_det_gradient_matches_finite_differences():
    q = np.array([0.4, 0.9])
    a = np.array([3.0, 4.0, 1.5])
    d, grad = projection.abs_det_and_gradient(MODEL.token, q, a)
    eps = 1e-6
    fd = [(abs(np.linalg.det(robots.jacobian(MODEL.token, q, a + eps * e)))
           - abs(np.linalg.det(robots.jacobian(MODEL.token, q, a - eps * e)))) / (2 * eps)
          for e in np.eye(3)]
    assert d == pytest.approx(abs(np.linalg.det(robots.jacobian(MODEL.token, q, a))))
    np.testing.assert_allclose(grad, fd, rtol=1e-6)
