"""Closed-form position-only IK of a chain frame with the waist and the wrist joints held.

With the waist ``t1`` and the wrist joints ``t5``, ``t6`` fixed, the point ``tool`` m along the
tool axis from the wrist centre (0 = "ee", 0.15 = "tcp") is

    p = a1 (c~1, s~1, 0) + X u + (d3 + d5) v - Z e_z,
    X + iZ = a3 e^{i t3} + a4 e^{i t34} + tool e^{i t345} = a3 e^{i t3} + L e^{i (t34 + beta)}

with ``L e^{i beta} = a4 + tool e^{i t5}``, ``u = (c_phi, s_phi, 0)``, ``v = (-s_phi, c_phi, 0)``.
The horizontal part ``h = p_xy - a1 (c~1, s~1) = R2(phi) (X, d3 + d5)`` gives
``X = +-sqrt(|h|^2 - (d3 + d5)^2)`` and ``phi``; the planar two-link arm (a3, L) gives ``t3``
and ``t4 + beta`` (elbow up/down): up to 4 branches. The right arm is solved as the mirrored left
arm with the waist negated (:mod:`yori.robot.dh`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from yori.exceptions import InvalidInputError
from yori.planning.ik.analytic import (
    AnalyticSolution,
    Convention,
    build_solution,
    chain_limits,
    check_convention,
    to_convention,
)
from yori.planning.ik.limits import check_arm
from yori.robot.dh import A1, A3, A4, D3, D5, MIRROR, THETA_OFFSET

__all__ = ["solve_analytic_position"]


def solve_analytic_position(
    arm: str,
    position: ArrayLike,
    q_hold: ArrayLike,
    tool: float = 0.0,
    convention: Convention = "model",
    *,
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    reach_tol: float = 1e-10,
) -> AnalyticSolution:
    """All solutions placing the point ``tool`` m along z6 at ``position`` (body frame).

    ``q_hold`` are 6 chain joints in ``convention``; its waist (index 0) and wrist joints
    (indices 4, 5) are kept, the shoulder yaw, shoulder pitch and elbow are solved.
    """
    check_arm(arm)
    check_convention(convention)
    p = np.asarray(position, dtype=float).reshape(-1)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise InvalidInputError(f"IK target position must be 3 finite numbers, got {p}")
    hold = to_convention(q_hold, convention, "dh")
    if arm == "right":
        p = MIRROR[:3, :3] @ p
        hold[0] = -hold[0]
    t1, t5, t6 = float(hold[0]), float(hold[4]), float(hold[5])
    tt1 = t1 + THETA_OFFSET
    h = p[:2] - A1 * np.array([math.cos(tt1), math.sin(tt1)])
    dd = D3 + D5
    h2 = float(h @ h) - dd * dd
    lo, hi = chain_limits(arm, lower, upper)
    if h2 < -reach_tol:
        reason = (
            f"point {math.hypot(*h):.4f} m from the shoulder axis, inside the {abs(dd)} m offset"
        )
        return build_solution(arm, [], reason, convention, lo, hi)
    A4e = complex(A4, 0.0) + tool * complex(math.cos(t5), math.sin(t5))
    L, beta = abs(A4e), math.atan2(A4e.imag, A4e.real)
    raw = []
    reasons = []
    for sign in (1, -1):
        X = sign * math.sqrt(max(h2, 0.0))
        phi = math.atan2(h[1], h[0]) - math.atan2(dd, X)
        Z = -p[2]
        c4 = (X * X + Z * Z - A3 * A3 - L * L) / (2.0 * A3 * L)
        if abs(c4) > 1.0 + reach_tol:
            reasons.append(
                f"shoulder-point distance {math.hypot(X, Z):.4f} m outside "
                f"[{abs(A3 - L):.4f}, {A3 + L:.4f}] m"
            )
            continue
        c4 = max(-1.0, min(1.0, c4))
        for elbow in (1, -1):
            t4p = elbow * math.acos(c4)
            t3 = math.atan2(Z, X) - math.atan2(L * math.sin(t4p), A3 + L * c4)
            th = np.array([t1, phi - t1, t3, t4p - beta, t5, t6])
            raw.append((th, 1 if math.cos(t3 + t4p - beta + t5) >= 0 else -1, sign, elbow, False))
    return build_solution(arm, raw, "; ".join(dict.fromkeys(reasons)), convention, lo, hi)
