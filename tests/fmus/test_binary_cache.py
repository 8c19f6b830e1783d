"""The cache of compiled FMU binaries (fmus/build.py, ``_compile``): the same sources with
the same compiler give the cached binary and the same FMU, byte for byte, without running
the compiler; a one-byte change of a source, another compiler or a cached file whose bytes
are not the recorded ones compile anew; a folder whose sources include a file outside it is
cached by the bytes of what the compiler says it includes (and not at all if it cannot
say); ``$ROBOCOSIM_BINARY_CACHE=0`` always compiles."""

from __future__ import annotations

import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

from fmus import build, windows
from robocosim import compiler
from robocosim.cachedir import CACHE_VARIABLE



@pytest.fixture
def counted(monkeypatch, tmp_path):
    """A cache of the test's own, and the compiler runs of FMU builds counted."""
    monkeypatch.setenv(CACHE_VARIABLE, str(tmp_path / "cache"))
    monkeypatch.delenv(build.BINARY_CACHE_VARIABLE, raising=False)
    runs = []
    real = subprocess.run

    def run(command, *args, **kwargs):
        if kwargs.get("cwd") is not None and "-o" in command:
            runs.append(command)
        return real(command, *args, **kwargs)

    monkeypatch.setattr(build.subprocess, "run", run)
    return runs


def _model(tmp_path: Path, name: str = "model") -> Path:
    """A small self-contained test model (tests/fmus/models/Decay)."""
    folder = tmp_path / name
    shutil.copytree(Path(__file__).resolve().parent / "models" / "Decay", folder)
    return folder


def _entries(tmp_path: Path) -> list[Path]:
    root = tmp_path / "cache" / "fmu-binaries"
    return sorted(p for p in root.iterdir() if not p.name.startswith(".")) if root.exists() \
        else []


def test_the_same_sources_give_the_cached_binary_and_the_same_fmu(counted, tmp_path):
    model = _model(tmp_path)
    first = build.build_fmu(model, tmp_path / "a", "2.0").read_bytes()
    assert len(counted) == 1 and len(_entries(tmp_path)) == 1
    second = build.build_fmu(model, tmp_path / "b", "2.0").read_bytes()
    assert len(counted) == 1                    # no compiler run
    assert first == second
    build.build_fmu(model, tmp_path / "c", "3.0")   # another version: other glue, compiled
    assert len(counted) == 2 and len(_entries(tmp_path)) == 2


def test_a_one_byte_change_compiles_anew(counted, tmp_path):
    model = _model(tmp_path)
    build.build_fmu(model, tmp_path / "a", "2.0")
    source = model / "model.c"
    source.write_bytes(source.read_bytes() + b"\n")
    build.build_fmu(model, tmp_path / "b", "2.0")
    assert len(counted) == 2 and len(_entries(tmp_path)) == 2


def test_another_compiler_compiles_anew(counted, tmp_path, monkeypatch):
    model = _model(tmp_path)
    build.build_fmu(model, tmp_path / "a", "2.0")
    monkeypatch.setenv("CC", shutil.which("gcc") or "gcc")  # another command, same compiler
    compiler.identity.cache_clear()
    build.build_fmu(model, tmp_path / "b", "2.0")
    assert len(counted) == 2


def test_a_cached_binary_whose_bytes_changed_is_rebuilt(counted, tmp_path):
    model = _model(tmp_path)
    good = build.build_fmu(model, tmp_path / "a", "2.0").read_bytes()
    entry, = _entries(tmp_path)
    binary = next(p for p in entry.iterdir() if p.suffix in (".so", ".dylib"))
    binary.write_bytes(b"\x7fELF not the binary that was built")
    again = build.build_fmu(model, tmp_path / "b", "2.0").read_bytes()
    assert len(counted) == 2 and again == good


def _outside_model(root: Path) -> tuple[Path, Path]:
    """(the small test model with its start scaled by a header of a sibling folder,
    ``#include "../Shared/scale.h"``, that sibling folder), under ``root``."""
    folder = _model(root, "Decay")
    shared = root / "Shared"
    shared.mkdir()
    (shared / "scale.h").write_text("#define DECAY_START_SCALE 1.0\n")
    source = folder / "model.c"
    text = source.read_text()
    assert "m->x = m->x0;" in text
    source.write_text('#include "../Shared/scale.h"\n' +
                      text.replace("m->x = m->x0;", "m->x = DECAY_START_SCALE * m->x0;"))
    return folder, shared


def test_sources_that_include_a_file_outside_their_folder_are_cached_by_what_they_include(
        counted, tmp_path):
    folder, outside = _outside_model(tmp_path / "one")
    first = build.build_fmu(folder, tmp_path / "a", "2.0")
    build.build_fmu(folder, tmp_path / "b", "2.0")
    assert len(counted) == 1 and len(_entries(tmp_path)) == 1
    elsewhere, _ = _outside_model(tmp_path / "two")     # the same files at another path
    again = build.build_fmu(elsewhere, tmp_path / "c", "2.0")
    assert len(counted) == 1
    with zipfile.ZipFile(first) as a, zipfile.ZipFile(again) as b:
        binary = next(n for n in a.namelist() if n.startswith("binaries/"))
        assert a.read(binary) == b.read(binary)
    header = outside / "scale.h"          # only the file outside the folder changes
    header.write_bytes(header.read_bytes() + b"\n")
    build.build_fmu(folder, tmp_path / "d", "2.0")
    assert len(counted) == 2 and len(_entries(tmp_path)) == 2


def test_a_compiler_that_cannot_list_the_includes_compiles_every_time(counted, tmp_path,
                                                                     monkeypatch):
    folder, _ = _outside_model(tmp_path)
    monkeypatch.setattr(build, "_dependencies", lambda *args: None)
    for _ in range(2):
        build.build_fmu(folder, tmp_path / "out", "2.0")
    assert len(counted) == 2 and _entries(tmp_path) == []


@pytest.mark.skipif(windows.compiler() is None, reason=f"no MinGW-w64 ({windows.INSTALL_HINT})")
def test_the_windows_dll_is_cached_beside_the_native_binary(counted, tmp_path):
    model = _model(tmp_path)
    first = build.build_fmu(model, tmp_path / "a", "2.0", windows_binary=True)
    crossed = [c for c in counted if Path(c[0]).name == windows.COMPILER]
    assert len(counted) == 2 and len(crossed) == 1 and len(_entries(tmp_path)) == 2
    again = build.build_fmu(model, tmp_path / "b", "2.0", windows_binary=True)
    assert len(counted) == 2
    assert first.read_bytes() == again.read_bytes()


def test_the_cache_can_be_turned_off(counted, tmp_path, monkeypatch):
    monkeypatch.setenv(build.BINARY_CACHE_VARIABLE, "0")
    model = _model(tmp_path)
    for _ in range(2):
        build.build_fmu(model, tmp_path / "a", "2.0")
    assert len(counted) == 2 and _entries(tmp_path) == []
