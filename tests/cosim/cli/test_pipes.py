"""A reader that goes away (robocosim inspect FMU | head) ends the command without a
traceback."""

from __future__ import annotations

import subprocess
import sys


def test_a_closed_pipe_ends_inspect_quietly(bundled_fmus):
    child = subprocess.Popen([sys.executable, "-c", "from cosim.cli import entrypoint; "
                              "entrypoint()", "inspect", str(bundled_fmus["2.0"])],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    child.stdout.close()              # before the child has written anything
    err = child.stderr.read().decode()
    assert child.wait(timeout=120) == 1
    assert "Traceback" not in err and err == ""
