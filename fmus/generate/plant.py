"""The plant FMU's model folder of a derived robot: config.h, model.c, variables.toml.

The plant is M(q) qdd + C(q, qd) qd + g(q) = tau - diag(damping) qd with the robot's true
parameters (``robot_parameters`` of its C library on the physical parameters). Its
interface generalises the bundled plant's to n joints and m task components: inputs tau1..n
and qd1_cmd..qdn_cmd; outputs q1..n, qd1..n, x1..m = f(q) and xd1..m = J(q) qd; parameters:
every physical parameter of the description by its name, damping1..n (viscous friction the
controller does not model), q1_start.., qd1_start.., input_mode (0 torque, 1 the FMU's own
joint-velocity servo: tau = M(q) [servo_kv (qd_cmd - qd) + servo_ki integral(qd_cmd - qd)]
+ C(q, qd) qd + g(q)), servo_kv, servo_ki and solver_step (the fixed RK4 step inside doStep).
Masses must be > 0 (checked on every set) and each inertia tensor positive definite (checked
when initialisation ends); a refused value is an error status and a logged message.
"""

from __future__ import annotations

import tomli_w

from controller.robots.derive.model import DerivedModel
from controller.robots.description import fail
from controller.robots.description.model import INERTIA_ENTRIES
from fmus.generate.clib import RESERVED

UNITS = {"N.m": {"kg": 1, "m": 2, "s": -2}, "N": {"kg": 1, "m": 1, "s": -2},
         "rad": {"rad": 1}, "rad/s": {"rad": 1, "s": -1}, "rad/s2": {"rad": 1, "s": -2},
         "m": {"m": 1}, "m/s": {"m": 1, "s": -1}, "m/s2": {"m": 1, "s": -2},
         "kg": {"kg": 1}, "kg.m2": {"kg": 1, "m": 2},
         "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1}, "N.s/m": {"kg": 1, "s": -1},
         "1/s": {"s": -1}, "1/s2": {"s": -2}, "s": {"s": 1}, "1": {}}
_JOINT_UNITS = {  # q, qd, qdd, tau, damping
    "revolute": ("rad", "rad/s", "rad/s2", "N.m", "N.m.s/rad"),
    "prismatic": ("m", "m/s", "m/s2", "N", "N.s/m"),
}


def _kinds(model: DerivedModel) -> list[str]:
    return ["prismatic" if c.p is not None else "revolute" for c in model.coords.items]


def _var(name, causality, unit, description, start=None, **extra) -> dict:
    row = {"name": name, "causality": causality, "description": description}
    if unit is not None:
        row["unit"] = unit
    if start is not None:
        row["start"] = start
    return {**row, **extra}


def _interface(model: DerivedModel, start_q) -> tuple[list[dict], list[dict], list[dict]]:
    n, m = model.n, len(model.X[0])
    units = [_JOINT_UNITS[k] for k in _kinds(model)]
    comps = model.chain.task_names
    inputs = [_var(f"tau{i + 1}", "input", units[i][3], f"Joint force or torque {i + 1} "
                   "(torque mode, input_mode = 0)", 0.0) for i in range(n)]
    inputs += [_var(f"qd{i + 1}_cmd", "input", units[i][1], f"Joint velocity command {i + 1} "
                    "(velocity-servo mode, input_mode = 1)", 0.0) for i in range(n)]
    # outputs depend on the state only, never directly on an input (no direct feedthrough)
    qs, qds = [f"q{i + 1}" for i in range(n)], [f"qd{i + 1}" for i in range(n)]
    outputs = [_var(f"q{i + 1}", "output", units[i][0], f"Joint position {i + 1} "
                    f"({model.chain.active[i]})", depends_on=[qs[i]]) for i in range(n)]
    outputs += [_var(f"qd{i + 1}", "output", units[i][1], f"Joint velocity {i + 1}",
                     derivative_of=f"q{i + 1}", depends_on=[qds[i]]) for i in range(n)]
    outputs += [_var(f"x{i + 1}", "output", "m", f"Tip position, {comps[i]} component, seen "
                     "by the task-space sensor", depends_on=qs) for i in range(m)]
    outputs += [_var(f"xd{i + 1}", "output", "m/s", f"Tip velocity, {comps[i]} component, "
                     "seen by the task-space sensor", depends_on=qs + qds) for i in range(m)]
    params = [_var(f"damping{i + 1}", "parameter", units[i][4], f"Viscous friction of joint "
                   f"{i + 1} (unmodelled by the controller)", 0.0, min=0.0) for i in range(n)]
    params += [_var(f"q{i + 1}_start", "parameter", units[i][0], f"Initial joint position "
                    f"{i + 1}", float(start_q[i])) for i in range(n)]
    params += [_var(f"qd{i + 1}_start", "parameter", units[i][1], f"Initial joint velocity "
                    f"{i + 1}", 0.0) for i in range(n)]
    params += [
        _var("input_mode", "parameter", None, "0: torque inputs tau1.."
             f"{n}; 1: joint-velocity servo on qd1_cmd..qd{n}_cmd", 0, type="Int32", min=0,
             max=1),
        _var("servo_kv", "parameter", "1/s", "Bandwidth of the joint-velocity servo "
             "(input_mode = 1)", 200.0, min=0.0),
        _var("servo_ki", "parameter", "1/s2", "Integral gain of the joint-velocity servo "
             "(input_mode = 1)", 0.0, min=0.0),
        _var("solver_step", "parameter", "s", "Fixed RK4 step inside doStep; communication "
             "steps must be integer multiples", 0.001, positive=True),
    ]
    return inputs, outputs, params


