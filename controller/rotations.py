"""Rotations in numpy, for code that runs once (set-up, analysis, reports): the rotation
vector of a rotation matrix and the unit quaternion of one. The laws compute the same from
quaternions in their kernels (:func:`controller.laws.kernels.common.rotation_error`).
"""

from __future__ import annotations

import math

import numpy as np


def quaternion(R) -> np.ndarray:
    """The unit quaternion (w, x, y, z), w >= 0, of the rotation matrix R (Shepperd's
    method: from the largest of the four diagonal combinations, accurate at every angle)."""
    R = np.asarray(R, float)
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    if tr > 0.0:
        s = 2.0 * math.sqrt(1.0 + tr)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q = q / np.linalg.norm(q)
    return -q if q[0] < 0 else q


def matrix(q) -> np.ndarray:
    """The rotation matrix of the quaternion (w, x, y, z) (normalised first)."""
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def rotation_vector(R) -> np.ndarray:
    """The rotation vector (axis times angle, rad, angle in [0, pi]) of R."""
    q = quaternion(R)
    v = q[1:]
    norm = float(np.linalg.norm(v))
    if norm == 0.0:
        return np.zeros(3)
    return 2.0 * math.atan2(norm, q[0]) * v / norm


def errors(x, x_d, m_pos: int) -> np.ndarray:
    """Rows of the orientation error (rad): the rotation vector of R(x) R(x_d)^T, from the
    quaternions in columns m_pos..m_pos + 4 of x and x_d (N, nx)."""
    out = np.empty((len(x), 3))
    for k, (a, b) in enumerate(zip(np.asarray(x, float), np.asarray(x_d, float))):
        out[k] = rotation_vector(matrix(a[m_pos:m_pos + 4]) @ matrix(b[m_pos:m_pos + 4]).T)
    return out
