"""The plant FMU's model folder of a derived robot: variables.toml and config.h.

The plant is M(q) qdd + C(q, qd) qd + g(q) = tau - diag(damping) qd with the robot's true
parameters (``fmus/plant/model.c``, one file for every robot, on the robot's tables). Its
interface generalises the bundled plant's to n joints and a task of m components: inputs
tau1..n and qd1_cmd..qdn_cmd; outputs q1..n, qd1..n, x1.. and xd1.. (the task's position
components of the tip and their rates) and, for a task with an orientation, qw, qx, qy, qz
(the tip's unit quaternion in the base frame) and wx, wy, wz (its angular velocity);
parameters: every physical parameter of the description by its name, damping1..n (viscous
friction the controller does not model), q1_start.., qd1_start.., input_mode (0 torque, 1
the FMU's own joint-velocity servo), servo_kv, servo_ki and solver_step (the fixed RK4 step
inside doStep). Masses must be > 0 (checked on every set) and each inertia tensor positive
definite (checked when initialisation ends); a refused value is an error status and a
logged message.

Every variable lives in an array of ModelData (``q[i]``, ``physical[k]``, ...): names reach
modelDescription.xml (escaped by the XML writer) and, as identifiers of the value-reference
enum, only in the ASCII alphabet of :func:`robocosim.names.identifier`.
"""

from __future__ import annotations

import tomli_w

from robocosim import names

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
QUATERNION = (("qw", "w"), ("qx", "x"), ("qy", "y"), ("qz", "z"))
OMEGA = (("wx", "x"), ("wy", "y"), ("wz", "z"))
#: Names the interface uses itself (a physical parameter may not take one).
INTERFACE = {"time", "input_mode", "servo_kv", "servo_ki", "solver_step",
             *(q for q, _ in QUATERNION), *(w for w, _ in OMEGA)}


def _var(name, causality, unit, description, start=None, **extra) -> dict:
    row = {"name": name, "causality": causality, "description": description}
    if unit is not None:
        row["unit"] = unit
    if start is not None:
        row["start"] = start
    return {**row, **extra}


def _interface(table: dict, start_q) -> tuple[list[dict], list[dict], list[dict]]:
    joints = table["joints"]
    n = len(joints)
    kinds = ["prismatic" if j["type"] == "prismatic" else "revolute" for j in joints]
    units = [_JOINT_UNITS[k] for k in kinds]
    task = table["task"]
    m_pos = sum(1 for c in task if c in ("x", "y", "z"))
    orient = len(task) > m_pos
    inputs = [_var(f"tau{i + 1}", "input", units[i][3], f"Joint force or torque {i + 1} "
                   "(torque mode, input_mode = 0)", 0.0, c_field=f"tau[{i}]") for i in range(n)]
    inputs += [_var(f"qd{i + 1}_cmd", "input", units[i][1], f"Joint velocity command {i + 1} "
                    "(velocity-servo mode, input_mode = 1)", 0.0, c_field=f"qd_cmd[{i}]")
               for i in range(n)]
    # outputs depend on the state only, never directly on an input (no direct feedthrough)
    qs, qds = [f"q{i + 1}" for i in range(n)], [f"qd{i + 1}" for i in range(n)]
    outputs = [_var(f"q{i + 1}", "output", units[i][0], f"Joint position {i + 1} "
                    f"({joints[i]['name']})", depends_on=[qs[i]], c_field=f"q[{i}]")
               for i in range(n)]
    outputs += [_var(f"qd{i + 1}", "output", units[i][1], f"Joint velocity {i + 1}",
                     derivative_of=f"q{i + 1}", depends_on=[qds[i]], c_field=f"qd[{i}]")
                for i in range(n)]
    outputs += [_var(f"x{r + 1}", "output", "m", f"Tip position, {task[r]} component in the "
                     "base frame, seen by the task-space sensor", depends_on=qs,
                     c_field=f"x[{r}]") for r in range(m_pos)]
    if orient:
        outputs += [_var(name, "output", "1", f"Tip orientation: the {c} component of its unit "
                         "quaternion (w >= 0) in the base frame", depends_on=qs,
                         c_field=f"x[{m_pos + k}]") for k, (name, c) in enumerate(QUATERNION)]
    outputs += [_var(f"xd{r + 1}", "output", "m/s", f"Tip velocity, {task[r]} component, seen "
                     "by the task-space sensor", depends_on=qs + qds, c_field=f"xd[{r}]")
                for r in range(m_pos)]
    if orient:
        outputs += [_var(name, "output", "rad/s", f"Tip angular velocity, {c} component in the "
                         "base frame", depends_on=qs + qds, c_field=f"xd[{m_pos + k}]")
                    for k, (name, c) in enumerate(OMEGA)]
    params = [_var(f"damping{i + 1}", "parameter", units[i][4], f"Viscous friction of joint "
                   f"{i + 1} (unmodelled by the controller)", 0.0, min=0.0,
                   c_field=f"damping[{i}]") for i in range(n)]
    params += [_var(f"q{i + 1}_start", "parameter", units[i][0], f"Initial joint position "
                    f"{i + 1}", float(start_q[i]), c_field=f"q_start[{i}]") for i in range(n)]
    params += [_var(f"qd{i + 1}_start", "parameter", units[i][1], f"Initial joint velocity "
                    f"{i + 1}", 0.0, c_field=f"qd_start[{i}]") for i in range(n)]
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


