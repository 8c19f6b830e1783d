"""Robot descriptions: a URDF or a robot TOML, read into one checked :class:`Chain`.

``read(path, overrides)`` reads a ``.urdf`` file, or a robot TOML that names a URDF (plus
options) or holds the chain inline; ``overrides`` (the ``robot derive`` flags) take the place
of the file's options. Every malformed input raises
:class:`~robocosim.errors.DescriptionError` with one line naming the element.
:func:`~.resolved.to_toml` writes the resolved form back.
"""

from __future__ import annotations

from pathlib import Path

from controller.robots.description import robot_toml, tree, urdf
from controller.robots.description.keys import BASIS, JOINT, LINK, TOP, fail
from controller.robots.description.model import (
    Basis, Chain, Inertial, Joint, Link, Parameter,
)
from controller.robots.description.raw import Options
from controller.robots.description.resolved import as_table, to_toml

__all__ = ["read", "Chain", "Joint", "Link", "Inertial", "Parameter", "Basis", "Options",
           "TOP", "JOINT", "LINK", "BASIS", "to_toml", "as_table", "fail"]


def read(path: Path | str, overrides: Options | None = None) -> Chain:
    """The checked chain of the description at ``path`` with ``overrides`` applied."""
    path = Path(path)
    overrides = overrides or Options()
    if path.suffix.lower() == ".urdf":
        name, links, joints = urdf.read(path)
        return tree.build(str(path), name, links, joints, overrides, inline=False)
    if path.suffix.lower() != ".toml":
        fail(str(path), "file", "expected a .urdf file or a robot .toml file")
    data = robot_toml.load(path)
    options = robot_toml.options(str(path), data).merged(overrides)
    if "urdf" in data:
        if not isinstance(data["urdf"], str):
            fail(str(path), "urdf", f"expected a path, got {data['urdf']!r}")
        target = (path.parent / data["urdf"]).resolve()
        name, links, joints = urdf.read(target)
        return tree.build(str(path), options.name or name, links, joints, options,
                          inline=False)
    if "joint" not in data:
        fail(str(path), "joint", "expected urdf = \"...\" or an inline chain ([[joint]])")
    links, joints = robot_toml.inline_chain(str(path), data)
    return tree.build(str(path), options.name or path.stem, links, joints, options,
                      inline=True)
