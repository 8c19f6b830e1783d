"""An SSP archive is bounded like an FMU's (cosim/fmu/zipsafe.py) before it is extracted:
a zip bomb inside it is refused with the limit, and nothing is extracted."""

from __future__ import annotations

import tempfile

import pytest

from cosim import api
from robocosim.errors import SspError
from tests.cosim.fmu import hostile


@pytest.mark.parametrize("extra, message", [
    (lambda: [hostile.zeros("resources/zeros.bin", 2048)],
     r"archive member 'resources/zeros.bin' declares 2147483648 bytes .* refusing it as a zip "
     r"bomb"),
    (lambda: [hostile.zeros(f"resources/part{i}.bin", 8) for i in range(130)],
     r"the archive's members declare \d+ bytes uncompressed in all; the limit is 1073741824"),
])
def test_a_zip_bomb_in_an_ssp_is_refused_before_extraction(extra, message, exported,
                                                           tmp_path, monkeypatch):
    ssp = hostile.write_zip(tmp_path / "bomb.ssp",
                            hostile.members_of(exported().system) + extra())
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    with pytest.raises(SspError, match=rf"bomb.ssp: {message}"):
        api.run_system(ssp, tmp_path / "run", report=False)
    assert list(scratch.iterdir()) == [] and not (tmp_path / "run").exists()
