"""Which recorded connectors of a system play the parts of robocosim's run: the controller's
measurement y, reference r, command u, estimates theta and diagnostics.

A component is a robocosim controller when its inputs are q1..qn, qd1..qn, x1..xn, xd1..xn
and its outputs hold dx1..dxn and a command (tau1..taun or qd1_cmd..qdn_cmd), as the
exported controller FMU has. y is what feeds its inputs (the plant's outputs, or a sensor
model's in between); the rest are its own outputs (or, for a reference given as an input,
what feeds it). The map lets the metrics and the report read an SSP run like any run.
"""

from __future__ import annotations

from dataclasses import dataclass

from cosim.ssp.check import BoundSystem

__all__ = ["Roles", "find_roles"]


@dataclass(frozen=True)
class Roles:
    """The controller component and role name -> recorded column (``component.connector``).

    Role names are those of robocosim's time series: q1, qd1, x1, xd1, x_d1, xd_d1, xdd_d1,
    tau1 or qd_cmd1, ahat_d1, ahat_k1, dx1, dxd1, s1, det_J_hat, projected.
    """

    controller: str
    n: int
    torque: bool
    columns: dict[str, str | None]
    #: role -> (factor, offset) of the connection that feeds it, where it has one: the
    #: controller sees factor * column + offset (SI) where the column is in the FMU's units
    transforms: dict[str, tuple[float, float]]

    def indexed(self, prefix: str) -> list[str]:
        out, i = [], 1
        while f"{prefix}{i}" in self.columns:
            out.append(f"{prefix}{i}")
            i += 1
        return out


def _n_joints(inputs: set[str]) -> int:
    n = 0
    while f"q{n + 1}" in inputs:
        n += 1
    return n


def _is_controller(inputs: set[str], outputs: set[str], n: int) -> bool:
    measured = {f"{s}{i}" for s in ("q", "qd", "x", "xd") for i in range(1, n + 1)}
    command = ({f"tau{i}" for i in range(1, n + 1)} <= outputs
               or {f"qd{i}_cmd" for i in range(1, n + 1)} <= outputs)
    return n > 0 and measured <= inputs and command and f"dx{n}" in outputs


def find_roles(bound: BoundSystem) -> Roles | None:
    """The roles of the first robocosim controller of the system; None if it has none."""
    feeds = {link.connection.end: ".".join(link.connection.start) for link in bound.links}
    for name, b in bound.components.items():
        inputs = {c.name for c in b.component.connectors if c.kind == "input"}
        outputs = {c.name for c in b.component.connectors if c.kind == "output"}
        n = _n_joints(inputs)
        if _is_controller(inputs, outputs, n):
            transforms = {link.connection.end[1]: (link.factor, link.offset)
                          for link in bound.links if link.connection.end[0] == name
                          and (link.factor, link.offset) != (1.0, 0.0)}
            return _roles(name, n, outputs, feeds, transforms)
    return None


def _roles(name: str, n: int, outputs, feeds, transforms) -> Roles:
    torque = f"tau{n}" in outputs
    idx = range(1, n + 1)

    def own(connector):
        return f"{name}.{connector}" if connector in outputs else None

    cols: dict[str, str | None] = {}
    for sig in ("q", "qd", "x", "xd"):
        cols.update({f"{sig}{i}": feeds.get((name, f"{sig}{i}")) for i in idx})
    for sig in ("x_d", "xd_d", "xdd_d"):
        cols.update({f"{sig}{i}": own(f"{sig}{i}") or feeds.get((name, f"{sig}{i}"))
                     for i in idx})
    cols.update({f"tau{i}" if torque else f"qd_cmd{i}": own(f"tau{i}" if torque
                                                             else f"qd{i}_cmd") for i in idx})
    for prefix in ("ahat_d", "ahat_k"):
        i = 1
        while f"{prefix}{i}" in outputs:
            cols[f"{prefix}{i}"] = own(f"{prefix}{i}")
            i += 1
    for sig in ("dx", "dxd", "s"):
        cols.update({f"{sig}{i}": own(f"{sig}{i}") for i in idx})
    cols.update({"det_J_hat": own("det_J_hat"), "projected": own("projected")})
    return Roles(name, n, torque, cols, {k: v for k, v in transforms.items() if k in cols})
