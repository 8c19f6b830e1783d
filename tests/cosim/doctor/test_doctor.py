"""``robocosim check``: a table of what passed, what failed and what to do; exit 0 only when
every check passes."""

from __future__ import annotations

import pytest

from cosim.cli import main
from cosim.doctor import FAIL, PASS, SKIP, Options, diagnose
from tests.cosim.conftest import VENDOR_PORTS

FAST = Options(run_steps=40, cost_steps=100)


def by_check(rows):
    return {r.check: r for r in rows}


def failed(rows):
    return [r.check for r in rows if r.status == FAIL]


def test_bundled_fmu_passes_every_check_and_exits_0(bundled_fmus, capsys):
    code = main(["check", str(bundled_fmus["2.0"]), "--cost-steps", "100"])
    out = capsys.readouterr().out
    assert code == 0, out
    results = [line.split()[0] for line in out.splitlines()[1:-1] if not line.startswith(" ")]
    assert results == ["pass"] * 27
    assert "cost per step" in out and "us per step in-process" in out
    assert out.rstrip().endswith("27 passed, 0 failed, 0 skipped")


def test_vendor_fmu_passes_through_its_port_map(test_fmus):
    rows = diagnose(test_fmus["VendorArm"], Options(ports=VENDOR_PORTS, run_steps=40,
                                                    cost_steps=100))
    assert failed(rows) == [] and all(r.status == PASS for r in rows)
    checks = by_check(rows)
    assert "'deg' = 0.01745329252 rad = the map's scale" in checks["units q"].detail
    assert "q = [0.261799, 1.0472] rad" in checks["instantiate and initialise"].detail


def test_vendor_fmu_against_the_bundled_map_fails_naming_the_missing_names(test_fmus, capsys):
    code = main(["check", str(test_fmus["VendorArm"]), "--cost-steps", "100"])
    out = capsys.readouterr().out
    assert code == 1
    assert "VendorArm.fmu has no variable 'tau1', 'tau2'" in out
    assert "what to do:" in out and "--ports" in out
    rows = diagnose(test_fmus["VendorArm"], FAST)
    assert by_check(rows)["instantiate and initialise"].status == SKIP


def test_model_exchange_only_fmu_passes_through_cvode(test_fmus):
    rows = diagnose(test_fmus["Planar2RME"], FAST)
    assert failed(rows) == []
    assert by_check(rows)["interface"].detail.startswith("ModelExchange (integrated by fmpy's "
                                                         "CVode")


def test_fmu_returning_an_error_at_1s_fails_the_cost_run_naming_time_and_message(test_fmus):
    rows = diagnose(test_fmus["ErrorAt1s"], Options(run_steps=40, cost_steps=300))
    assert failed(rows) == ["cost per step"]
    row = by_check(rows)["cost per step"]
    assert row.detail.startswith("ErrorAt1s.fmu: fmi2DoStep: t=1 s: returned ERROR")
    assert "injected fault" in row.detail
    assert "read what the FMU logged" in row.todo


def test_fmu_that_segfaults_is_reported_and_the_checks_after_it_skipped(test_fmus, capsys):
    code = main(["check", str(test_fmus["CrashAt05s"]), "--cost-steps", "100"])
    out = capsys.readouterr().out
    assert code == 1
    assert "crashed (signal SIGSEGV) during fmi2DoStep at t=0.5 s" in " ".join(out.split())
    assert "--isolate" in out
    assert "skip    cost per step" in out and "skip    finite outputs" in out
    rows = by_check(diagnose(test_fmus["CrashAt05s"], FAST))  # runs of 40 steps: 0.2 s
    assert rows["identical runs"].status == PASS
    assert rows["cost per step"].status == FAIL
    assert ("crashed (signal SIGSEGV) during fmi2DoStep, in a timed run of 100 steps from "
            "t=0.5 s") in rows["cost per step"].detail


def test_fmu_with_state_shared_between_instances_fails_reinstantiation_and_repeatability(
        test_fmus):
    rows = diagnose(test_fmus["StatefulArm"], FAST)
    assert failed(rows) == ["free and instantiate again", "identical runs"]
    assert "the new instance starts elsewhere" in by_check(rows)["free and instantiate again"].detail
    assert "differ from step 1 on" in by_check(rows)["identical runs"].detail


@pytest.mark.parametrize("name, check, cause", [
    ("truncated", "archive", "not a readable zip archive"),
    ("traversal", "archive", "climbs out of the archive with '..'"),
    ("missing_variable", "variables signals.xd", "has no variable 'xd2'"),
])
def test_broken_archives_fail_the_static_checks_and_skip_the_dynamic_ones(name, check, cause,
                                                                          broken_fmus):
    rows = diagnose(broken_fmus[name], FAST)
    assert failed(rows) == [check]
    assert cause in by_check(rows)[check].detail
    assert by_check(rows)[check].todo
    assert by_check(rows)["cost per step"].status == SKIP


def test_unloadable_binary_passes_static_checks_and_fails_instantiation(bundled_fmus, tmp_path):
    import zipfile

    from tests.cosim.conftest import _rewrite

    with zipfile.ZipFile(bundled_fmus["2.0"]) as archive:
        binary = next(n for n in archive.namelist() if n.endswith(".so"))
    broken = _rewrite(bundled_fmus["2.0"], tmp_path / "Planar2R.fmu", {binary: b"garbage\n"})
    rows = diagnose(broken, FAST)
    assert failed(rows) == ["instantiate and initialise"]
    assert "cannot load its binary" in by_check(rows)["instantiate and initialise"].detail


def test_check_refuses_a_non_positive_step(bundled_fmus, capsys):
    assert main(["check", str(bundled_fmus["2.0"]), "--step", "0"]) == 2
    assert "--step 0.0: expected a positive number of seconds" in capsys.readouterr().err
