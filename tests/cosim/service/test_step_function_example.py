"""docs/examples/step_function.py: the controller stepped from a user's own loop, in at most
20 lines, gives the paper run's error (the plant is the Python twin, equal to the FMU to
rounding)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[3] / "docs" / "examples" / "step_function.py"


def test_the_example_is_twenty_lines():
    text = EXAMPLE.read_text()
    body = text.split('"""', 2)[2]
    code = [line for line in body.splitlines() if line.strip()
            and not line.strip().startswith("#")]
    assert len(code) <= 20


def test_the_example_runs_as_a_script_and_gives_the_runs_error(reference_runs):
    out = subprocess.run([sys.executable, str(EXAMPLE)], capture_output=True, text=True,
                         timeout=180, check=True).stdout.strip().splitlines()
    want = reference_runs("controller1").metrics["max_err_m"]
    assert out[-1] == f"max error {1e3 * want:.3f} mm" == "max error 9.507 mm"
    assert out[0].startswith("steps 2001, final estimates [")
