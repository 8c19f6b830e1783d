"""A law as scenarios see it: its name, equations, command kind, parameters and gains."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from controller.laws import gains


@dataclass(frozen=True)
class LawSpec:
    """A law as scenarios see it.

    Attributes
    ----------
    name : str
        Scenario identifier (``law = "controller1"``).
    title : str
        What the report calls it.
    equations : str
        The paper's equations it implements.
    command : str
        ``"torque"`` (u = tau, N.m) or ``"velocity"`` (u = qd_cmd, rad/s).
    params_type : type
        Its parameters' NamedTuple (:func:`controller.laws.gains.parameters_type`).
    gains : tuple of robocosim.keys.Key
        Its gains, in the order of ``params_type``'s fields after ``robot``.
    adapts_dynamics : bool
        Whether theta's ahat_d part is adapted (False for the kinematic-only schemes).
    """

    name: str
    title: str
    equations: str
    command: str
    params_type: type
    gains: tuple
    adapts_dynamics: bool = True

    @property
    def gain_names(self) -> tuple[str, ...]:
        return tuple(g.name for g in self.gains)

    def parameters(self, model, values: Mapping, fail):
        """The parameters for ``model`` from the gain ``values``; ``fail(gain, message)``
        is called (and must raise) for an unknown, missing or bad gain."""
        return gains.build(self.params_type, self.gains, model, values, fail)

    def make_params(self, model, **values):
        """The parameters for ``model``; ValueError naming a bad gain. Scalars gains mean
        multiples of I."""
        return self.parameters(model, values, gains.raise_value_error)
