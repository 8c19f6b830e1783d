"""robocosim's C library: the twins of the numba kernels of :mod:`controller.robots.kernels`
and :mod:`controller.laws.kernels` and of the master's cycle, equal to the bit, compiled once
(:mod:`.build`) and called through ctypes (:mod:`.library`,
:class:`~controller.native.robot.NativeRobot`, :mod:`.laws`, :mod:`.cycle`). Nothing here
imports numba.

- ``c/``: the C sources; ``c/robot.h`` is the robots' API (the ``rc_robot`` struct and one
  function per kernel), ``c/laws.h`` the laws' (``rc_law``, one function per law) and
  ``c/cycle.h`` the master's cycle and the compiled loop's block of steps on an FMU.
- :mod:`.build`: compiling the library into the cache, and finding it again.
- :mod:`.library`: loading it once per process, the struct and the functions' C types.
- :mod:`.robotdata`: the checked struct of a RobotData.
- :mod:`.robot`: :class:`NativeRobot`, the kernels as methods returning numpy arrays.
- :mod:`.laws`: ``law_step``, the laws on a law's parameters (converted once, cached).
- :mod:`.cycle`: the master's cycle and the block of closed-loop steps (``NativeCycle``).
"""

from controller.native.robot import NativeInputError, NativeRobot, quaternion
from controller.native.robotdata import RobotDataError

__all__ = ["NativeRobot", "NativeInputError", "RobotDataError", "quaternion"]
