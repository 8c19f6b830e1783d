"""Measuring decay rates: transient under a periodic steady state, fit window, slope."""

from __future__ import annotations

import numpy as np
import pytest

from controller import trajectories
from cosim.analysis import ratefit

CIRCLE = trajectories.Circle((0.0, 0.0), 0.3, np.pi)      # period 2 s
H = 0.005


def _signal(rate, t, floor=2e-4):
    steady = floor * np.column_stack([np.cos(np.pi * t + 0.3), np.sin(np.pi * t + 0.3)])
    decay = 0.06 * np.exp(-rate * t)[:, None] * np.array([0.8, -0.6])
    return decay + steady


def test_transient_removes_a_periodic_steady_state_and_keeps_the_decay():
    t = np.arange(2001) * H
    tr = ratefit.transient(t, _signal(3.0, t), CIRCLE)
    assert tr.subtracted and tr.usable_until == pytest.approx(6.0 - H)
    keep = t < 6.0
    expected = 0.06 * np.exp(-3.0 * t[keep])
    # the subtracted sample, two or more periods later, still holds exp(-2 * 3 * 2) of it
    assert np.linalg.norm(tr.d[keep], axis=1) == pytest.approx(expected, rel=1.01 * np.exp(-12.0))


def test_fit_rate_recovers_the_rate_decades_below_the_floor():
    t = np.arange(2001) * H
    fit = ratefit.fit_rate(ratefit.transient(t, _signal(4.0, t), CIRCLE), 0.0)
    assert fit.rate == pytest.approx(4.0, rel=1e-6)
    assert fit.window[0] == 0.0 and fit.window[1] > 5.0


def test_without_a_period_the_fit_stops_above_the_final_level():
    line = trajectories.PointToPoint((0.0, 0.0), (0.1, 0.0), 1.0)
    t = np.arange(2001) * H
    dx = 0.06 * np.exp(-2.0 * t)[:, None] * np.array([1.0, 0.0]) + 1e-5
    tr = ratefit.transient(t, dx, line)
    assert not tr.subtracted
    fit = ratefit.fit_rate(tr, 0.0)
    assert np.linalg.norm(dx[t <= fit.window[1]], axis=1).min() > tr.level
    assert fit.rate == pytest.approx(2.0, rel=0.05)


def test_fit_rate_says_why_it_cannot_fit():
    t = np.arange(2001) * H
    tr = ratefit.transient(t, _signal(4.0, t), CIRCLE)
    fit = ratefit.fit_rate(tr, 7.0)
    assert fit.rate is None and "no samples" in fit.reason


def test_transient_rejects_mismatched_rows():
    with pytest.raises(ValueError, match="matching rows"):
        ratefit.transient(np.arange(5), np.zeros((4, 2)), CIRCLE)


def test_modal_start_waits_until_the_fast_mode_has_died():
    """Modes at 1/s and 10/s of equal size: the fast one carries less than 5 % of the
    error after ln(20) / 9 s."""
    A = np.diag(np.exp(-np.array([1.0, 10.0]) * H))
    start = ratefit.modal_start(A, np.array([[1.0, 1.0]]), np.array([1.0, 1.0]), H, 0.0, 5.0)
    assert start == pytest.approx(np.log(20.0) / 9.0, abs=H)


def test_modal_start_lumps_modes_of_nearly_equal_rate():
    A = np.diag(np.exp(-np.array([1.0, 1.05]) * H))
    start = ratefit.modal_start(A, np.array([[1.0, 1.0]]), np.array([1.0, 1.0]), H, 0.5, 5.0)
    assert start == 0.5
