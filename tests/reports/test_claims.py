"""The paper's claims: verdict rules on made-up metrics, and the measures they use."""

from __future__ import annotations

import numpy as np
import pytest

from reports import claims
from reports.measures import ErrorMeasures, axis_imbalance, axis_peaks, convergence_time


def ok(max_err=None, peak=100.0, rms=10.0, **more) -> dict:
    return {"status": "ok", "max_err_m": max_err, "rms_err_m": max_err, "peak_abs_tau_Nm": peak,
            "rms_tau_Nm": rms, "error_window_s": [6.0, 10.0], "diverged_at_s": None, **more}


def runs(**metrics) -> claims.Runs:
    return {law: (law, m) for law, m in metrics.items()}


@pytest.mark.parametrize("value, verdict", [
    (1.5e-3, claims.REPRODUCED), (2.25e-3, claims.REPRODUCED), (1.0e-3, claims.REPRODUCED),
    (2.3e-3, claims.NOT_REPRODUCED), (0.99e-3, claims.NOT_REPRODUCED),
    (9.5e-3, claims.NOT_REPRODUCED)])
def test_about_means_within_the_stated_factor(value, verdict):
    claim = claims.level_claim(runs(controller1=ok(value)), claims.C1, "C I about 1.5 mm")
    assert claim.verdict == verdict


def test_a_diverged_run_makes_its_claim_not_reproduced_with_the_time():
    m = {"status": "diverged", "diverged_at_s": 0.09, "message": "state beyond the limits",
         "max_err_m": None}
    claim = claims.accuracy_claim(runs(controller2=m, transpose_jacobian=ok(6e-3)), claims.C2,
                                  claims.TJ, "C II comparable", comparable=True)
    assert claim.verdict == "not reproduced (diverged at t = 0.09 s)"
    assert claim.css == "not-reproduced"


def test_a_diverged_reference_leaves_the_claim_not_assessed():
    m = {"status": "diverged", "diverged_at_s": 1.5, "message": "x", "max_err_m": None}
    claim = claims.accuracy_claim(runs(controller2=ok(6e-3), transpose_jacobian=m), claims.C2,
                                  claims.TJ, "C II comparable", comparable=True)
    assert claim.verdict == claims.NOT_ASSESSED and "1.5 s" in claim.why


def test_a_missing_run_leaves_the_claim_not_assessed():
    claim = claims.level_claim(runs(), claims.TJ, "baseline about 6 mm")
    assert claim.verdict == claims.NOT_ASSESSED and "no transpose_jacobian run" in claim.why


@pytest.mark.parametrize("ratio, verdict", [(1.9, claims.REPRODUCED), (0.55, claims.REPRODUCED),
                                            (2.1, claims.NOT_REPRODUCED),
                                            (0.45, claims.NOT_REPRODUCED)])
def test_comparable_means_within_a_factor_two(ratio, verdict):
    r = runs(controller2=ok(ratio * 6e-3), transpose_jacobian=ok(6e-3))
    assert claims.accuracy_claim(r, claims.C2, claims.TJ, "", comparable=True).verdict == verdict


@pytest.mark.parametrize("c1, tj, verdict", [
    ((50.0, 5.0), (200.0, 10.0), claims.REPRODUCED), ((50.0, 12.0), (200.0, 10.0), claims.PARTLY),
    ((250.0, 12.0), (200.0, 10.0), claims.NOT_REPRODUCED)])
def test_torque_claim_needs_lower_peak_and_rms(c1, tj, verdict):
    r = runs(controller1=ok(1e-3, *c1), transpose_jacobian=ok(1e-3, *tj))
    assert claims.torque_claim(r, "").verdict == verdict


def measures(convergence, imbalance) -> ErrorMeasures:
    return ErrorMeasures(0.06, 0.012, convergence, [1e-3, 1e-3], imbalance, 10.0)


@pytest.mark.parametrize("ei, c1, verdict", [
    ((1.0, 1.2), (5.0, 2.0), claims.REPRODUCED), ((1.0, 3.0), (5.0, 2.0), claims.PARTLY),
    ((None, 1.2), (5.0, 2.0), claims.PARTLY), ((6.0, 3.0), (5.0, 2.0), claims.NOT_REPRODUCED),
    ((4.0, 3.0), (None, 2.0), claims.PARTLY)])
def test_inertia_claim_needs_faster_and_more_uniform(ei, c1, verdict):
    table = {claims.EI: measures(*ei), claims.C1: measures(*c1)}
    r = runs(estimated_inertia=ok(1e-3), controller1=ok(1e-3))
    assert claims.inertia_claim(r, table.__getitem__, "").verdict == verdict


def test_convergence_time_is_when_the_error_stays_below_the_level():
    t = np.arange(6.0)
    assert convergence_time(t, np.array([5.0, 1.0, 3.0, 1.0, 0.5, 0.2]), 2.0) == 3.0
    assert convergence_time(t, np.array([1.0, 1.0, 1.0, 1.0, 1.0, 1.0]), 2.0) == 0.0
    assert convergence_time(t, np.array([5.0, 1.0, 1.0, 1.0, 1.0, 3.0]), 2.0) is None
    assert convergence_time(t, np.array([5.0, np.nan, 1.0, 1.0, 1.0, 1.0]), 2.0) == 2.0


def test_axis_imbalance_compares_the_axes_peaks_in_the_window():
    t = np.linspace(0.0, 10.0, 11)
    dx = np.vstack([np.where(t < 6, 9.0, 2.0), np.where(t < 6, 0.1, -1.0)])
    peaks = axis_peaks(t, dx, (6.0, 10.0))
    np.testing.assert_allclose(peaks, [2.0, 1.0])
    assert axis_imbalance(peaks) == pytest.approx(2.0)
    assert axis_peaks(t, dx, (20.0, 30.0)) is None
    assert axis_imbalance(np.array([1.0, 0.0])) is None