def _physical(table: dict) -> list[dict]:
    rows = []
    for k, p in enumerate(table["physical"]):
        extra = {"positive": True} if p["kind"] in ("mass", "scale") else {}
        rows.append(_var(p["name"], "parameter", p["unit"], f"{p['kind']}: {p['where']}",
                         float(p["value"]), c_field=f"physical[{k}]", **extra))
    return rows


def _locals(table: dict) -> list[dict]:
    joints = table["joints"]
    units = [_JOINT_UNITS["prismatic" if j["type"] == "prismatic" else "revolute"]
             for j in joints]
    n = len(joints)
    rows = [_var(f"der(qd{i + 1})", "local", units[i][2], f"Joint acceleration {i + 1}",
                 derivative_of=f"qd{i + 1}", c_field=f"der_qd[{i}]") for i in range(n)]
    rows += [_var(f"servo_integral{i + 1}", "local", units[i][0], f"Integral of "
                  f"qd{i + 1}_cmd - qd{i + 1} (velocity-servo mode; stays 0 in torque mode)",
                  c_field=f"servo_integral[{i}]") for i in range(n)]
    rows += [_var(f"der(servo_integral{i + 1})", "local", units[i][1], f"Velocity error "
                  f"qd{i + 1}_cmd - qd{i + 1} in velocity-servo mode, 0 in torque mode",
                  derivative_of=f"servo_integral{i + 1}", c_field=f"der_servo_integral[{i}]")
             for i in range(n)]
    return rows


def variable_rows(table: dict, start_q=None) -> list[dict]:
    """Every variable of the plant, in value-reference order; ``table`` is the robot's
    model.toml."""
    start_q = start_q if start_q is not None else [0.0] * len(table["joints"])
    inputs, outputs, params = _interface(table, start_q)
    taken = {r["name"] for r in inputs + outputs + params} | INTERFACE
    for p in table["physical"]:
        if p["name"] in taken or names.identifier(p["name"]) != p["name"]:
            from controller.robots.description import fail

            fail(table["name"], f"parameter {p['name']}", "its name is also a variable of "
                 "the plant FMU's interface, or not an identifier; expected another name")
    return inputs + outputs + _physical(table) + params + _locals(table)


def variables_toml(table: dict, fmu_name: str, start_q=None) -> str:
    rows = variable_rows(table, start_q)
    used = {r["unit"] for r in rows if "unit" in r}
    n = len(table["joints"])
    model = {"description": f"The plant of a derived robot: {n} joints, the tip seen by a "
                            "task-space sensor, fixed-step RK4",
             "start_time": 0.0, "stop_time": 10.0, "step_size": 0.005}
    body = tomli_w.dumps({"model": model, "units": {u: UNITS[u] for u in UNITS if u in used},
                          "variable": rows})
    return (f"# Generated by robocosim: the variables of the plant FMU {fmu_name} "
            "(keys: fmus/variables.py); do not edit.\n" + body)


def config_h(identifier: str) -> str:
    """config.h of a plant FMU: the ModelData arrays, sized by robot_data.h."""
    return f"""/* Generated by robocosim: the configuration of a derived robot's plant FMU; do not edit. */
#ifndef CONFIG_H
#define CONFIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* generated from variables.toml: INSTANTIATION_TOKEN, the ValueReference enum, MODEL_VARIABLES
 * and MODEL_STATES */
#include "modelDescription.h"
/* the robot's tables and sizes (RC_N joints, RC_M_POS position rows, ...) */
#include "robot_data.h"

#define MODEL_IDENTIFIER {identifier}
#define CO_SIMULATION
#define MODEL_EXCHANGE

/* The fixed RK4 step inside doStep (s): a parameter of this model. */
#define SOLVER_STEP(m) ((m)->solver_step)
/* Each inertia tensor must be positive definite (fmus/plant/model.c). */
#define CHECK_PARAMETERS checkParameters

typedef struct {{
    /* inputs */
    double tau[RC_N], qd_cmd[RC_N];
    /* outputs: the joint state (also continuous states) and what the task sensor reads */
    double q[RC_N], qd[RC_N], x[RC_NX], xd[RC_M];
    /* parameters: physical, then friction, initial state, servo, solver */
    double physical[RC_NPHYS];
    double damping[RC_N];
    double q_start[RC_N], qd_start[RC_N];
    int32_t input_mode;
    double servo_kv, servo_ki, solver_step;
    /* locals: the other continuous states and the derivatives that are not states */
    double der_qd[RC_N];
    double servo_integral[RC_N], der_servo_integral[RC_N];
    /* not variables: set by initialize() from the parameters, and the kernels' scratch */
    double mu[RC_L + 1];
    double body[RC_NB > 0 ? 10 * RC_NB : 1];
    double work[RC_WORK];
}} ModelData;

bool checkParameters(const ModelData *m, char *message, size_t size);

#endif
"""


__all__ = ["variables_toml", "config_h", "variable_rows", "UNITS"]
