"""Linear certainty-equivalence models of the paper's laws in task space (python-control).

With exact parameters and no adaptation every law of the paper reduces, at a frozen
configuration q, to linear feedback on a task-space plant (Sec. IV, certainty equivalence).
Writing dx = x - x_d, e = J s = dx' + alpha P dx:

    torque laws:    x'' = u                                (computed torque, exact M, C)
                    u = xdd_d - Kv dx' - Kp dx,  Kp = Lam alpha P,  Kv = alpha P + Lam
    velocity laws:  x' = v,  v' = kv (u - v) [+ ki xi, xi' = u - v]   (the plant's servo)
                    u = xd_d - alpha P dx                  (u = J qr_d, the joint command)

    law                   P          Lam (task-space gain of the s loop)
    estimated_inertia     I          lambda_c I                     (eq. 21: s' = -lambda_c s)
    controller1           I          J M^-1 K J^-1                  (M s' + C s = -K s)
    controller2           J J^T      J M^-1 K J^-1                  (eq. a9)
    transpose_jacobian    I          J M^-1 J^T K
    velocity_controller1  I          -  (servo bandwidth kv)
    velocity_controller2  J J^T      -

For the estimated-inertia law this is dx'' + (alpha + lambda_c) dx' + alpha lambda_c dx = 0
per axis, poles -alpha and -lambda_c (Theorem 3). Dropped: C s and J' s (second order in
the errors at fixed reference speed) and the motion of q, which makes J, M and hence the
poles of the coupled laws drift along a run.

The sampled loop follows the master's exchange order (docs/step-contract.md): y_k is sampled at t_k,
the law computes u_k from it at once, u_k is held over [t_k, t_k + h]. The plant is
discretised with a zero-order hold (``control.c2d(..., "zoh")``) and closed with the same
static feedback, without extra delay: A_k = Phi - Gamma F. For torque laws the hold is on
the *task* acceleration here, on the joint torque in the plant: :func:`held_torque_jerk`
measures what that neglects.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import control
import numpy as np


TORQUE_LAWS = ("estimated_inertia", "controller1", "controller2", "transpose_jacobian")
VELOCITY_LAWS = ("velocity_controller1", "velocity_controller2")


@dataclass(frozen=True)
class Servo:
    """The plant's joint-velocity servo, qdd = kv (u - qd) + ki int(u - qd) (docs/plant.md).

    ``kv = None`` stands for an ideal velocity source (qd = u).
    """

    kv: float | None
    ki: float = 0.0


@dataclass(frozen=True)
class TaskLoop:
    """A law's frozen-configuration certainty-equivalence model: u = G r - F z.

    Attributes
    ----------
    law : str
        The law's name.
    n : int
        Task coordinates.
    plant : control.StateSpace
        Continuous plant; state z = [x (m), v (m/s)] (plus the servo integral for a PI
        servo), input u (task acceleration m/s2 or task velocity command m/s), output x.
    F : (n, nz) ndarray
        State feedback.
    G : (n, 3n) ndarray
        Gain on the reference r = [x_d, xd_d, xdd_d].
    """

    law: str
    n: int
    plant: control.StateSpace
    F: np.ndarray
    G: np.ndarray

    def _output(self):
        nz = self.plant.nstates
        C = np.zeros((self.n, nz))
        C[:, :self.n] = np.eye(self.n)
        D = np.zeros((self.n, 3 * self.n))
        D[:, :self.n] = -np.eye(self.n)
        return C, D

    def closed_loop(self) -> control.StateSpace:
        """Continuous closed loop from r to the error dx = x - x_d."""
        A, B = self.plant.A, self.plant.B
        return control.ss(A - B @ self.F, B @ self.G, *self._output())

    def sampled(self, h: float) -> control.StateSpace:
        """The loop the master runs: ZOH plant at period ``h`` (s), feedback at once."""
        Ad, Bd = _zoh(self.plant, h)
        return control.ss(Ad - Bd @ self.F, Bd @ self.G, *self._output(), h)

    def sampled_matrix(self, h: float) -> np.ndarray:
        """The state matrix of :meth:`sampled` (its poles are its eigenvalues), without the
        rest of the system."""
        Ad, Bd = _zoh(self.plant, h)
        return Ad - Bd @ self.F

    def discretised(self, h: float) -> control.StateSpace:
        """The continuous closed loop itself sampled (ZOH on r): poles exp(s h)."""
        _positive("h", h)
        return control.c2d(self.closed_loop(), h, method="zoh")

    def state(self, x, v) -> np.ndarray:
        """Plant state for task position ``x`` (m) and velocity ``v`` (m/s)."""
        z = np.zeros(self.plant.nstates)
        z[:self.n], z[self.n:2 * self.n] = x, v
        return z


def _zoh(plant: control.StateSpace, h: float) -> tuple[np.ndarray, np.ndarray]:
    """(Phi, Gamma) of ``control.c2d(plant, h, "zoh")``, computed once per plant and period
    (the laws' task-space plants are few: a double integrator or the servo's, per size)."""
    _positive("h", h)
    A, B = np.asarray(plant.A, float), np.asarray(plant.B, float)
    return _zoh_of(A.tobytes(), A.shape, B.tobytes(), B.shape, float(h))


@functools.lru_cache(maxsize=64)
def _zoh_of(A: bytes, a_shape, B: bytes, b_shape, h: float):
    A = np.frombuffer(A).reshape(a_shape)
    B = np.frombuffer(B).reshape(b_shape)
    n, m = B.shape
    Pd = control.c2d(control.ss(A, B, np.eye(n), np.zeros((n, m))), h, method="zoh")
    Ad, Bd = np.array(Pd.A, float), np.array(Pd.B, float)
    Ad.flags.writeable = Bd.flags.writeable = False
    return Ad, Bd


def _positive(name: str, value: float) -> float:
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name}: expected a positive number, got {value!r}")
    return float(value)


def torque_loop(alpha_P, Lam, law: str = "torque") -> TaskLoop:
    """Computed-torque model: x'' = u, u = xdd_d - (alpha P + Lam) dx' - Lam alpha P dx."""
    alpha_P, Lam = np.atleast_2d(alpha_P), np.atleast_2d(Lam)
    n = alpha_P.shape[0]
    Kp, Kv = Lam @ alpha_P, alpha_P + Lam
    return TaskLoop(law, n, _double_integrator(n), np.hstack([Kp, Kv]),
                    np.hstack([Kp, Kv, np.eye(n)]))


