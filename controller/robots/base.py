"""The robot model the rest of robocosim works with.

A :class:`RobotModel` is a derived robot (:mod:`controller.robots.derive`): its names, its
:class:`~controller.robots.data.RobotData` (what the kernels run on, and what a law's
parameters carry as ``robot``), and the map from physical parameters to the true
(a_d, a_k). Its kernel methods (fkine, jacobian, ..., paper Sec. II) run the compiled C
kernels (:mod:`controller.native`); the numba kernels of :mod:`controller.robots.kernels`
are the reference they are held equal to, and what a user's own numba law calls.

Shapes, with n joints, m task components (m_pos positions, then 3 orientation rows when the
task has them), p_k kinematic and p_d dynamic parameters: q, qd, xi, z, zd: (n,); a_k:
(p_k,); a_d: (p_d,); f: (m_pos,); J, dJ/dt: (m, n); M, C: (n, n); g: (n,); Y_k: (m, p_k)
(orientation rows 0); Y_d: (n, p_d). SI units: rad, rad/s, m, kg, N.m (N for a slide).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from controller.robots.data import RobotData
from controller.robots.physical import ParameterMap


@dataclass(frozen=True)
class RobotModel:
    """A derived robot.

    Parameters
    ----------
    name : str
        Its name (the description's).
    data : RobotData
        The tables its kernels run on.
    joint_names, task_names, ak_names, ad_names : tuple of str
        Names of the q, x, a_k and a_d components, for reports and scenario keys.
    physical_defaults : mapping
        The description's physical parameters (SI), in their order.
    pmap : ParameterMap
        physical -> (a_d, a_k).
    folder : str, optional
        The derived folder (description.toml, model.toml).
    joint_kinds : tuple of str
        "revolute" (continuous joints included) or "prismatic" for each joint.
    joint_limits : tuple of (lower, upper)
        Each joint's range (rad or m; -inf, inf where the description gives none).
    """

    name: str
    data: RobotData = field(repr=False)
    joint_names: tuple[str, ...]
    task_names: tuple[str, ...]
    ak_names: tuple[str, ...]
    ad_names: tuple[str, ...]
    physical_defaults: Mapping[str, float] = field(repr=False)
    pmap: ParameterMap = field(repr=False)
    folder: str | None = None
    joint_kinds: tuple[str, ...] = ()
    joint_limits: tuple[tuple[float, float], ...] = ()

    def joint_kind(self, i: int) -> str:
        return self.joint_kinds[i] if self.joint_kinds else "revolute"

    @property
    def token(self) -> RobotData:
        """What a law's parameters carry as ``robot``: the data."""
        return self.data

    @property
    def n(self) -> int:
        return len(self.joint_names)

    @property
    def m(self) -> int:
        """Task components: positions, then 3 orientation rows."""
        return len(self.task_names)

    @property
    def m_pos(self) -> int:
        return self.data.m_pos

    @property
    def orientation(self) -> bool:
        return bool(self.data.orient)

    @property
    def nx(self) -> int:
        """Entries of x as the task-space sensor gives it: positions, then a unit quaternion
        (w, x, y, z) when the task has an orientation."""
        return self.m_pos + 4 * self.data.orient

    @property
    def n_ak(self) -> int:
        return len(self.ak_names)

    @property
    def n_ad(self) -> int:
        return len(self.ad_names)

    @property
    def redundant(self) -> bool:
        return self.m < self.n

    def physical_vector(self, physical: Mapping[str, float] | None = None) -> np.ndarray:
        unknown = set(physical or {}) - set(self.physical_defaults)
        if unknown:
            raise KeyError(
                f"robot {self.name!r} has no physical parameter {sorted(unknown)}; "
                f"expected some of {sorted(self.physical_defaults)}"
            )
        values = {**self.physical_defaults, **(physical or {})}
        return np.array([float(values[k]) for k in self.physical_defaults])

    def true_parameters(self, physical: Mapping[str, float] | None = None):
        """(a_d, a_k) for ``physical`` (defaults where a key is missing)."""
        return self.pmap(self.data, self.physical_vector(physical))

    def parameters(self, physical: Mapping[str, float]):
        """(a_d, a_k) for the full mapping ``physical`` (every key of the defaults)."""
        return self.true_parameters(physical)

    # -- kernels -----------------------------------------------------------------------

    @property
    def kernels(self):
        """The compiled kernels of this robot (:mod:`controller.robots.backend`)."""
        from controller.robots.backend import kernels_for

        return kernels_for(self.data)

    def fkine(self, q, a_k) -> np.ndarray:
        return self.kernels.fkine(q, a_k)

    def rotation(self, q) -> np.ndarray:
        """The tip's rotation matrix in the base frame."""
        return self.kernels.orientation(q)

    def jacobian(self, q, a_k) -> np.ndarray:
        return self.kernels.jacobian(q, a_k)

    def jacobian_dot(self, q, qd, a_k) -> np.ndarray:
        return self.kernels.jacobian_dot(q, qd, a_k)

    def Y_k(self, q, xi) -> np.ndarray:
        return self.kernels.Y_k(q, xi)

    def Y_d(self, q, qd, z, zd) -> np.ndarray:
        return self.kernels.Y_d(q, qd, z, zd)

    def inertia(self, q, a_d) -> np.ndarray:
        return self.kernels.inertia(q, a_d)

    def coriolis(self, q, qd, a_d) -> np.ndarray:
        return self.kernels.coriolis(q, qd, a_d)

    def gravity(self, q, a_d) -> np.ndarray:
        return self.kernels.gravity(q, a_d)
