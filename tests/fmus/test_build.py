"""Building FMUs: missing compiler, compiler errors, staleness, the CLI, a second model."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from tests.validation import validate_fmu

from cosim.cli import main
from fmus import build
from fmus.build import build_fmu
from fmus.bundled import bundled_model_dir, ensure_bundled
from robocosim.errors import BuildError

DECAY = Path(__file__).parent / "models" / "Decay"


@pytest.fixture(scope="module")
def planar2r():
    """The bundled plant's generated model folder (made before any test hides the
    compiler)."""
    return bundled_model_dir("Planar2R")


@pytest.fixture
def no_compiler(planar2r, monkeypatch, tmp_path):
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setenv("PATH", str(tmp_path / "empty-bin"))


def test_missing_compiler_says_what_to_install(planar2r, no_compiler, tmp_path):
    with pytest.raises(BuildError, match=r"no C compiler found \(looked for \$CC, cc, gcc\): "
                                         r"install gcc, e.g. `apt-get install gcc`"):
        build_fmu(planar2r, tmp_path, "2.0")


def test_missing_cc_from_the_environment_is_named(planar2r, monkeypatch, tmp_path):
    monkeypatch.setenv("CC", "no-such-compiler-xyz")
    with pytest.raises(BuildError, match=r"\$CC='no-such-compiler-xyz' was not found"):
        build_fmu(planar2r, tmp_path, "3.0")


def test_compiler_error_is_reported_with_the_compilers_message(planar2r, tmp_path):
    model = tmp_path / "Broken"
    shutil.copytree(planar2r, model)
    with open(model / "model.c", "a") as f:
        f.write("\nstatic int unused_and_wrong = undeclared_name;\n")
    with pytest.raises(BuildError, match="(?s)failed.*undeclared_name"):
        build_fmu(model, tmp_path / "out", "2.0")
    assert not (tmp_path / "out" / "Planar2R.fmu").exists()


def test_malformed_variable_table_names_file_and_entry(planar2r, tmp_path):
    model = tmp_path / "Bad"
    shutil.copytree(planar2r, model)
    toml = model / "variables.toml"
    toml.write_text(toml.read_text().replace('causality = "output"', 'causality = "outptu"', 1))
    with pytest.raises(BuildError, match=r"variables.toml: variable 5 \(q1\): causality "):
        build_fmu(model, tmp_path / "out", "2.0")


def test_ensure_bundled_builds_only_when_missing_or_stale(tmp_path):
    fmu = ensure_bundled("3.0", out_dir=tmp_path)
    assert fmu == tmp_path / "fmi3" / "Planar2R.fmu" and fmu.is_file()
    built_at = fmu.stat().st_mtime_ns
    assert ensure_bundled("3.0", out_dir=tmp_path).stat().st_mtime_ns == built_at
    os.utime(fmu, (0, 0))  # older than every source
    assert ensure_bundled("3.0", out_dir=tmp_path).stat().st_mtime > 0
    assert not (tmp_path / "fmi2").exists()  # only the version asked for


def test_cli_build_fmus_writes_both_versions(tmp_path, capsys):
    assert main(["build-fmus", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out.split()
    assert printed == [str(tmp_path / "fmi2" / "Planar2R.fmu"),
                       str(tmp_path / "fmi3" / "Planar2R.fmu")]
    assert all(Path(p).is_file() for p in printed)


def test_cli_build_fmus_without_compiler_prints_one_error_line(no_compiler, tmp_path, capsys):
    assert main(["build-fmus", "--out", str(tmp_path), "--force"]) == BuildError.exit_code
    err = capsys.readouterr().err
    assert err.startswith("error: no C compiler found") and err.count("\n") == 1


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_glue_builds_a_model_exchange_only_model_with_other_names(tmp_path, version):
    fmu = build_fmu(DECAY, tmp_path, version)
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    assert md.coSimulation is None and md.modelExchange.modelIdentifier == "Decay"
    result = simulate_fmu(extract(str(fmu), str(tmp_path / "x")), stop_time=1.0,
                          output_interval=0.1, relative_tolerance=1e-10,
                          start_values={"rate": 3.0})
    np.testing.assert_allclose(result["x"], np.exp(-3.0 * result["time"]), rtol=1e-6)


def test_a_model_exchange_only_fmu_refuses_co_simulation(tmp_path):
    from fmpy.fmi3 import FMU3Slave

    fmu = build_fmu(DECAY, tmp_path, "3.0")
    md = read_model_description(str(fmu))
    messages = []
    slave = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(fmu), str(tmp_path / "x")),
                      modelIdentifier="Decay")
    with pytest.raises(Exception, match="instantiate"):
        slave.instantiate(logMessage=lambda env, status, cat, msg: messages.append(msg))
    assert messages == [b"fmi3InstantiateCoSimulation: this FMU does not support Co-Simulation"]
