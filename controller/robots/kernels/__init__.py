"""The kernels of derived robots, compiled with numba: the readable reference.

Every function takes a :class:`~controller.robots.data.RobotData` first. robocosim itself runs
their C twins (:mod:`controller.native`), equal to the bit; these are what a reader learns the
algorithms from, what a user's own numba law calls, and what the tests hold the C against.
"""

from controller.robots.kernels.dynamics import Y_d, coriolis, gravity, inertia, regressor
from controller.robots.kernels.kinematics import (
    Y_k, fkine, jacobian, jacobian_dot, orientation, poses,
)
from controller.robots.kernels.plant import (
    bias, body_parameters, mass_matrix, mu_values, quaternion, rnea, sensor,
)

__all__ = ["fkine", "orientation", "jacobian", "jacobian_dot", "Y_k", "Y_d", "inertia",
           "coriolis", "gravity", "regressor", "poses", "rnea", "mass_matrix", "bias",
           "body_parameters", "mu_values", "quaternion", "sensor"]
