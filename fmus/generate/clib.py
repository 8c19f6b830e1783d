"""The robot's C library: a header and a source of the derived model's kernels.

Every function is prefixed by the robot's C identifier; matrices are row-major
(``J[i * n + j]``); the header adds generic aliases (``ROBOT_N``, ``robot_fkine``, ...) so
that other C code (the plant FMU, a controller FMU) is robot-agnostic::

    #define ROBOT_N  2   /* joints = task components */   ROBOT_NK, ROBOT_ND, ROBOT_NP
    void NAME_fkine(const double q[], const double a_k[], double x[]);
    void NAME_jacobian(const double q[], const double a_k[], double J[]);
    void NAME_jacobian_dot(const double q[], const double qd[], const double a_k[], double Jd[]);
    void NAME_Y_k(const double q[], const double xi[], double Y[]);
    void NAME_Y_d(const double q[], const double qd[], const double z[], const double zd[],
                  double Y[]);
    void NAME_inertia(const double q[], const double a_d[], double M[]);
    void NAME_coriolis(const double q[], const double qd[], const double a_d[], double C[]);
    void NAME_gravity(const double q[], const double a_d[], double g[]);
    void NAME_parameters(const double physical[], double a_d[], double a_k[]);

The kernels are those of :func:`controller.robots.derive.kernels.specs`, printed with the
same common subexpressions as the numba kernels, so that both compute the same operations.
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.c import C99CodePrinter

from controller.robots.derive.kernels import KernelSpec, parameter_entries, specs
from controller.robots.derive.model import DerivedModel
from controller.robots.derive.printing import common_subexpressions, joint_definitions

#: C99 keywords and the names the generated code uses itself.
RESERVED = {"auto", "break", "case", "char", "const", "continue", "default", "do", "double",
            "else", "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long",
            "register", "restrict", "return", "short", "signed", "sizeof", "static",
            "struct", "switch", "typedef", "union", "unsigned", "void", "volatile", "while",
            "physical", "a_d", "a_k", "q", "qd", "z", "zd", "xi", "cos", "sin", "sqrt", "pow"}


class RobotCPrinter(C99CodePrinter):
    """C99 with indexed arrays as ``q[0]``, floats to 17 digits, rationals in double."""

    def _print_Indexed(self, expr):
        return f"{expr.base}[{', '.join(str(int(i)) for i in expr.indices)}]"

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return f"{expr.p}.0/{expr.q}.0" if expr.q != 1 else f"{expr.p}.0"

    def _print_Integer(self, expr):
        return f"{int(expr)}.0"


_ARG_TYPES = {name: f"const double {name}[]" for name in ("q", "qd", "z", "zd", "xi", "a_k",
                                                          "a_d", "physical")}


def signature(ident: str, spec: KernelSpec) -> str:
    args = ", ".join([_ARG_TYPES[a] for a in spec.args] + [f"double {spec.out}[]"])
    return f"void {ident}_{spec.name}({args})"


def _offset(index, shape) -> int:
    return index[0] * shape[1] + index[1] if len(shape) == 2 else index[0]


def c_kernel(ident: str, spec: KernelSpec, model: DerivedModel, printer) -> str:
    replacements, entries = common_subexpressions(spec)
    used = set().union(*(e.free_symbols for e in spec.entries.values())) if spec.entries \
        else set()
    body = [f"    (void){a};" for a in spec.args]  # an argument may not enter at all
    body += joint_definitions(used, model, "cos", "sin", "    const double {} = {};")
    body += [f"    const double {name} = {printer.doprint(expr)};"
             for name, expr in replacements]
    size = 1
    for d in spec.shape:
        size *= d
    values = dict(entries)
    for k in range(size):
        index = (k // spec.shape[1], k % spec.shape[1]) if len(spec.shape) == 2 else (k,)
        expr = values.get(index, sp.Integer(0))
        body.append(f"    {spec.out}[{_offset(index, spec.shape)}] = {printer.doprint(expr)};")
    return "\n".join([f"/* {spec.doc}. */", signature(ident, spec) + " {", *body, "}"])


def c_parameters(ident: str, model: DerivedModel, printer) -> str:
    a_d, a_k = parameter_entries(model)
    names = [p.name for p in model.chain.parameters]
    used = set().union(*(e.free_symbols for e in a_d + a_k))
    local = {sp.Symbol(n): sp.Symbol(f"p_{n}") for n in names}
    body = ["    (void)physical;"]
    body += [f"    const double p_{n} = physical[{i}];" for i, n in enumerate(names)
             if sp.Symbol(n) in used]
    for label, exprs in (("a_d", a_d), ("a_k", a_k)):
        body += [f"    {label}[{i}] = {printer.doprint(e.xreplace(local))};"
                 for i, e in enumerate(exprs)]
    order = ", ".join(names)
    return "\n".join([
        f"/* (a_d, a_k) from the physical parameters, in this order: {order}. */",
        f"void {ident}_parameters(const double physical[], double a_d[], double a_k[]) {{",
        *body, "}"])


def header(ident: str, model: DerivedModel, digest: str) -> str:
    guard = f"{ident.upper()}_ROBOT_H"
    n, nk, nd, np_ = model.n, len(model.a_k), len(model.a_d), len(model.chain.parameters)
    lines = [
        f"/* Generated by robocosim from the description of {model.name} (digest {digest}); "
        "do not edit. */",
        f"/* The robot's kinematics, regressors and dynamics (row-major matrices). */",
        f"#ifndef {guard}", f"#define {guard}", "",
        f"#define {ident.upper()}_N {n}   /* joints = task components */",
        f"#define {ident.upper()}_NK {nk}  /* kinematic parameters a_k */",
        f"#define {ident.upper()}_ND {nd}  /* dynamic parameters a_d */",
        f"#define {ident.upper()}_NP {np_}  /* physical parameters */", "",
    ]
    for spec in specs(model):
        lines.append(signature(ident, spec) + ";")
    lines.append(f"void {ident}_parameters(const double physical[], double a_d[], "
                 "double a_k[]);")
    lines += ["", "/* Generic names, so that other C code does not name the robot. */",
              f"#define ROBOT_N {ident.upper()}_N", f"#define ROBOT_NK {ident.upper()}_NK",
              f"#define ROBOT_ND {ident.upper()}_ND", f"#define ROBOT_NP {ident.upper()}_NP"]
    for name in [s.name for s in specs(model)] + ["parameters"]:
        lines.append(f"#define robot_{name} {ident}_{name}")
    lines += ["", "#endif", ""]
    return "\n".join(lines)


def source(ident: str, model: DerivedModel, digest: str) -> str:
    printer = RobotCPrinter()
    parts = [f"/* Generated by robocosim from the description of {model.name} (digest "
             f"{digest}); do not edit. */\n#include <math.h>\n\n#include \"{ident}.h\""]
    parts += [c_kernel(ident, spec, model, printer) for spec in specs(model)]
    parts.append(c_parameters(ident, model, printer))
    return "\n\n".join(parts) + "\n"
