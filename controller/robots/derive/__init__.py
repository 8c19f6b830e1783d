"""Deriving a robot model from its description (paper Sec. II): structure and base sets."""

from controller.robots.derive.derivation import derive
from controller.robots.derive.model import DerivedModel, Entry

__all__ = ["derive", "DerivedModel", "Entry"]
