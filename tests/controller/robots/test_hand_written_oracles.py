"""The bundled robots, derived from their descriptions, against the models written by hand
before (tests/controller/robots/oracles): the same true parameters and the same f, J,
dJ/dt, Y_k, Y_d, M, C and g at random states, in the same bases."""

from __future__ import annotations

import numpy as np
import pytest

from controller import robots
from tests.controller.robots.oracles import elbow3r, planar2r

PAIRS = {"planar2r": planar2r.MODEL, "elbow3r": elbow3r.MODEL}
KERNELS = ("fkine", "jacobian", "jacobian_dot", "Y_k", "Y_d", "inertia", "coriolis", "gravity")


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_true_parameters_are_the_hand_written_ones(name):
    derived, hand = robots.get(name), PAIRS[name]
    assert derived.ad_names == hand.ad_names and derived.ak_names == hand.ak_names
    for ours, theirs in zip(derived.true_parameters(), hand.true_parameters()):
        np.testing.assert_allclose(ours, theirs, rtol=1e-15, atol=2e-15)


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_kernels_are_the_hand_written_ones(name):
    derived, hand = robots.get(name), PAIRS[name]
    rng = np.random.default_rng(5)
    n = derived.n
    for _ in range(30):
        q, qd, z, zd = (rng.uniform(-3, 3, n) for _ in range(4))
        a_k, a_d = rng.normal(size=derived.n_ak), rng.normal(size=derived.n_ad)
        args = {"fkine": (q, a_k), "jacobian": (q, a_k), "jacobian_dot": (q, qd, a_k),
                "Y_k": (q, z), "Y_d": (q, qd, z, zd), "inertia": (q, a_d),
                "coriolis": (q, qd, a_d), "gravity": (q, a_d)}
        for kernel in KERNELS:
            ours = getattr(robots, kernel)(derived.token, *args[kernel])
            theirs = getattr(hand, kernel)(*args[kernel])
            np.testing.assert_allclose(ours, theirs, rtol=1e-13, atol=1e-13, err_msg=kernel)
