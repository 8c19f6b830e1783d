"""Opening FMUs safely: crafted and broken archives are refused before anything is extracted
or loaded; inspect and the static checks read the XML only."""

from __future__ import annotations

import tempfile
import zipfile
from pathlib import Path

import pytest

from cosim import fmu
from cosim.cli import main
from cosim.fmu.archive import extract, remove
from robocosim.errors import FmuOpenError
from tests.cosim.conftest import _rewrite


def test_truncated_archive_is_refused_as_not_a_zip(broken_fmus):
    with pytest.raises(FmuOpenError, match=r"truncated.fmu: not a readable zip archive"):
        fmu.read_info(broken_fmus["truncated"])


def test_archive_entry_climbing_out_is_refused_and_nothing_escapes(broken_fmus, tmp_path):
    with pytest.raises(FmuOpenError, match=r"archive member '../escaped.txt' climbs out of the "
                                           r"archive with '..'; refusing to open it"):
        fmu.read_info(broken_fmus["traversal"])
    assert not (broken_fmus["traversal"].parent.parent / "escaped.txt").exists()


def test_extraction_checks_members_again_and_leaves_no_folder(broken_fmus, bundled_fmus,
                                                              tmp_path, monkeypatch):
    info = fmu.read_info(bundled_fmus["2.0"])
    swapped = tmp_path / "Planar2R.fmu"
    swapped.write_bytes(broken_fmus["traversal"].read_bytes())   # changed after read_info
    changed = type(info)(**{**info.__dict__, "path": swapped})
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    with pytest.raises(FmuOpenError, match=r"'../escaped.txt' climbs out"):
        extract(changed)
    assert list(scratch.iterdir()) == []
    assert not (tmp_path / "escaped.txt").exists()


def test_extracted_folder_is_private(bundled_fmus):
    folder = extract(fmu.read_info(bundled_fmus["2.0"]))
    try:
        assert (folder.stat().st_mode & 0o777) == 0o700
        assert (folder / "modelDescription.xml").is_file()
    finally:
        remove(folder)


def test_run_with_a_broken_archive_exits_2_naming_the_cause(broken_fmus, tmp_path, capsys):
    for name, cause in (("truncated", "not a readable zip archive"),
                        ("traversal", "climbs out of the archive"),
                        ("missing_variable", "maps 'xd2', but missing_variable.fmu has no such "
                                             "variable")):
        code = main(["run", "controller1", "--plant", str(broken_fmus[name]), "--out",
                     str(tmp_path / name)])
        assert code == 2, name
        assert cause in capsys.readouterr().err, name
        assert not (tmp_path / name).exists()


@pytest.fixture
def unloadable(bundled_fmus, tmp_path) -> Path:
    """The bundled FMU with its binary replaced by bytes that no loader accepts."""
    with zipfile.ZipFile(bundled_fmus["2.0"]) as archive:
        binary = next(n for n in archive.namelist() if n.endswith(".so"))
    return _rewrite(bundled_fmus["2.0"], tmp_path / "Planar2R.fmu",
                    {binary: b"this is not a shared library\n"})


def test_inspect_reads_the_xml_without_loading_the_binary(unloadable, capsys):
    assert main(["inspect", str(unloadable)]) == 0
    assert "tool_mass" in capsys.readouterr().out


def test_opening_an_unloadable_binary_is_an_open_error_naming_it(unloadable):
    with pytest.raises(FmuOpenError, match=r"cannot load its binary "
                                           r"'binaries/[^/]+/Planar2R.so' for this platform"):
        fmu.open_plant(fmu.read_info(unloadable), ["tau1"], ["q1"])


def test_failing_to_load_a_binary_leaves_the_working_folder_alone(unloadable, tmp_path,
                                                                  monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(FmuOpenError):
        fmu.open_plant(fmu.read_info(unloadable), ["tau1"], ["q1"])
    assert Path.cwd() == tmp_path
