"""The gains ``scenario init`` writes, chosen with the linear analysis of :mod:`controller.linear`.

The design, for a task rate ``rate`` (1/s, the ``--rate`` option), along the circle's
states (q, qd, qdd) and at the start:

- alpha = rate, the task loop's pole (eq. 6); beta = BETA.
- Torque laws: an inner loop of s INNER times faster, kappa = INNER rate, the same in every
  direction at the circle's start q_s: Controller I and II, K = kappa M(q_s) (so that
  M^-1 K = kappa I there); the transpose-Jacobian baseline, the task-space
  K = kappa (J M^-1 J^T)^-1 at q_s, and on a redundant arm the null-space damping
  K_null = c kappa M(q_s), c from 1 down by SHRINK until the held check below passes; the
  estimated-inertia law, lambda_c = kappa.
- The adaptation, linearised about the circle with the regressors frozen: the dynamic
  estimates and s form M s' = -K s + Y_d a~, a~' = -Gamma_d Y_d^T s, whose natural
  frequencies are the square roots of the eigenvalues of M^-1 Y_d Gamma_d Y_d^T; the
  kinematic estimates and the task error form dx' = -alpha dx - Y_k a~_k,
  a~_k' = Gamma_k Y_k^T dx, with frequencies from Y_k Gamma_k Y_k^T. Each Gamma is a
  diagonal D scaled by gamma: D_jj = 1 / max |Y[:, j]|^2 along the circle (every column
  adapts at a comparable rate), gamma such that the largest frequency along the circle is
  ADAPT_D kappa (dynamic) or ADAPT_K alpha (kinematic).
- The check: the law's certainty-equivalence loop (:func:`controller.linear.frozen_loop`),
  sampled at STEP with the hold and no delay (the master's exchange order), must have every
  pole inside the disc of radius exp(-MARGIN alpha STEP) at every point of the circle and at
  the start (the error decays at no less than MARGIN of the designed rate in every
  direction); for the transpose-Jacobian law on a redundant arm, whose task-space model does
  not see J's null space, also s's loop with the torque held, s+ = (I - h M^-1 F) s (F its
  feedback J^T K J + D, on J_hat = J(q, a_k) and J(q, ahat_k(0))), inside the same disc at
  every excited state (F is kappa M at q_s with c = 1; away from q_s and with J_hat off, a
  constant task-space K is not); below c = NULL_FLOOR kappa is lowered instead; and
  the sampled adaptive loop of s and a~_d (the hold on s's input, forward
  Euler on the estimates, as the law integrates them) no pole outside the unit disc. If a
  check fails, kappa (torque laws), c or gamma is lowered by SHRINK, down to KAPPA_FLOOR
  alpha;
  if none passes, the law is refused for this arm with the reason.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from controller import linear
from robocosim.errors import ScenarioError

STEP = 0.005
BETA = 0.5
INNER = 40.0
ADAPT_D = 0.5
ADAPT_K = 1.0
MARGIN = 0.5
#: Joint rates (rad/s or m/s) and accelerations of the excited states, and the largest ratio
#: of two adaptation gains.
SPEED, ACCEL = 0.5, 2.5
#: Regularisation of the information matrices, relative to their largest eigenvalue.
REGULAR = 1e-3
SHRINK = 0.7
KAPPA_FLOOR = 2.0
#: The smallest K_null, as a fraction of kappa M(q_s), tried before kappa is lowered.
NULL_FLOOR = 0.01
#: The laws of (a8) and (a10), whose task loop is alpha J J^T.
MIXED = ("controller2", "velocity_controller2")
#: How much slower than the inner loop (kappa, or the servo) the task loop's fastest
#: direction is kept.
SEPARATION = 4.0
#: Gains tried before a law is refused.
MAX_TRIES = 40
#: The factor of each level of gains scenario init falls back to (choose).
LEVEL = 0.7
#: The estimated-inertia law's start: ahat_d = (1 - EI_MISMATCH) a_d (dynamic_mismatch).
EI_MISMATCH = 0.5
#: lambda_c h of the estimated-inertia law at most: its sampled s loop, s+ = (1 - lambda_c h r) s
#: where M_hat = r M in some direction, stays stable for estimates up to r = 2 / 0.25 = 8
#: times the truth in every direction while they adapt.
EI_STEP_GAIN = 0.25
#: The plant's joint-velocity servo (fmus/plant/model.c's default servo_kv, 1/s).
SERVO_KV = 200.0


@dataclass(frozen=True)
class Chosen:
    """The gains (a law table's entries), the largest sampled pole magnitude found along
    the circle, its bound, and a note for the scenario's description."""

    gains: dict
    radius: float
    bound: float
    note: str


def excited_states(states, start=None, seed: int = 7):
    """The circle's states and, at each of its configurations, one with random joint rates
    (SPEED rad/s or m/s) and accelerations (ACCEL): what a transient may reach. ``start``,
    (s0, qdd0), adds at each configuration the state of the start's transient: joint rates
    s0 and accelerations qdd0 (the estimated-inertia law's regressor sees lambda_c s)."""
    rng = np.random.default_rng(seed)
    out = list(states)
    for q, qd, _ in states:
        out.append((q, rng.normal(0.0, SPEED, qd.size), rng.normal(0.0, ACCEL, qd.size)))
    if start is not None:
        s0, qdd0 = start
        out += [(q, s0, qdd0) for q, _, _ in states]
    return out


def _information_gain(infos, omega: float) -> np.ndarray:
    """omega^2 (F + REGULAR lambda_max(F) I)^-1 with F the mean of ``infos``: every excited
    direction of the estimates adapts at about the same rate."""
    F = np.mean(infos, axis=0)
    F = 0.5 * (F + F.T)
    top = float(np.linalg.eigvalsh(F)[-1]) if F.size else 0.0
    if not top > 0:
        return np.zeros_like(F)
    G = omega ** 2 * np.linalg.inv(F + REGULAR * top * np.eye(F.shape[0]))
    return 0.5 * (G + G.T)


def _dynamic_gain(model, states, Ms, omega: float) -> np.ndarray:
    """Gamma_d: the s loop's adaptation at about ``omega`` rad/s (module docstring)."""
    Yd = [model.Y_d(q, qd, qd, qdd) for q, qd, qdd in states]
    return _information_gain([Y.T @ np.linalg.solve(M, Y) for M, Y in zip(Ms, Yd)], omega)


def _kinematic_gain(model, states, omega: float) -> np.ndarray:
    """Gamma_k: the task loop's adaptation at about ``omega`` rad/s (position rows: the
    orientation rows of Y_k are zero)."""
    Yk = [model.Y_k(q, qd)[:model.m_pos] for q, qd, _ in states]
    return _information_gain([Y.T @ Y for Y in Yk], omega)


def _s_matrix(spec, model, q, M, gains: dict, a_k) -> np.ndarray:
    """-M^-1 (the law's feedback on s) at q with exact parameters: -M^-1 K (Controllers I
    and II), -lambda_c I (estimated inertia), -M^-1 (J^T K J + D) (transpose Jacobian; D
    its null-space damping, none on a square task)."""
    if spec.name == "estimated_inertia":
        return -float(gains["lambda_c"]) * np.eye(model.n)
    K = np.asarray(gains["K"], dtype=float)
    if spec.name == "transpose_jacobian":
        J = model.jacobian(q, a_k)
        K = J.T @ K @ J
        if "K_null" in gains:
            K = K + linear.null_damping_matrix(J, gains["K_null"])
    return -np.linalg.solve(M, K)


def _held_radius(spec, model, states, Ms, gains: dict, estimates) -> float:
    """The largest |z| of s's loop with the torque held over a step, I + h (-M^-1 F), along
    ``states``, with F built on J(q, a) for each kinematic estimate a of ``estimates`` (the
    true a_k and the start's: the law feeds back through J_hat)."""
    return max(float(np.abs(np.linalg.eigvals(
        np.eye(model.n) + STEP * _s_matrix(spec, model, q, M, gains, a))).max())
        for (q, _, _), M in zip(states, Ms) for a in estimates)


def _adaptive_radius(spec, model, states, Ms, gains: dict, a_k) -> float:
    """The largest pole magnitude of the sampled loop of s and a~_d along ``states``:
    M s' = -(feedback) s + Y_d a~_d with a~_d held over the step, then the Euler step
    a~_d -= h Gamma_d Y_d^T s, as the law integrates it."""
    Gamma_d = np.asarray(gains["Gamma_d"], dtype=float)
    worst = 0.0
    n = model.n
    for (q, qd, qdd), M in zip(states, Ms):
        Y = model.Y_d(q, qd, qd, qdd)
        p = Y.shape[1]
        big = np.zeros((n + p, n + p))
        big[:n, :n] = _s_matrix(spec, model, q, M, gains, a_k)
        big[:n, n:] = np.linalg.solve(M, Y)
        E = scipy.linalg.expm(big * STEP)
        Phi = np.eye(n + p)
        Phi[:n, :] = E[:n, :]
        Phi[n:, :n] = -STEP * (Gamma_d @ Y.T)
        worst = max(worst, float(np.abs(np.linalg.eigvals(Phi)).max()))
    return worst


def _alpha(spec, model, a_k, states, rate: float, inner: float) -> tuple[float, float]:
    """(alpha, the slowest task direction's rate): (rate, rate), or for the laws of (a8)
    (alpha P, P = J J^T) alpha = rate / min lambda_min(J J^T) along the circle, so that the
    slowest task direction has the rate, unless the fastest, alpha max lambda_max(J J^T),
    would then come within SEPARATION of the inner loop's rate ``inner`` (kappa, or the
    servo's): then alpha is lowered to keep that separation, and the slowest direction is
    slower than asked."""
    if spec.name not in MIXED:
        return rate, rate
    eig = [np.linalg.eigvalsh(model.jacobian(q, a_k) @ model.jacobian(q, a_k).T)
           for q, _, _ in states]
    low, high = min(float(e[0]) for e in eig), max(float(e[-1]) for e in eig)
    alpha = min(rate / low, inner / (SEPARATION * high))
    return alpha, alpha * low


def _kinematic_radius(spec, model, states, gains: dict, a_k) -> float:
    """The largest pole magnitude of the sampled loop of dx and a~_k along ``states``
    (position rows, exact dynamics: s = 0):

    - eq. (13) (Controller I, the estimated-inertia and transpose-Jacobian laws, the first
      velocity scheme): dx' = -alpha dx - Y_k a~_k, and the Euler step
      a~_k += h Gamma_k Y_k^T ((1 - beta) dx - (beta / alpha) Y_k a~_k);
    - eq. (a10) (Controller II and the second velocity scheme): dx' = -alpha J J^T dx -
      Y_k a~_k, and a~_k += h Gamma_k Y_k^T dx;

    dx over the step with a~_k held (the hold of the command).
    """
    alpha, Gamma_k = float(gains["alpha"]), np.asarray(gains["Gamma_k"], dtype=float)
    beta = float(gains.get("beta", 0.0))
    mixed = spec.name in MIXED
    worst = 0.0
    m, p = model.m_pos, model.n_ak
    for q, qd, _ in states:
        Y = model.Y_k(q, qd)[:m]
        J = model.jacobian(q, a_k)[:m]
        big = np.zeros((m + p, m + p))
        big[:m, :m] = -alpha * (J @ J.T if mixed else np.eye(m))
        big[:m, m:] = -Y
        E = scipy.linalg.expm(big * STEP)
        Phi = np.eye(m + p)
        Phi[:m, :] = E[:m, :]
        if mixed:
            Phi[m:, :m] = STEP * (Gamma_k @ Y.T)
        else:
            Phi[m:, :m] = STEP * (1.0 - beta) * (Gamma_k @ Y.T)
            Phi[m:, m:] -= STEP * (beta / alpha) * (Gamma_k @ Y.T @ Y)
        worst = max(worst, float(np.abs(np.linalg.eigvals(Phi)).max()))
    return worst


def _gains(spec, model, a_d, a_k, q_s, states, Ms, kappa: float, alpha: float,
           omega_d: float, omega_k: float, null_scale: float) -> dict:
    M_s = model.inertia(q_s, a_d)
    M_s = 0.5 * (M_s + M_s.T)
    J = model.jacobian(q_s, a_k)
    values = {"alpha": alpha, "beta": BETA, "lambda_c": kappa,
              "Gamma_d": _dynamic_gain(model, states, Ms, omega_d).tolist(),
              "Gamma_k": _kinematic_gain(model, states, omega_k).tolist()}
    if spec.name == "transpose_jacobian":
        task_mass = np.linalg.inv(J @ np.linalg.solve(M_s, J.T))
        values["K"] = (kappa * 0.5 * (task_mass + task_mass.T)).tolist()
        if model.redundant:
            values["K_null"] = (null_scale * kappa * M_s).tolist()
    else:
        values["K"] = (kappa * M_s).tolist()
    return {g.name: values[g.name] for g in spec.gains if g.name in values}


def _largest_pole(spec, model, a_d, a_k, gains: dict, qs) -> float:
    params = spec.make_params(model, **gains, **({"null_space": {"kind": "damping"}}
                                                 if model.redundant else {}))
    servo = linear.Servo(SERVO_KV)
    worst = 0.0
    for q in qs:
        loop = linear.frozen_loop(spec.name, params, model, a_d, a_k, q, servo)
        worst = max(worst, float(np.abs(np.linalg.eigvals(loop.sampled_matrix(STEP))).max()))
    return worst


def start_transient(spec, model, a_d, a_k, q0, states, alpha: float, kappa: float,
                    mismatch: float):
    """(s0, qdd0): the joint rates the start asks for and the accelerations the law's
    regressor sees with them, to first order in dq = q0 - q_s (dx = J dq, qd = 0 at the
    start):

    - s0 = alpha P dq - qd_s, from qr_d = J^-1 (xd_d - alpha dx) (P = I) or
      J^-1 xd_d - alpha J^T dx (P = J^T J, the laws of (a8));
    - qdd0 = alpha P s0, qr_dd's answer to the rate the loop of s gives the arm; for the
      estimated-inertia law (whose regressor sees qr_dd - lambda_c s) also kappa s0 and the
      acceleration of the start's dynamic mismatch: the estimates off by the fraction
      ``mismatch`` of a_d leave the torque M^-1 Y_d a~_d unbalanced, against a feedback of
      (1 - mismatch) lambda_c M.
    """
    q_s, qd_s, qdd_s = states[0]
    dq = np.asarray(q0, float) - q_s
    J = model.jacobian(q_s, a_k)
    P = J.T @ J if spec.name in MIXED else np.eye(model.n)
    s0 = alpha * (P @ dq) - qd_s
    if not float(np.linalg.norm(s0)) > 0:
        return None
    qdd0 = alpha * (P @ s0)
    if spec.name != "estimated_inertia":
        return s0, qdd0
    M = model.inertia(q_s, a_d)
    torque = model.Y_d(q_s, qd_s, qd_s, qdd_s) @ np.asarray(a_d, float)
    unbalanced = np.linalg.solve(M, torque) * mismatch / max(1.0 - mismatch, 1e-3)
    return s0, qdd0 + kappa * s0 + unbalanced


def dynamic_mismatch(spec) -> float:
    """The fraction of a_d the start's dynamic estimates miss: all of it (ahat_d = 0, as in
    the paper), except for the estimated-inertia law, whose feedback lambda_c M_hat is none
    at all from ahat_d = 0 (an arm under gravity falls until the estimates grow): it
    starts from (1 - EI_MISMATCH) a_d, whose M_hat is (1 - EI_MISMATCH) M, positive
    definite."""
    return EI_MISMATCH if spec.name == "estimated_inertia" else 1.0


def choose(spec, model, a_d, a_k, q0, states, options, level: int = 0,
           ahat_k=None) -> Chosen:
    """The gains of ``spec`` for ``model`` along the circle ``states`` (see the module
    docstring); ScenarioError when none pass the check. ``level`` k starts from gains
    LEVEL^k of the design's (kappa and both adaptations): what scenario init tries when the
    run of the design's scenario does not converge. ``ahat_k`` is the start's kinematic
    estimate (the held check's second J_hat; a_k when None)."""
    asked = float(options.rate)
    mismatch = dynamic_mismatch(spec)
    q_s = states[0][0]
    qs = [q0] + [q for q, _, _ in states]
    circle = states
    torque = spec.command == "torque"
    kappa = INNER * asked
    if spec.name == "estimated_inertia":
        kappa = min(kappa, EI_STEP_GAIN / STEP)
    kappa *= LEVEL ** level
    shrink_d = shrink_k = LEVEL ** level
    null_scale = 1.0
    held_checked = spec.name == "transpose_jacobian" and model.redundant
    estimates = [a_k] if ahat_k is None else [a_k, np.asarray(ahat_k, float)]
    for _ in range(MAX_TRIES):
        # the velocity laws' inner loop is the plant's servo, in the frozen loop's model
        alpha, rate = _alpha(spec, model, a_k, circle, asked, kappa if torque else np.inf)
        bound = float(np.exp(-MARGIN * rate * STEP))
        excited = excited_states(circle, start_transient(spec, model, a_d, a_k, q0, circle,
                                                         alpha, kappa, mismatch))
        Ms = [model.inertia(q, a_d) for q, _, _ in excited]
        gains = _gains(spec, model, a_d, a_k, q_s, excited, Ms, kappa, alpha,
                       ADAPT_D * kappa * shrink_d, ADAPT_K * rate * shrink_k, null_scale)
        # the checks in the order their failures are acted on: one that fails decides
        # this try, and the ones after it are not needed
        def adaptive_radius():
            return (_adaptive_radius(spec, model, excited, Ms, gains, a_k)
                    if spec.adapts_dynamics else 0.0)

        def kinematic_radius():
            return _kinematic_radius(spec, model, excited, gains, a_k)
        radius = _largest_pole(spec, model, a_d, a_k, gains, qs)
        held = adaptive = kinematic = None
        if radius <= bound:
            held = (_held_radius(spec, model, excited, Ms, gains, estimates) if held_checked
                    else 0.0)
        if held is not None and held <= bound:
            adaptive = adaptive_radius()
        if adaptive is not None and adaptive <= 1.0 + 1e-9:
            kinematic = kinematic_radius()
        if kinematic is not None and kinematic <= 1.0 + 1e-9:
            inner = f"kappa {kappa:.3g} /s, " if torque else ""
            if held_checked:
                inner += (f"K_null = {null_scale:.3g} kappa M(q_s) (s's held loop within "
                          f"|z| <= {held:.4f}), ")
            slow = (f" (alpha J J^T from {rate:.3g} /s: its spread keeps the fastest below "
                    f"1/{SEPARATION:g} of the inner loop)" if rate < asked * (1 - 1e-9) else "")
            note = (f"gains by the linear analysis: task rate {rate:.3g} /s{slow}, "
                    f"{inner}sampled poles "
                    f"within |z| <= {radius:.4f} (bound {bound:.4f}) along the circle, "
                    f"adaptive loops within {max(adaptive, kinematic):.6f}")
            return Chosen(gains, radius, bound, note)
        if radius > bound:
            if not torque or kappa * SHRINK < KAPPA_FLOOR * asked:
                _refuse(spec, model, asked, f"its sampled certainty-equivalence loop at "
                        f"{STEP} s has a pole of magnitude {radius:.4f} somewhere on the "
                        f"circle, above the bound {bound:.4f}")
            kappa *= SHRINK
        elif held > bound:
            if null_scale * SHRINK >= NULL_FLOOR:
                null_scale *= SHRINK
            elif kappa * SHRINK < KAPPA_FLOOR * asked:
                _refuse(spec, model, asked, f"its loop of s with the torque held has a pole "
                        f"of magnitude {held:.4f}, above the bound {bound:.4f}, at every "
                        f"K_null down to {NULL_FLOOR:g} kappa M")
            else:
                kappa, null_scale = kappa * SHRINK, 1.0
        elif adaptive > 1.0 + 1e-9:
            shrink_d *= SHRINK
        else:
            shrink_k *= SHRINK
    # the last try failed on an adaptive loop: both are named
    adaptive = adaptive_radius() if adaptive is None else adaptive
    kinematic = kinematic_radius() if kinematic is None else kinematic
    _refuse(spec, model, asked, f"its sampled adaptive loops stay unstable after "
            f"{MAX_TRIES} smaller gains (largest pole {max(adaptive, kinematic):.4f})")


def _refuse(spec, model, rate: float, why: str):
    raise ScenarioError(f"scenario init: {spec.name} cannot be made to converge on "
                        f"{model.name} at --rate {rate:g}: {why}; expected a lower --rate")
