"""What other FMI tools do with the export, as docs/ssp.md and docs/controller-fmu.md say
(``python -m tests.cosim.ssp.other_masters`` prints the same figures): fmpy.simulate_fmu with
the plant in the loop gives robocosim's bits (FMI 2.0 and 3.0); fmpy.ssp cannot run the
system; neither fmpy.ssp nor libcosim 0.0.6 loads the FMI 3.0 system; the controller alone,
open loop, has its estimates and command drift without bound."""

from __future__ import annotations

import tempfile

import numpy as np
import pytest

from tests.cosim.ssp.other_masters import example, fmpy_ssp, libcosim_fmi3, open_loop

COLUMNS = ["t", "q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2", "tau1", "tau2"]


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_simulate_fmu_with_the_plant_in_the_loop_gives_robocosims_bits(version, exported,
                                                                       master_runs,
                                                                       tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))   # fmpy.extract's folders
    rows, result = example("fmpy_simulate").run(str(exported("controller1", version)
                                                     .controller.parent))
    own = master_runs("controller1").timeseries()
    np.testing.assert_array_equal(np.array(rows), own[COLUMNS].to_numpy())
    # simulate_fmu's own record: the estimates theta_k, which depend on no input
    np.testing.assert_array_equal(result["time"], own["t"].to_numpy())
    estimates = result.dtype.names[1:]
    assert "ahat_d1" in estimates and "ahat_k1" in estimates
    for name in estimates:
        np.testing.assert_array_equal(result[name], own[name].to_numpy(), err_msg=name)


def test_fmpy_ssp_sets_every_input_to_zero_first_and_the_plant_diverges(exported, tmp_path):
    e = exported("controller1")
    outcome = fmpy_ssp(e.system, 10.0, 0.005, tmp_path)
    assert outcome.error == "FMICallException: fmi2DoStep failed with status 3 (error)."
    assert "fmi2DoStep: the state is no longer finite at t = 0.009 s (diverged)" \
        in outcome.printed
    # whatever the controller's start values (the plant's initial outputs), fmpy.ssp writes
    # 0.0 on every connector before the first step
    assert outcome.first_inputs == {"q1": 0.0, "x1": 0.0}


def test_fmpy_ssp_loads_an_fmi_3_system_as_fmi_2(exported, tmp_path):
    outcome = fmpy_ssp(exported("controller1", "3.0").system, 0.05, 0.005, tmp_path)
    assert outcome.error.startswith("Exception: Cannot find shared library ")
    assert outcome.error.endswith("/binaries/linux64/Planar2R.so.")   # the FMI 2.0 folder


def test_libcosim_0_0_6_does_not_load_an_fmi_3_system(exported):
    pytest.importorskip("libcosimpy")
    outcome = libcosim_fmi3(exported("controller1", "3.0").system)
    assert outcome.error == ("AssertionError: Unable to create execution from path. Please "
                             "check if path is correct.")


def test_the_controller_alone_open_loop_drifts_without_bound_and_reports_ok(exported):
    found = open_loop(exported("controller1").controller)
    (tau_early, _, status_early, ahat_early), (tau_1s, tau2_1s, status_1s, ahat_1s) = (
        found[0.1], found[1.0])
    assert status_early == status_1s == found[10.0][2] == 0        # every value stays finite
    assert abs(tau_early) < 1e4 and min(abs(tau_1s), abs(tau2_1s)) > 1e11
    assert abs(ahat_1s) > 1e8 > 1e2 > abs(ahat_early)
