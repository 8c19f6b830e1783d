"""The exported system.ssp in another master: libcosim runs it to the end, and what it gives
is the side-by-side loop (the command reaches the plant one step late), not robocosim's."""

from __future__ import annotations

import numpy as np
import pytest

from cosim import api
from tests.cosim.ssp.libcosim_run import run_libcosim, side_by_side, tracking_errors

pytest.importorskip("libcosimpy")


def test_libcosim_runs_the_exported_system_to_the_end_one_step_late(exported, master_runs):
    e, sc = exported("controller1"), api.load_scenario("controller1")
    lib = run_libcosim(e.system, sc.steps)                         # t_1 .. t_N
    assert lib.shape == (sc.steps, 2) and np.all(np.isfinite(lib))
    late = side_by_side(e.controller, e.plant, sc.steps, sc.step)
    np.testing.assert_array_equal(lib, late[1:])                   # exactly the delayed loop
    own = master_runs("controller1").timeseries()[["x1", "x2"]].to_numpy()
    np.testing.assert_array_equal(lib[0], own[1])                  # u_0 comes from y_0 in both
    assert np.max(np.abs(lib[1] - own[2])) > 1e-7                  # then u_1 from y_0: late
    peak, rms = tracking_errors(lib, sc, first=1)
    own_peak, own_rms = tracking_errors(own, sc)
    assert own_peak == pytest.approx(master_runs("controller1").metrics["max_err_m"], abs=1e-15)
    assert abs(peak - own_peak) > 1e-5 and abs(rms - own_rms) > 1e-5   # a different result