def _physical(model: DerivedModel) -> list[dict]:
    rows = []
    for p in model.chain.parameters:
        extra = {"positive": True} if p.kind in ("mass", "scale") else {}
        rows.append(_var(p.name, "parameter", p.unit, f"{p.kind}: {p.where}", p.value,
                         **extra))
    return rows


def _locals(model: DerivedModel) -> list[dict]:
    n, units = model.n, [_JOINT_UNITS[k] for k in _kinds(model)]
    rows = [_var(f"der(qd{i + 1})", "local", units[i][2], f"Joint acceleration {i + 1}",
                 derivative_of=f"qd{i + 1}") for i in range(n)]
    rows += [_var(f"servo_integral{i + 1}", "local", units[i][0], f"Integral of "
                  f"qd{i + 1}_cmd - qd{i + 1} (velocity-servo mode; stays 0 in torque mode)")
             for i in range(n)]
    rows += [_var(f"der(servo_integral{i + 1})", "local", units[i][1], f"Velocity error "
                  f"qd{i + 1}_cmd - qd{i + 1} in velocity-servo mode, 0 in torque mode",
                  derivative_of=f"servo_integral{i + 1}") for i in range(n)]
    return rows


def variable_rows(model: DerivedModel, start_q=None) -> list[dict]:
    """Every variable of the plant, in value-reference order."""
    start_q = start_q if start_q is not None else [0.0] * model.n
    inputs, outputs, params = _interface(model, start_q)
    taken = {r["name"] for r in inputs + outputs + params} | {"time"}
    for p in model.chain.parameters:
        if p.name in taken or p.name in RESERVED:
            fail(model.chain.source, f"parameter {p.name}", "its name is also a variable of "
                 "the plant FMU's interface or a C keyword; expected another name")
    return inputs + outputs + _physical(model) + params + _locals(model)


def _value(v) -> str:
    """A TOML value on one line (lists inline, as the hand-written tables have them)."""
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, (bool, str)) or v is None:
        return tomli_w.dumps({"v": v})[4:].strip()
    return repr(v)


def variables_toml(model: DerivedModel, identifier: str, digest: str, start_q=None) -> str:
    rows = variable_rows(model, start_q)
    used = {r["unit"] for r in rows if "unit" in r}
    lines = [f"# Generated by robocosim from the description of {model.name} (digest {digest}); "
             f"do not edit.", f"# The variables of the plant FMU {identifier} (keys: "
             "fmus/variables.py).", "", "[model]",
             f"description = {_value(f'The plant of {model.name}: {model.n} joints, the tip seen by a task-space sensor, fixed-step RK4')}",
             "start_time = 0.0", "stop_time = 10.0", "step_size = 0.005", "", "[units]"]
    lines += [f"{_value(u)} = {{ {', '.join(f'{k} = {e}' for k, e in UNITS[u].items())} }}"
              for u in UNITS if u in used]
    for row in rows:
        lines += ["", "[[variable]]"] + [f"{k} = {_value(v)}" for k, v in row.items()]
    return "\n".join(lines) + "\n"


def config_h(model: DerivedModel, identifier: str, ident: str, digest: str) -> str:
    n, m = model.n, len(model.X[0])
    joint = lambda fmt: ", ".join(fmt.format(i + 1) for i in range(n))  # noqa: E731
    task = lambda fmt: ", ".join(fmt.format(i + 1) for i in range(m))  # noqa: E731
    physical = ", ".join(p.name for p in model.chain.parameters)
    return f"""/* Generated by robocosim from the description of {model.name} (digest {digest}); do not edit. */
/* {identifier}: the plant of the derived robot {model.name} (fmus/generate/plant.py). */
#ifndef CONFIG_H
#define CONFIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* generated from variables.toml: INSTANTIATION_TOKEN, the ValueReference enum, MODEL_VARIABLES
 * and MODEL_STATES */
#include "modelDescription.h"
#include "{ident}.h"

#define MODEL_IDENTIFIER {identifier}
#define CO_SIMULATION
#define MODEL_EXCHANGE

/* The fixed RK4 step inside doStep (s): a parameter of this model. */
#define SOLVER_STEP(m) ((m)->solver_step)
/* Each inertia tensor must be positive definite (model.c). */
#define CHECK_PARAMETERS checkParameters

typedef struct {{
    /* inputs */
    double {joint("tau{}")}, {joint("qd{}_cmd")};
    /* outputs: the joint state (also continuous states) and the tip */
    double {joint("q{}")}, {joint("qd{}")}, {task("x{}")}, {task("xd{}")};
    /* parameters: physical, then friction, initial state, servo, solver */
    double {physical};
    double {joint("damping{}")};
    double {joint("q{}_start")}, {joint("qd{}_start")};
    int32_t input_mode;
    double servo_kv, servo_ki, solver_step;
    /* locals: the other continuous states and the derivatives that are not states */
    double {joint("der_qd{}")};
    double {joint("servo_integral{}")}, {joint("der_servo_integral{}")};
    /* not variables: set by initialize() from the parameters */
    double a_d[ROBOT_ND];
    double a_k[ROBOT_NK];
}} ModelData;

bool checkParameters(const ModelData *m, char *message, size_t size);

#endif
"""


def inertia_slots(model: DerivedModel) -> list[tuple[str, list[str]]]:
    """(link, the six C expressions of its inertia entries) of every moving body (only
    moving links keep their inertial in a chain)."""
    return [(link.name, [f"m->{s}" if s else "0.0" for s in link.inertial.inertia])
            for link in model.chain.links if link.inertial is not None]


__all__ = ["variables_toml", "config_h", "variable_rows", "inertia_slots", "INERTIA_ENTRIES"]
