"""docs/examples/fmpy_loop.py, the plain fmpy loop of the step contract, reproduces the
scenario: the same bits as robocosim's own run of it."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np

EXAMPLE = Path(__file__).resolve().parents[3] / "docs" / "examples" / "fmpy_loop.py"


def load_example():
    spec = importlib.util.spec_from_file_location("fmpy_loop", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_example_is_short():
    code = [line for line in EXAMPLE.read_text().splitlines()
            if line.strip() and not line.strip().startswith(("#", '"""', "import", "from"))]
    assert len(code) <= 30


def test_the_fmpy_loop_reproduces_robocosims_run(exported, master_runs):
    rows = np.array(load_example().run(str(exported("controller1").controller.parent)))
    own = master_runs("controller1").timeseries()
    assert rows.shape == (len(own), 11)
    want = own[["t", "q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2", "tau1", "tau2"]]
    np.testing.assert_array_equal(rows, want.to_numpy())


def test_the_example_runs_as_a_script(exported):
    folder = exported("controller1").controller.parent
    out = subprocess.run([sys.executable, str(EXAMPLE), str(folder)], capture_output=True,
                         text=True, timeout=120, check=True).stdout
    assert out.startswith("t = 10 s: x = (")
