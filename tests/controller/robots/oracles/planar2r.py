"""Test oracle, written by hand: the paper's plant, a planar 2-DOF arm holding an unknown
tool (docs/plant.md, paper Sec. V). The bundled robot planar2r is derived from its
description; tests/controller/robots/test_hand_written_oracles.py holds the two together.

Horizontal plane, no gravity. The task-space point x is the tip of a rigid tool fixed at the
tip of link 2 and rotated by ``tool_angle`` from its axis. Both parameter vectors enter
linearly:

    a_k = [l1, l2 + lt cos q0, lt sin q0]
    x = f(q) = a1 [c1, s1] + a2 [c12, s12] + a3 [-s12, c12]

    a_d = [A3, A4, A1, A2]      (the paper's order)
    M11 = A1 + 2 A3 c2 + 2 A4 s2,  M12 = A2 + A3 c2 + A4 s2,  M22 = A2
    h = A3 s2 - A4 c2,  C = [[-h qd2, -h (qd1 + qd2)], [h qd1, 0]],  g = 0

with c1 = cos q1, s12 = sin(q1 + q2), and so on.
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from tests.controller.robots.oracles import HandModel



def fkine(q, a_k):
    """Tool-tip position x = f(q) (m) for kinematic parameters a_k (m)."""
    q12 = q[0] + q[1]
    c1, s1, c12, s12 = math.cos(q[0]), math.sin(q[0]), math.cos(q12), math.sin(q12)
    x = np.empty(2)
    x[0] = a_k[0] * c1 + a_k[1] * c12 - a_k[2] * s12
    x[1] = a_k[0] * s1 + a_k[1] * s12 + a_k[2] * c12
    return x


def jacobian(q, a_k):
    """J(q) = df/dq (m/rad), eq. (2)."""
    q12 = q[0] + q[1]
    c1, s1, c12, s12 = math.cos(q[0]), math.sin(q[0]), math.cos(q12), math.sin(q12)
    J = np.empty((2, 2))
    J[0, 1] = -a_k[1] * s12 - a_k[2] * c12
    J[1, 1] = a_k[1] * c12 - a_k[2] * s12
    J[0, 0] = -a_k[0] * s1 + J[0, 1]
    J[1, 0] = a_k[0] * c1 + J[1, 1]
    return J


def jacobian_dot(q, qd, a_k):
    """dJ/dt along qd at fixed a_k (m/(rad.s))."""
    q12 = q[0] + q[1]
    w12 = qd[0] + qd[1]
    c1, s1, c12, s12 = math.cos(q[0]), math.sin(q[0]), math.cos(q12), math.sin(q12)
    Jd = np.empty((2, 2))
    Jd[0, 1] = (-a_k[1] * c12 + a_k[2] * s12) * w12
    Jd[1, 1] = (-a_k[1] * s12 - a_k[2] * c12) * w12
    Jd[0, 0] = -a_k[0] * c1 * qd[0] + Jd[0, 1]
    Jd[1, 0] = -a_k[0] * s1 * qd[0] + Jd[1, 1]
    return Jd


def Y_k(q, xi):
    """Kinematic regressor: J(q) xi = Y_k(q, xi) a_k (Property 1, eq. 3)."""
    q12 = q[0] + q[1]
    xi12 = xi[0] + xi[1]
    c1, s1, c12, s12 = math.cos(q[0]), math.sin(q[0]), math.cos(q12), math.sin(q12)
    Y = np.empty((2, 3))
    Y[0, 0] = -s1 * xi[0]
    Y[0, 1] = -s12 * xi12
    Y[0, 2] = -c12 * xi12
    Y[1, 0] = c1 * xi[0]
    Y[1, 1] = c12 * xi12
    Y[1, 2] = -s12 * xi12
    return Y


def Y_d(q, qd, z, zd):
    """Dynamic regressor: M(q) zd + C(q, qd) z = Y_d(q, qd, z, zd) a_d (Property 4, eq. 4)."""
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    w12 = qd[0] + qd[1]
    Y = np.empty((2, 4))
    Y[0, 0] = 2.0 * c2 * zd[0] + c2 * zd[1] - s2 * qd[1] * z[0] - s2 * w12 * z[1]
    Y[0, 1] = 2.0 * s2 * zd[0] + s2 * zd[1] + c2 * qd[1] * z[0] + c2 * w12 * z[1]
    Y[0, 2] = zd[0]
    Y[0, 3] = zd[1]
    Y[1, 0] = c2 * zd[0] + s2 * qd[0] * z[0]
    Y[1, 1] = s2 * zd[0] - c2 * qd[0] * z[0]
    Y[1, 2] = 0.0
    Y[1, 3] = zd[0] + zd[1]
    return Y


def inertia(q, a_d):
    """M(q) (kg.m2) for a_d = [A3, A4, A1, A2]."""
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    M = np.empty((2, 2))
    M[1, 1] = a_d[3]
    M[0, 1] = M[1, 0] = a_d[3] + a_d[0] * c2 + a_d[1] * s2
    M[0, 0] = a_d[2] + 2.0 * (a_d[0] * c2 + a_d[1] * s2)
    return M


def coriolis(q, qd, a_d):
    """C(q, qd) (kg.m2/s), the Christoffel choice: Mdot - 2C is skew-symmetric (Property 3)."""
    h = a_d[0] * math.sin(q[1]) - a_d[1] * math.cos(q[1])
    C = np.empty((2, 2))
    C[0, 0] = -h * qd[1]
    C[0, 1] = -h * (qd[0] + qd[1])
    C[1, 0] = h * qd[0]
    C[1, 1] = 0.0
    return C


def gravity(q, a_d):
    """g(q) = 0: the arm moves in a horizontal plane."""
    return np.zeros(2)


PHYSICAL_DEFAULTS: Mapping[str, float] = {
    "l1": 2.0,
    "l2": 2.0,
    "m1": 1.0,
    "m2": 0.75,
    "lc1": 1.0,
    "lc2": 1.0,
    "I1": 1.0 * 2.0**2 / 12.0,
    "I2": 0.75 * 2.0**2 / 12.0,
    "tool_length": 1.6,
    "tool_mass": 1.2,
    "tool_angle": math.pi / 6.0,
    "tool_inertia": 1.2 * 1.6**2 / 12.0,
}


def parameters(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """True (a_d, a_k) from the physical parameters of docs/plant.md (SI units).

    The tool is a uniform rod of length ``tool_length`` whose centre of mass lies halfway
    along it; ``tool_inertia`` is about that centre.
    """
    lt, q0, mt = p["tool_length"], p["tool_angle"], p["tool_mass"]
    a_k = np.array([p["l1"], p["l2"] + lt * math.cos(q0), lt * math.sin(q0)])
    px = p["l2"] + 0.5 * lt * math.cos(q0)
    py = 0.5 * lt * math.sin(q0)
    A2 = p["I2"] + p["m2"] * p["lc2"] ** 2 + p["tool_inertia"] + mt * (px**2 + py**2)
    A1 = p["I1"] + p["m1"] * p["lc1"] ** 2 + (p["m2"] + mt) * p["l1"] ** 2 + A2
    A3 = p["l1"] * (p["m2"] * p["lc2"] + mt * px)
    A4 = -p["l1"] * mt * py
    return np.array([A3, A4, A1, A2]), a_k


MODEL = HandModel(
    name="planar2r",
    kernels=(fkine, jacobian, jacobian_dot, Y_k, Y_d, inertia, coriolis, gravity),
    joint_names=("q1", "q2"),
    task_names=("x1", "x2"),
    ak_names=("l1", "l2 + lt cos q0", "lt sin q0"),
    ad_names=("A3", "A4", "A1", "A2"),
    physical_defaults=PHYSICAL_DEFAULTS,
    parameter_map=parameters,
)
