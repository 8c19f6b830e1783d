"""The bundled Controller I and transpose-Jacobian runs against an independent reference
written from the paper's equations (tests/independent/paper_reference.py), over the full 10 s,
and the reference's own error figures against the table the README prints."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from cosim import api
from tests.independent import paper_reference as ref

README = Path(__file__).resolve().parents[2] / "README.md"


def readme_row(name: str) -> tuple[float, float]:
    """(max, RMS) error in mm of ``name`` in the README's table."""
    row = re.search(rf"^\s*{name}\s+ok\s+([\d.]+)\s+([\d.]+)", README.read_text(), re.M)
    assert row, f"no row for {name} in the README's table"
    return float(row.group(1)), float(row.group(2))


@pytest.mark.parametrize("name, transpose", [("controller1", False),
                                             ("transpose_jacobian", True)])
def test_bundled_run_agrees_with_the_independent_reference(name, transpose, tmp_path):
    t, x_ref, err = ref.run(ref.PAPER_GAINS, transpose, duration=10.0)
    df = api.run(api.load_scenario(name), tmp_path / name, report=False).timeseries()
    assert len(df) == len(t) and np.array_equal(df["t"].to_numpy(), t)
    x_run = df[["x1", "x2"]].to_numpy()
    assert np.max(np.abs(x_run - x_ref)) < 1e-9                       # m, over the 10 s
    window = (t >= 6.0) & (t <= 10.0)
    max_mm, rms_mm = 1e3 * err[window].max(), 1e3 * np.sqrt(np.mean(err[window] ** 2))
    assert (round(max_mm, 3), round(rms_mm, 3)) == readme_row(name)


def test_a_wrong_sign_in_the_reference_is_seen():
    """The comparison can fail: flipping the sign of the kinematic adaptation (13) moves the
    task-space path by far more than the tolerance within a second."""
    good = ref.run(ref.PAPER_GAINS, False, duration=1.0)[1]
    flipped = ref.Gains(**{**ref.PAPER_GAINS.__dict__, "Gamma_k": -300.0})
    bad = ref.run(flipped, False, duration=1.0)[1]
    assert np.max(np.abs(bad - good)) > 1e-4