@functools.lru_cache(maxsize=16)
def _double_integrator(n: int) -> control.StateSpace:
    """x'' = u in n task coordinates, state [x, x'], output x (shared: never modified)."""
    I, Z = np.eye(n), np.zeros((n, n))
    return control.ss(np.block([[Z, I], [Z, Z]]), np.vstack([Z, I]), np.hstack([I, Z]), Z)


def velocity_loop(alpha_P, servo: Servo, law: str = "velocity") -> TaskLoop:
    """Velocity-command model: u = xd_d - alpha P dx through the plant's servo."""
    alpha_P = np.atleast_2d(alpha_P)
    n = alpha_P.shape[0]
    I, Z = np.eye(n), np.zeros((n, n))
    if servo.kv is None:
        plant = control.ss(Z, I, I, Z)
        return TaskLoop(law, n, plant, alpha_P, np.hstack([alpha_P, I, Z]))
    kv = _positive("servo kv", servo.kv)
    if servo.ki:
        A = np.block([[Z, I, Z], [Z, -kv * I, servo.ki * I], [Z, -I, Z]])
        B = np.vstack([Z, kv * I, I])
    else:
        A, B = np.block([[Z, I], [Z, -kv * I]]), np.vstack([Z, kv * I])
    plant = control.ss(A, B, np.hstack([I, np.zeros((n, A.shape[0] - n))]), Z)
    F = np.hstack([alpha_P, np.zeros((n, A.shape[0] - n))])
    return TaskLoop(law, n, plant, F, np.hstack([alpha_P, I, Z]))


def null_damping_matrix(J, K_null) -> np.ndarray:
    """D = K_null - J^T (J K_null^-1 J^T)^-1 J, the transpose-Jacobian law's damping of s on
    a redundant arm (controller/laws/kernels/redundancy.py); 0 for K_null = 0. It has no
    task-space part in this model: D K_null^-1 J^T = 0."""
    K_null = np.asarray(K_null, dtype=float)
    if not np.any(K_null):
        return np.zeros_like(K_null)
    J = np.asarray(J, dtype=float)
    return K_null - J.T @ np.linalg.solve(J @ np.linalg.solve(K_null, J.T), J)


def task_gains(law: str, params, model, a_d, a_k, q):
    """(alpha P, Lam) of ``law`` at the configuration ``q`` (rad); Lam is None for
    velocity laws. See the module docstring for the table."""
    if law not in TORQUE_LAWS + VELOCITY_LAWS:
        raise ValueError(f"unknown law {law!r}; expected one of "
                         f"{list(TORQUE_LAWS + VELOCITY_LAWS)}")
    q = np.asarray(q, dtype=float)
    J = model.jacobian(q, np.asarray(a_k, float))
    coupled = law in ("controller2", "velocity_controller2")
    alpha_P = params.alpha * (J @ J.T if coupled else np.eye(model.m))
    if law in VELOCITY_LAWS:
        return alpha_P, None
    if law == "estimated_inertia":
        return alpha_P, params.lambda_c * np.eye(model.m)
    M = model.inertia(q, np.asarray(a_d, float))
    if law == "transpose_jacobian":
        return alpha_P, J @ np.linalg.solve(M, J.T) @ params.K
    # J^-1, or the right pseudo-inverse of a redundant arm (its s has no task-space part
    # in J's null space)
    return alpha_P, J @ np.linalg.solve(M, params.K) @ np.linalg.pinv(J)


