"""Test oracle, written by hand: a spatial 3-DOF revolute elbow arm under gravity. The
bundled robot elbow3r is derived from its description;
tests/controller/robots/test_hand_written_oracles.py holds the two together.

Joint 1 turns the base about the vertical z axis (yaw); joints 2 and 3 (shoulder and elbow
pitch) have parallel horizontal axes, perpendicular to the vertical plane the arm moves in.
The shoulder sits on the z axis at height d1. At q = 0 links 2 and 3 point along +x, and a
positive q2 or q3 raises the tip. Gravity g0 acts along -z. The task-space point x is the tip
of link 3, in the base frame (m):

    R = l2 c2 + l3 c23,   Z = l2 s2 + l3 s23
    x = f(q) = [c1 R, s1 R, d1 + Z],      a_k = [l2, l3, d1]

d1 is in a_k so that f(q, a_k) is the whole forward kinematics and J = df/dq for every a_k;
it does not enter J, so its column of Y_k is zero (an estimate of d1 is never adapted by a
velocity-driven law). det J = -l2 l3 s3 R: J is singular with the elbow straight (s3 = 0)
or the tip on the z axis (R = 0).

Links 2 and 3 are rigid bodies with their centre of mass on the link axis, at lc2 (lc3) from
the joint, and principal central inertias I2x (about the link axis), I2y (about the joint
axis) and I2z (about the third axis, in the arm's plane); likewise I3x, I3y, I3z. Link 1
contributes only I1, its inertia about z (its mass and other moments never move). The
kinetic energy gives (derived with sympy offline, checked in tests/controller/test_elbow3r.py)

    M11 = A1 + A2 c2^2 + A3 c23^2 + 2 A4 c2 c23,   M12 = M13 = 0
    M22 = A5 + A6 + 2 A4 c3,   M23 = A6 + A4 c3,   M33 = A6
    g = [0, A7 c2 + A8 c23, A8 c23]

    a_d = [A1, ..., A8] = [I1 + I2x + I3x,  I2z - I2x + m2 lc2^2 + m3 l2^2,
                           I3z - I3x + m3 lc3^2,  m3 l2 lc3,  I2y + m2 lc2^2 + m3 l2^2,
                           I3y + m3 lc3^2,  g0 (m2 lc2 + m3 l2),  g0 m3 lc3]

a minimal set: the eight columns of Y_d are linearly independent functions. C is built from
the Christoffel symbols of M, with

    b2 = A2 c2 s2 + A3 c23 s23 + A4 sin(2 q2 + q3),  b3 = A3 c23 s23 + A4 c2 s23,  h = A4 s3
    C = [[-b2 qd2 - b3 qd3, -b2 qd1, -b3 qd1],
         [b2 qd1, -h qd3, -h (qd2 + qd3)],
         [b3 qd1, h qd2, 0]]

with c1 = cos q1, s23 = sin(q2 + q3), and so on.
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from tests.controller.robots.oracles import HandModel



def fkine(q, a_k):
    """Tip position x = f(q) (m) for a_k = [l2, l3, d1] (m)."""
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    c23, s23 = math.cos(q[1] + q[2]), math.sin(q[1] + q[2])
    R = a_k[0] * c2 + a_k[1] * c23
    x = np.empty(3)
    x[0] = math.cos(q[0]) * R
    x[1] = math.sin(q[0]) * R
    x[2] = a_k[2] + a_k[0] * s2 + a_k[1] * s23
    return x


def jacobian(q, a_k):
    """J(q) = df/dq (m/rad), eq. (2); independent of d1 = a_k[2]."""
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    c23, s23 = math.cos(q[1] + q[2]), math.sin(q[1] + q[2])
    R = a_k[0] * c2 + a_k[1] * c23
    Z = a_k[0] * s2 + a_k[1] * s23
    J = np.empty((3, 3))
    J[0, 0], J[1, 0], J[2, 0] = -s1 * R, c1 * R, 0.0
    J[0, 1], J[1, 1], J[2, 1] = -c1 * Z, -s1 * Z, R
    J[0, 2] = -c1 * a_k[1] * s23
    J[1, 2] = -s1 * a_k[1] * s23
    J[2, 2] = a_k[1] * c23
    return J


def jacobian_dot(q, qd, a_k):
    """dJ/dt along qd at fixed a_k (m/(rad.s))."""
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    c23, s23 = math.cos(q[1] + q[2]), math.sin(q[1] + q[2])
    w23 = qd[1] + qd[2]
    R = a_k[0] * c2 + a_k[1] * c23
    Z = a_k[0] * s2 + a_k[1] * s23
    R_dot = -a_k[0] * s2 * qd[1] - a_k[1] * s23 * w23
    Z_dot = a_k[0] * c2 * qd[1] + a_k[1] * c23 * w23
    Jd = np.empty((3, 3))
    Jd[0, 0] = -c1 * qd[0] * R - s1 * R_dot
    Jd[1, 0] = -s1 * qd[0] * R + c1 * R_dot
    Jd[2, 0] = 0.0
    Jd[0, 1] = s1 * qd[0] * Z - c1 * Z_dot
    Jd[1, 1] = -c1 * qd[0] * Z - s1 * Z_dot
    Jd[2, 1] = R_dot
    Jd[0, 2] = a_k[1] * (s1 * qd[0] * s23 - c1 * c23 * w23)
    Jd[1, 2] = -a_k[1] * (c1 * qd[0] * s23 + s1 * c23 * w23)
    Jd[2, 2] = -a_k[1] * s23 * w23
    return Jd


def Y_k(q, xi):
    """Kinematic regressor: J(q) xi = Y_k(q, xi) a_k (Property 1, eq. 3); column 3 is zero."""
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    c23, s23 = math.cos(q[1] + q[2]), math.sin(q[1] + q[2])
    xi23 = xi[1] + xi[2]
    Y = np.zeros((3, 3))
    Y[0, 0] = -s1 * c2 * xi[0] - c1 * s2 * xi[1]
    Y[1, 0] = c1 * c2 * xi[0] - s1 * s2 * xi[1]
    Y[2, 0] = c2 * xi[1]
    Y[0, 1] = -s1 * c23 * xi[0] - c1 * s23 * xi23
    Y[1, 1] = c1 * c23 * xi[0] - s1 * s23 * xi23
    Y[2, 1] = c23 * xi23
    return Y


def Y_d(q, qd, z, zd):
    """Dynamic regressor: M(q) zd + C(q, qd) z + g(q) = Y_d(q, qd, z, zd) a_d (Property 4)."""
    c2, s2, c3, s3 = math.cos(q[1]), math.sin(q[1]), math.cos(q[2]), math.sin(q[2])
    c23, s23 = math.cos(q[1] + q[2]), math.sin(q[1] + q[2])
    s223 = math.sin(2.0 * q[1] + q[2])
    w23 = qd[1] + qd[2]
    u2 = qd[1] * z[0] + qd[0] * z[1]  # multiplies -b2 in row 1
    u3 = qd[2] * z[0] + qd[0] * z[2]  # multiplies -b3 in row 1
    v = qd[0] * z[0]  # multiplies b2 in row 2, b3 in row 3
    Y = np.zeros((3, 8))
    Y[0, 0] = zd[0]
    Y[0, 1] = c2 * c2 * zd[0] - c2 * s2 * u2
    Y[0, 2] = c23 * c23 * zd[0] - c23 * s23 * (u2 + u3)
    Y[0, 3] = 2.0 * c2 * c23 * zd[0] - s223 * u2 - c2 * s23 * u3
    Y[1, 1] = c2 * s2 * v
    Y[1, 2] = c23 * s23 * v
    Y[1, 3] = c3 * (2.0 * zd[1] + zd[2]) + s223 * v - s3 * (qd[2] * z[1] + w23 * z[2])
    Y[1, 4] = zd[1]
    Y[1, 5] = zd[1] + zd[2]
    Y[1, 6] = c2
    Y[1, 7] = c23
    Y[2, 2] = c23 * s23 * v
    Y[2, 3] = c3 * zd[1] + c2 * s23 * v + s3 * qd[1] * z[1]
    Y[2, 5] = zd[1] + zd[2]
    Y[2, 7] = c23
    return Y


def inertia(q, a_d):
    """M(q) (kg.m2), symmetric positive definite (Property 2), for a_d = [A1, ..., A8]."""
    c2, c3, c23 = math.cos(q[1]), math.cos(q[2]), math.cos(q[1] + q[2])
    M = np.zeros((3, 3))
    M[0, 0] = a_d[0] + a_d[1] * c2 * c2 + a_d[2] * c23 * c23 + 2.0 * a_d[3] * c2 * c23
    M[1, 1] = a_d[4] + a_d[5] + 2.0 * a_d[3] * c3
    M[1, 2] = M[2, 1] = a_d[5] + a_d[3] * c3
    M[2, 2] = a_d[5]
    return M


def coriolis(q, qd, a_d):
    """C(q, qd) (kg.m2/s), the Christoffel choice: Mdot - 2C is skew-symmetric (Property 3)."""
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    c23, s23 = math.cos(q[1] + q[2]), math.sin(q[1] + q[2])
    b2 = a_d[1] * c2 * s2 + a_d[2] * c23 * s23 + a_d[3] * math.sin(2.0 * q[1] + q[2])
    b3 = a_d[2] * c23 * s23 + a_d[3] * c2 * s23
    h = a_d[3] * math.sin(q[2])
    C = np.empty((3, 3))
    C[0, 0] = -b2 * qd[1] - b3 * qd[2]
    C[0, 1] = -b2 * qd[0]
    C[0, 2] = -b3 * qd[0]
    C[1, 0] = b2 * qd[0]
    C[1, 1] = -h * qd[2]
    C[1, 2] = -h * (qd[1] + qd[2])
    C[2, 0] = b3 * qd[0]
    C[2, 1] = h * qd[1]
    C[2, 2] = 0.0
    return C


def gravity(q, a_d):
    """g(q) = dP/dq (N.m), P the potential energy of links 2 and 3 in gravity g0 along -z."""
    c2, c23 = math.cos(q[1]), math.cos(q[1] + q[2])
    g = np.empty(3)
    g[0] = 0.0
    g[2] = a_d[7] * c23
    g[1] = a_d[6] * c2 + g[2]
    return g


def _box(m: float, length: float, width: float, height: float) -> tuple[float, float, float]:
    """Central principal inertias (kg.m2) of a uniform box: about its length, width, height."""
    return (m * (width**2 + height**2) / 12.0, m * (length**2 + height**2) / 12.0,
            m * (length**2 + width**2) / 12.0)


_I2 = _box(4.0, 1.0, 0.08, 0.12)
_I3 = _box(2.5, 0.8, 0.06, 0.08)

#: A plausible arm: 1.0 m and 0.8 m aluminium-box links of 4 kg and 2.5 kg (width along the
#: joint axis 8 cm / 6 cm, height 12 cm / 8 cm), shoulder 0.5 m above the base, base inertia
#: 0.2 kg.m2 about z, standard gravity.
PHYSICAL_DEFAULTS: Mapping[str, float] = {
    "d1": 0.5,
    "l2": 1.0,
    "l3": 0.8,
    "m2": 4.0,
    "m3": 2.5,
    "lc2": 0.5,
    "lc3": 0.4,
    "I1": 0.2,
    "I2x": _I2[0],
    "I2y": _I2[1],
    "I2z": _I2[2],
    "I3x": _I3[0],
    "I3y": _I3[1],
    "I3z": _I3[2],
    "g0": 9.81,
}


def parameters(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """True (a_d, a_k) from the physical parameters (SI units; see the module docstring).

    ``l3`` is the distance from the elbow to the task-space point (the tip), ``lc2`` and
    ``lc3`` those from joints 2 and 3 to the links' centres of mass; ``I2x, I2y, I2z`` (and
    ``I3*``) are central principal inertias about the link axis, the joint axis and the
    third axis; ``I1`` is link 1's inertia about z; ``g0`` (m/s2) the gravity along -z.
    """
    m2lc2, m3lc3 = p["m2"] * p["lc2"], p["m3"] * p["lc3"]
    m3l2sq = p["m3"] * p["l2"] ** 2
    a_d = np.array([
        p["I1"] + p["I2x"] + p["I3x"],
        p["I2z"] - p["I2x"] + m2lc2 * p["lc2"] + m3l2sq,
        p["I3z"] - p["I3x"] + m3lc3 * p["lc3"],
        m3lc3 * p["l2"],
        p["I2y"] + m2lc2 * p["lc2"] + m3l2sq,
        p["I3y"] + m3lc3 * p["lc3"],
        p["g0"] * (m2lc2 + p["m3"] * p["l2"]),
        p["g0"] * m3lc3,
    ])
    a_k = np.array([p["l2"], p["l3"], p["d1"]])
    return a_d, a_k


MODEL = HandModel(
    name="elbow3r",
    kernels=(fkine, jacobian, jacobian_dot, Y_k, Y_d, inertia, coriolis, gravity),
    joint_names=("q1", "q2", "q3"),
    task_names=("x1", "x2", "x3"),
    ak_names=("l2", "l3", "d1"),
    ad_names=(
        "I1 + I2x + I3x",
        "I2z - I2x + m2 lc2^2 + m3 l2^2",
        "I3z - I3x + m3 lc3^2",
        "m3 l2 lc3",
        "I2y + m2 lc2^2 + m3 l2^2",
        "I3y + m3 lc3^2",
        "g0 (m2 lc2 + m3 l2)",
        "g0 m3 lc3",
    ),
    physical_defaults=PHYSICAL_DEFAULTS,
    parameter_map=parameters,
)
