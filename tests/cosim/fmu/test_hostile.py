"""Hostile FMUs (tests/cosim/fmu/hostile.py) are refused before anything is extracted or
loaded, with one line saying what was wrong and what the limit is: by inspect, check and
run alike. No entity is resolved and nothing is fetched."""

from __future__ import annotations

import socket
import tempfile
import zipfile

import pytest

from cosim import fmu
from cosim.cli import main
from cosim.fmu.archive import extract
from robocosim.errors import FmuOpenError
from tests.cosim.fmu import hostile
from tests.cosim.fmu.hostile import SECRET

REFUSALS = {
    "laughs": r"modelDescription.xml has a DOCTYPE \(fmiModelDescription\); expected none: "
              r"robocosim refuses DTDs, so that no entity is expanded and nothing is fetched",
    "xxe": r"modelDescription.xml has a DOCTYPE \(fmiModelDescription\); expected none",
    "remote_dtd": r"modelDescription.xml has a DOCTYPE \(fmiModelDescription, system "
                  r"'http://127.0.0.1:9/'\); expected none",
    "million": r"modelDescription.xml is \d+ bytes uncompressed; the limit is 33554432 bytes "
               r"\(32 MiB\)",
    "crowded": r"modelDescription.xml declares more than 100000 model variables; the limit is "
               r"100000",
    "bomb": r"archive member 'resources/zeros.bin' declares 2147483648 bytes from \d+ "
            r"compressed \(ratio \d+\); the limit is 100 for members over 8388608 bytes: "
            r"refusing it as a zip bomb",
    "spread": r"the archive's members declare {declared} bytes uncompressed in all; the limit "
              r"is 1073741824 bytes \(1 GiB\)",
    "liar": r"archive member 'resources/liar.bin' expands beyond its declared size of 1048576 "
            r"bytes; refusing it",
    "entries": r"the archive has {entries} entries; the limit is 10000",
}


def refusal(name: str, hostile_fmus) -> str:
    """The expected message of ``name``, with the archive's own declared total and number
    of entries (the honest FMU's and 10,001 more) filled in."""
    with zipfile.ZipFile(hostile_fmus[name]) as archive:
        declared = sum(i.file_size for i in archive.infolist())
        entries = len(archive.infolist())
    assert name != "entries" or entries > 10_001
    return REFUSALS[name].replace("{declared}", str(declared)).replace("{entries}",
                                                                        str(entries))


@pytest.mark.parametrize("name", sorted(REFUSALS))
def test_a_hostile_fmu_is_refused_when_its_description_is_read(name, hostile_fmus):
    with pytest.raises(FmuOpenError, match=rf"^{name}.fmu: {refusal(name, hostile_fmus)}") \
            as caught:
        fmu.read_info(hostile_fmus[name])
    assert "\n" not in str(caught.value) and SECRET not in str(caught.value)


@pytest.mark.parametrize("name", sorted(REFUSALS))
def test_inspect_check_and_run_refuse_it_in_one_line(name, hostile_fmus, tmp_path, capsys):
    path = str(hostile_fmus[name])
    assert main(["inspect", path]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and err.startswith(f"error: {name}.fmu: ")
    assert main(["check", path]) == 1
    report = capsys.readouterr().out
    assert report.startswith("result") and "FAIL    archive" in report
    assert "skip    instantiate and initialise" in report
    assert main(["run", "controller1", "--plant", path, "--out", str(tmp_path / "run")]) == 2
    out, err = capsys.readouterr()
    assert err.count("\n") == 1 and err.startswith(f"error: {name}.fmu: ")
    assert not (tmp_path / "run").exists()
    for text in (out, err, report):
        assert SECRET not in text


@pytest.mark.parametrize("name", ["bomb", "liar", "spread"])
def test_extraction_refuses_the_archive_and_leaves_nothing(name, hostile_fmus, bundled_fmus,
                                                           tmp_path, monkeypatch):
    info = fmu.read_info(bundled_fmus["2.0"])
    swapped = tmp_path / "Planar2R.fmu"        # the file changed after it was read
    swapped.write_bytes(hostile_fmus[name].read_bytes())
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    with pytest.raises(FmuOpenError, match=refusal(name, hostile_fmus)):
        extract(type(info)(**{**info.__dict__, "path": swapped}))
    assert list(scratch.iterdir()) == []


def test_a_doctype_at_a_listening_address_is_never_fetched(bundled_fmus, tmp_path):
    with socket.socket() as listener:
        listener.bind(("127.0.0.1", 0))
        listener.listen(1)
        listener.settimeout(0.5)
        url = f"http://127.0.0.1:{listener.getsockname()[1]}/"
        xml = hostile.remote_dtd(hostile.model_description(bundled_fmus["2.0"]), url)
        path = hostile.write_zip(tmp_path / "remote.fmu", hostile.members_of(
            bundled_fmus["2.0"], {"modelDescription.xml": xml}))
        with pytest.raises(FmuOpenError, match="has a DOCTYPE"):
            fmu.read_info(path)
        with pytest.raises(socket.timeout):
            listener.accept()