def frozen_loop(law: str, params, model, a_d, a_k, q, servo: Servo | None = None) -> TaskLoop:
    """The certainty-equivalence model of ``law`` at the configuration ``q`` (rad).

    Parameters
    ----------
    law : str
        One of :data:`TORQUE_LAWS` or :data:`VELOCITY_LAWS`.
    params : NamedTuple
        The law's parameters (``alpha``; ``K`` or ``lambda_c`` for torque laws).
    model : RobotModel
    a_d, a_k : array_like
        The true parameters (the estimates equal them: certainty equivalence).
    q : (n,) array_like
    servo : Servo, optional
        Required for velocity laws.

    Raises
    ------
    ValueError
        For an unknown law, or a velocity law without ``servo``.
    """
    alpha_P, Lam = task_gains(law, params, model, a_d, a_k, q)
    if Lam is not None:
        return torque_loop(alpha_P, Lam, law)
    if servo is None:
        raise ValueError(f"{law}: a velocity law's model needs the plant's servo")
    return velocity_loop(alpha_P, servo, law)


def decay_rate(poles, dt: float | None = None) -> float:
    """Slowest decay rate (1/s) of s-plane poles, or of z-plane poles of period ``dt``."""
    poles = np.asarray(poles, dtype=complex)
    rates = -poles.real if dt is None else -np.log(np.abs(poles)) / dt
    return float(np.min(rates))


def reference_samples(trajectory, t) -> np.ndarray:
    """Rows r_k = [x_d, xd_d, xdd_d] at the times ``t`` (s), in the model's m task
    coordinates.

    Position rows are the trajectory's own. An orientation task's coordinates are the
    rotation vector of R R_d^T, the task error the laws feed back, and its rates are the
    angular velocity and acceleration: the held orientation R_d is the origin of its three
    coordinates, so the reference's quaternion becomes three zeros (and its rates stay zero).
    Linearised at R = R_d, the rotation vector's rate is the angular velocity.
    """
    rows = np.asarray(trajectory.sample(np.asarray(t, dtype=float)))
    if getattr(trajectory, "orientation", None) is None:
        return rows
    mp = trajectory.n
    return np.hstack([rows[:, :mp], np.zeros((len(rows), 3)), rows[:, mp + 4:]])


def tracking_error(sampled: control.StateSpace, r: np.ndarray, z0) -> np.ndarray:
    """Error rows dx_k (m) of the sampled loop driven by the reference rows ``r`` from z0."""
    steps = np.arange(r.shape[0]) * sampled.dt
    resp = control.forced_response(sampled, steps, r.T, np.asarray(z0, dtype=float))
    return np.atleast_2d(resp.outputs).T


def circle_floor(sys: control.StateSpace, omega: float, radius: float,
                 positions: int | None = None) -> float:
    """RMS steady error (m) on a planar circle, from the frequency response at ``omega``.

    The reference is x_d = Re(X e^{j omega t}), X = radius [1, -j, 0, ...]; the steady error
    is Re(E e^{j omega t}) with E = H(e^{j omega h}) R (or H(j omega) for continuous sys), and
    its RMS over a period is |E| / sqrt(2). At the sample instants only, for sampled loops.
    ``positions`` keeps the first that many error rows (an orientation task's rotation rows,
    in rad, stay out of a floor in m).
    """
    n = sys.noutputs
    X = np.zeros(n, dtype=complex)
    X[0], X[1] = radius, -1j * radius
    R = np.concatenate([X, 1j * omega * X, -omega**2 * X])
    arg = 1j * omega if sys.isctime() else np.exp(1j * omega * sys.dt)
    E = np.asarray(sys(arg)).reshape(n, 3 * n) @ R
    return float(np.linalg.norm(E[:positions]) / np.sqrt(2.0))


def held_torque_jerk(model, a_d, a_k, q, qd, tau, delta: float = 1e-5) -> np.ndarray:
    """Task-space jerk (m/s3) of the true plant itself while the torque ``tau`` is held.

    The sampled model holds the task acceleration constant over a step; the plant holds the
    joint torque, under which x'' = J M^-1 (tau - C qd - g) + J' qd still changes. This is its
    rate of change along the motion (central difference over +-delta s), the part of the
    within-step motion the linear model leaves out.
    """
    a_d, a_k = np.asarray(a_d, float), np.asarray(a_k, float)

    def flow(q, qd):
        M = model.inertia(q, a_d)
        rhs = tau - model.coriolis(q, qd, a_d) @ qd - model.gravity(q, a_d)
        qdd = np.linalg.solve(M, rhs)
        xdd = model.jacobian(q, a_k) @ qdd + model.jacobian_dot(q, qd, a_k) @ qd
        return qdd, xdd

    q, qd, tau = (np.asarray(v, dtype=float) for v in (q, qd, tau))
    qdd, _ = flow(q, qd)
    _, plus = flow(q + delta * qd + 0.5 * delta**2 * qdd, qd + delta * qdd)
    _, minus = flow(q - delta * qd + 0.5 * delta**2 * qdd, qd - delta * qdd)
    return (plus - minus) / (2.0 * delta)
