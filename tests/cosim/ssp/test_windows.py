"""The Windows x86-64 DLL cross-compiled by MinGW-w64 (where it is installed; .ci/run installs
it): a 64-bit PE DLL that exports every function of the FMI header and imports only Windows'
own DLLs, rebuilt from the FMU's sources/ to the same bytes; and, without the cross-compiler,
a build that says so instead of failing."""

from __future__ import annotations

import re
import shutil
import struct
import subprocess
import zipfile
from pathlib import Path

import pytest

from cosim.cli import main
from fmus import build, bundled, windows
from fmus.build import build_fmu, fmi_headers

DECAY = Path(__file__).parents[2] / "fmus" / "models" / "Decay"
needs_mingw = pytest.mark.skipif(windows.compiler() is None,
                                 reason=f"{windows.COMPILER} is not installed")


def pe_header(data: bytes) -> tuple[int, int]:
    """(machine, characteristics) of a PE image."""
    assert data[:2] == b"MZ"
    offset = struct.unpack_from("<I", data, 0x3C)[0]
    assert data[offset:offset + 4] == b"PE\0\0"
    machine, = struct.unpack_from("<H", data, offset + 4)
    characteristics, = struct.unpack_from("<H", data, offset + 22)
    return machine, characteristics


def objdump(dll: Path) -> str:
    tool = shutil.which("x86_64-w64-mingw32-objdump")
    if tool is None:
        pytest.skip("x86_64-w64-mingw32-objdump is not installed")
    return subprocess.run([tool, "-p", str(dll)], capture_output=True, text=True,
                          check=True).stdout


@needs_mingw
@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_exported_fmus_carry_a_windows_dll_with_every_fmi_function(version, exported,
                                                                    tmp_path):
    e = exported("controller1", version)
    header = "fmi2Functions.h" if version == "2.0" else "fmi3Functions.h"
    wanted = set(re.findall(r"^\s*FMI[23]_Export\s+\w+TYPE\s+(\w+);",
                            (fmi_headers() / header).read_text(), flags=re.M))
    for fmu, name in ((e.controller, "controller"), (e.plant, "Planar2R")):
        with zipfile.ZipFile(fmu) as archive:
            data = archive.read(f"binaries/{windows.folder(version)}/{name}.dll")
        machine, characteristics = pe_header(data)
        assert machine == 0x8664 and characteristics & 0x2000       # x86-64, a DLL
        dll = tmp_path / f"{name}-{version}.dll"
        dll.write_bytes(data)
        table = objdump(dll)
        exported_names = set(re.findall(r"^\s*\[\s*\d+\]\s+(fmi[23]\w+)$", table, flags=re.M))
        assert len(wanted) > 40 and exported_names == wanted
        assert sorted(re.findall(r"DLL Name: (\S+)", table)) == ["KERNEL32.dll", "msvcrt.dll"]


@needs_mingw
def test_the_dll_is_rebuilt_from_the_sources_to_the_same_bytes(exported, tmp_path):
    fmu = exported("controller1", "3.0").controller
    folder = tmp_path / "empty"
    folder.mkdir()
    with zipfile.ZipFile(fmu) as archive:
        for name in archive.namelist():
            if name.startswith("sources/"):
                (folder / name.removeprefix("sources/")).write_bytes(archive.read(name))
        shipped = archive.read("binaries/x86_64-windows/controller.dll")
    files = sorted(p.name for p in folder.glob("*.c"))
    subprocess.run([windows.compiler(), *windows.FLAGS, "-I.", "-I", str(fmi_headers()),
                    *files, "-o", "../controller.dll"], cwd=folder, check=True,
                   capture_output=True, timeout=300)
    assert (tmp_path / "controller.dll").read_bytes() == shipped


@needs_mingw
def test_a_dll_only_when_asked(bundled_fmus, tmp_path):
    with zipfile.ZipFile(bundled_fmus["2.0"]) as archive:        # the runs' build: native
        assert not any(n.startswith("binaries/win64/") for n in archive.namelist())
    fmu = build_fmu(bundled.bundled_model_dir(), tmp_path, "2.0", windows_binary=True)
    with zipfile.ZipFile(fmu) as archive:
        assert "binaries/win64/Planar2R.dll" in archive.namelist()
        page = archive.read("documentation/index.html").decode()
    assert "binaries/win64/Planar2R.dll</code>, Windows x86-64" in page


def test_without_the_cross_compiler_the_build_says_so_and_goes_on(monkeypatch, tmp_path,
                                                                   capsys):
    monkeypatch.setattr(windows, "COMPILER", "no-such-x86_64-w64-mingw32-gcc")
    fmu = build_fmu(DECAY, tmp_path / "decay", "2.0", windows_binary=True)
    with zipfile.ZipFile(fmu) as archive:
        assert not any(n.startswith("binaries/win64") for n in archive.namelist())
        page = archive.read("documentation/index.html").decode()
    assert "No Windows binary: the MinGW-w64 cross-compiler (no-such-x86_64-w64-mingw32-gcc)" \
           " was not installed" in page
    assert main(["build-fmus", "--out", str(tmp_path / "bundled"), "--force"]) == 0
    out, err = capsys.readouterr()
    assert err == ("note: no Windows binaries: the MinGW-w64 cross-compiler "
                   "no-such-x86_64-w64-mingw32-gcc is not installed (`apt-get install "
                   "gcc-mingw-w64-x86-64-win32`); each FMU's sources/ builds one\n")
    assert len(out.split()) == 2


@needs_mingw
def test_a_cross_compiler_error_is_reported_with_its_message(tmp_path, monkeypatch):
    model = tmp_path / "Model"
    shutil.copytree(bundled.bundled_model_dir(), model)
    with open(model / "model.c", "a") as f:
        f.write("\n#ifdef _WIN32\nstatic int wrong_on_windows = undeclared_on_windows;\n#endif\n")
    build_fmu(model, tmp_path / "native", "2.0")                     # Linux: fine
    from robocosim.errors import BuildError
    with pytest.raises(BuildError, match="(?s)cross-compiling Planar2R.dll for Windows "
                                         "failed.*undeclared_on_windows"):
        build_fmu(model, tmp_path / "both", "2.0", windows_binary=True)
    assert not (tmp_path / "both" / "Planar2R.fmu").exists()
