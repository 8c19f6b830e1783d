"""A process that uses the C kernels never imports numba (checked in a fresh interpreter,
given the robot as plain arrays), and gets the numba reference's bits."""

from __future__ import annotations

import subprocess
import sys

import numpy as np

from controller.robots import kernels
from tests.native.conftest import derived_arm

SCRIPT = """
import sys, types
import numpy as np
from controller.native.robot import NativeRobot

saved = np.load(sys.argv[1])
fields = {k[5:]: saved[k] for k in saved.files if k.startswith("data.")}
data = types.SimpleNamespace(**{k: int(v) if v.ndim == 0 else v for k, v in fields.items()})
robot = NativeRobot(data)
q, qd, a_k = saved["q"], saved["qd"], saved["a_k"]
assert np.array_equal(robot.jacobian(q, a_k), saved["J"]), "jacobian"
assert np.array_equal(robot.Y_d(q, qd, qd, q), saved["Y_d"]), "Y_d"
loaded = sorted(m for m in sys.modules if m.split(".")[0] in ("numba", "llvmlite"))
assert not loaded, loaded
print("ok")
"""


def test_the_c_kernels_run_without_numba(tmp_path):
    arm = derived_arm("rp_arm")
    # derived_arm built the library into the session's cache, which the child inherits
    q, qd = np.array([0.3, 0.8]), np.array([-1.2, 0.4])
    saved = {f"data.{k}": np.asarray(v) for k, v in arm.data._asdict().items()}
    saved.update(q=q, qd=qd, a_k=arm.a_k, J=kernels.jacobian(arm.data, q, arm.a_k),
                 Y_d=kernels.Y_d(arm.data, q, qd, qd, q))
    np.savez(tmp_path / "robot.npz", **saved)
    result = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path / "robot.npz")],
                            capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr
