"""tests/validation.py: fmpy's verdict on an FMU that passed is remembered by its bytes; one
that fails is validated every time, and any change of the bytes validates anew."""

from __future__ import annotations

import zipfile

import fmpy.validation

from tests import validation


def test_a_passing_fmu_is_remembered_by_its_bytes_and_a_failing_one_never(
        bundled_fmus, tmp_path, monkeypatch):
    monkeypatch.setenv(validation.CACHE_VARIABLE, str(tmp_path / "cache"))
    calls = []
    real = fmpy.validation.validate_fmu
    monkeypatch.setattr(fmpy.validation, "validate_fmu",
                        lambda path: (calls.append(path), real(path))[1])
    good = bundled_fmus["2.0"]
    assert validation.validate_fmu(good) == [] and validation.validate_fmu(good) == []
    assert len(calls) == 1
    bad = tmp_path / "bad.fmu"
    with zipfile.ZipFile(good) as old, zipfile.ZipFile(bad, "w") as new:
        for item in old.infolist():
            data = old.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = data.replace(b'causality="input"', b'causality="nonsense"', 1)
            new.writestr(item, data)
    for _ in range(2):
        assert validation.validate_fmu(bad) != []
    assert len(calls) == 3
    other = tmp_path / "other.fmu"
    other.write_bytes(good.read_bytes() + b"\0")      # one byte more: validated anew
    validation.validate_fmu(other)
    assert len(calls) == 4
