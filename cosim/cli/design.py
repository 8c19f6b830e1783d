"""``robocosim design --rate R | --poles P1,P2``: gains for a required convergence rate."""

from __future__ import annotations

import argparse
import sys


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "design", help="gains (alpha, lambda_c; Controller I's K) for a rate or poles",
        description="Design the estimated-inertia law's alpha and lambda_c by pole placement "
                    "on the task-space double integrator (certainty equivalence, paper "
                    "Sec. IV), show its loop sampled at --step, and the constant gain "
                    "Controller I needs for the same rate (V1 bound).")
    goal = p.add_mutually_exclusive_group(required=True)
    goal.add_argument("--rate", type=float, metavar="GAMMA",
                      help="required decay rate of |dx| (1/s): alpha = GAMMA, "
                           "lambda_c = separation * GAMMA")
    goal.add_argument("--poles", nargs="+", metavar="P",
                      help="task-axis poles -alpha and -lambda_c (1/s): --poles -10 -20 "
                           "(or --poles=-10,-20)")
    p.add_argument("--separation", type=float, default=1.0,
                   help="lambda_c / alpha with --rate (default 1: the paper's choice)")
    p.add_argument("--step", type=float, default=0.005, metavar="H",
                   help="sampling period (s) of the loop (default 0.005)")
    p.add_argument("--sampled", action="store_true",
                   help="place the poles of the sampled loop at exp(p H) instead")
    p.add_argument("--robot", default="planar2r",
                   help="robot model for Controller I's constant gain (default planar2r)")
    p.set_defaults(func=run)
    return p


def _poles(items: list[str]) -> list[float]:
    text = " ".join(items)
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise ValueError(f"--poles: expected two numbers like -10,-20, got {text!r}") from None
    if len(values) != 2:
        raise ValueError(f"--poles: expected two numbers (-alpha,-lambda_c), got {len(values)}")
    return values


def _goal(args) -> list[float]:
    if args.poles is not None:
        if args.separation != 1.0:
            raise ValueError("--separation applies to --rate, not to --poles")
        return _poles(args.poles)
    if not (args.rate > 0):
        raise ValueError(f"--rate: expected a positive rate (1/s), got {args.rate}")
    if not (args.separation >= 1):
        raise ValueError(f"--separation: expected a number >= 1, got {args.separation}")
    return [-args.rate, -args.separation * args.rate]


def _zs(values) -> str:
    return ", ".join(f"{complex(z).real:.5g}" + (f"{complex(z).imag:+.3g}j"
                                                  if abs(complex(z).imag) > 1e-12 else "")
                     for z in values)


def report(args) -> list[str]:
    """The lines ``robocosim design`` prints."""
    import numpy as np

    from controller import design, linear, robots

    poles = _goal(args)
    if not (args.step > 0):
        raise ValueError(f"--step: expected a positive period (s), got {args.step}")
    h = args.step
    d = (design.place_sampled_gains(np.exp(np.array(poles) * h), h) if args.sampled
         else design.place_gains(poles))
    sampled = linear.torque_loop(np.array([[d.alpha]]), np.array([[d.lambda_c]])).sampled(h)
    z = sorted(sampled.poles(), key=lambda v: -abs(v))
    rates = -np.log(np.abs(z)) / h
    model = robots.get(args.robot)
    a_d, _ = model.true_parameters()
    inertias = design.workspace_inertias(model, a_d)
    need = -max(poles)
    k = design.constant_gain_for_rate(need, inertias)
    how = "sampled loop placed at exp(p h)" if args.sampled else "continuous poles"
    return [
        f"estimated-inertia law (eqs. 21-22), {how}: alpha = {d.alpha:.6g} 1/s, "
        f"lambda_c = {d.lambda_c:.6g} 1/s",
        f"  task-axis feedback k_p = alpha lambda_c = {d.k_p:.6g} 1/s2, "
        f"k_v = alpha + lambda_c = {d.k_v:.6g} 1/s",
        f"  continuous poles: {-d.alpha:.6g}, {-d.lambda_c:.6g} 1/s "
        f"(Theorem 3 rate min(alpha, lambda_c) = {min(d.alpha, d.lambda_c):.6g} 1/s)",
        f"  sampled at h = {h:g} s (ZOH, no extra delay): z = {_zs(z)}, rates "
        f"{', '.join(f'{r:.4g}' for r in rates)} 1/s; exp(s h) = "
        f"{_zs(np.exp(-np.array([d.alpha, d.lambda_c]) * h))}",
        f"Controller I with constant K = k I for a rate {need:.6g} 1/s of s (V1: "
        f"lambda_min(K) / lambda_max(M)): k >= {k:.4g} N.m.s/rad, with lambda_max(M) <= "
        f"{k / need:.4g} kg.m2 over a grid of the {model.name} workspace "
        f"(true parameters); alpha = {need:.6g} 1/s",
    ]


def run(args) -> int:
    try:
        lines = report(args)
    except ValueError as exc:
        hint = ("; with --sampled a double pole is out of reach, try --separation 1.5"
                if args.sampled and "complex" in str(exc) else "")
        print(f"error: {exc}{hint}", file=sys.stderr)
        return 2
    except KeyError as exc:
        print(f"error: --robot: {exc.args[0]}", file=sys.stderr)
        return 2
    print("\n".join(lines))
    return 0
