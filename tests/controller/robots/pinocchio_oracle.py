"""Pinocchio as the oracle of derived models: the same URDF, the same locks, the same task.

:class:`Oracle` builds the model from the URDF, locks the non-active joints at their lock
values (``buildReducedModel``), sets the gravity, and answers in the derivation's joint
order: f (frame placement), J (LOCAL_WORLD_ALIGNED frame Jacobian: the task's position rows, then
its angular rows for an orientation task), the tip's rotation, M (crba),
C qd + g (rnea at zero acceleration), g, RNEA, Mdot = C_pin + C_pin^T (Pinocchio's Coriolis
matrix satisfies it) and ABA. A continuous joint's configuration is (cos q, sin q).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from controller.robots.description import Chain


class Oracle:
    def __init__(self, urdf: str, chain: Chain):
        full = pin.buildModelFromUrdf(str(urdf))
        q_ref = pin.neutral(full)
        lock_ids = []
        for name, value in chain.locks.items():
            jid = full.getJointId(name)
            joint = full.joints[jid]
            if joint.nq == 2:
                q_ref[joint.idx_q:joint.idx_q + 2] = np.cos(value), np.sin(value)
            else:
                q_ref[joint.idx_q] = value
            lock_ids.append(jid)
        self.model = pin.buildReducedModel(full, lock_ids, q_ref) if lock_ids else full
        self.model.gravity.linear = np.array(chain.gravity, dtype=float)
        self.data = self.model.createData()
        self.joints = [self.model.joints[self.model.getJointId(n)] for n in chain.active]
        self.frame = self.model.getFrameId(chain.tip)
        self.task = list(chain.task)
        self.orientation = chain.orientation
        self.order = [j.idx_v for j in self.joints]

    def q(self, q) -> np.ndarray:
        out = pin.neutral(self.model)
        for joint, value in zip(self.joints, q):
            if joint.nq == 2:
                out[joint.idx_q:joint.idx_q + 2] = np.cos(value), np.sin(value)
            else:
                out[joint.idx_q] = value
        return out

    def v(self, v) -> np.ndarray:
        out = np.zeros(self.model.nv)
        out[self.order] = v
        return out

    def back(self, vector) -> np.ndarray:
        return np.asarray(vector)[self.order]

    def square(self, matrix) -> np.ndarray:
        return np.asarray(matrix)[np.ix_(self.order, self.order)]

    def fkine(self, q) -> np.ndarray:
        pin.framesForwardKinematics(self.model, self.data, self.q(q))
        return self.data.oMf[self.frame].translation[self.task].copy()

    def jacobian(self, q) -> np.ndarray:
        J = pin.computeFrameJacobian(self.model, self.data, self.q(q), self.frame,
                                     pin.LOCAL_WORLD_ALIGNED)
        rows = [J[:3][self.task]] + ([J[3:6]] if self.orientation else [])
        return np.vstack(rows)[:, self.order]

    def rotation(self, q) -> np.ndarray:
        pin.framesForwardKinematics(self.model, self.data, self.q(q))
        return self.data.oMf[self.frame].rotation.copy()

    def inertia(self, q) -> np.ndarray:
        M = pin.crba(self.model, self.data, self.q(q))
        M = np.triu(M) + np.triu(M, 1).T
        return self.square(M)

    def rnea(self, q, qd, qdd) -> np.ndarray:
        return self.back(pin.rnea(self.model, self.data, self.q(q), self.v(qd), self.v(qdd)))

    def bias(self, q, qd) -> np.ndarray:
        """C(q, qd) qd + g(q)."""
        return self.rnea(q, qd, np.zeros(len(qd)))

    def gravity(self, q) -> np.ndarray:
        return self.back(pin.computeGeneralizedGravity(self.model, self.data, self.q(q)))

    def inertia_dot(self, q, qd) -> np.ndarray:
        C = pin.computeCoriolisMatrix(self.model, self.data, self.q(q), self.v(qd))
        return self.square(C + C.T)

    def aba(self, q, qd, tau) -> np.ndarray:
        return self.back(pin.aba(self.model, self.data, self.q(q), self.v(qd), self.v(tau)))
