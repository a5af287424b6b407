"""The raw closed-form branches of the left arm's ``0T6 = T`` (the derivation: :mod:`.analytic`).

Plain-float math on the 3x3 rotation and the wrist centre as nested lists: for the handful of
numbers one pose has, Python's ``math`` beats numpy's per-call overhead many times over, and it
gives the same bits on every machine (numpy's vectorised ``sin``/``atan2`` may differ in the last
ulp from ``math``'s). Each branch is a tuple ``(theta, wrist, shoulder, elbow, singular)`` of
left-arm DH angles and its sign choices, in the order the solver reports them: wrist +1 before
-1, shoulder ``asin(k)`` before ``pi - asin(k)``, elbow +1 before -1.
"""

from __future__ import annotations

import math

from yori.robot.dh import A1, A3, A4, D3, D5, THETA_OFFSET

__all__ = ["Raw", "left_dh_branches", "position_branches"]

#: (left-arm DH theta, wrist sign, shoulder sign, elbow sign, singular)
Raw = tuple[tuple[float, ...], int, int, int, bool]

_PI = math.pi
_D35 = D3 + D5
_A3A3 = A3 * A3
_A4A4 = A4 * A4
_DEN4 = 2.0 * A3 * A4
_sin, _cos, _asin, _acos, _atan2 = math.sin, math.cos, math.asin, math.acos, math.atan2

#: t6 offsets (rad) tried at a wrist singularity when ``singular_t6`` leaves the position out of
#: reach: 0, +1, -1, +2, -2, ... 180 degrees.
SINGULAR_SCAN: tuple[float, ...] = (0.0,) + tuple(
    math.radians(float(s * d)) for d in range(1, 181) for s in (1, -1)
)


def phi_from_t6(R: list[list[float]], t6: float) -> float:
    """``phi`` from ``R Rz(-t6) e_y = (s_phi, -c_phi, 0)``."""
    s6, c6 = _sin(t6), _cos(t6)
    b0 = s6 * R[0][0] + c6 * R[0][1]
    b1 = s6 * R[1][0] + c6 * R[1][1]
    return _atan2(b0, -b1)


def position_branches(
    p: list[float],
    sigma: int,
    psi: float,
    t6: float,
    phi: float,
    singular: bool,
    reach_tol: float,
    reasons: list[str],
) -> list[Raw]:
    """Shoulder x elbow branches for a known wrist (psi, t6, phi); appends why none to
    ``reasons``."""
    cphi, sphi = _cos(phi), _sin(phi)
    pv = -sphi * p[0] + cphi * p[1]
    pu = cphi * p[0] + sphi * p[1]
    lim = 1.0 + reach_tol
    k = (_D35 - pv) / A1
    if abs(k) > lim:
        reasons.append(f"wrist sign {sigma:+d}: lateral offset needs |sin(~t2)| <= 1, got {k:.4f}")
        return []
    a = _asin(1.0 if k > 1.0 else -1.0 if k < -1.0 else k)
    Z = -p[2]
    sols: list[Raw] = []
    for tt2 in (a, _PI - a):
        ct2 = _cos(tt2)
        X = pu - A1 * ct2
        c4 = (X * X + Z * Z - _A3A3 - _A4A4) / _DEN4
        if abs(c4) > lim:
            reasons.append(
                f"wrist sign {sigma:+d}: shoulder-wrist distance {math.hypot(X, Z):.4f} m "
                f"outside [{abs(A3 - A4):.4f}, {A3 + A4:.4f}] m"
            )
            continue
        c4 = 1.0 if c4 > 1.0 else -1.0 if c4 < -1.0 else c4
        shoulder = 1 if ct2 >= 0 else -1
        t2 = tt2 + THETA_OFFSET
        t1 = phi - t2
        a4 = _acos(c4)
        az = _atan2(Z, X)
        den = A3 + A4 * c4
        t3 = az - _atan2(A4 * _sin(a4), den)
        sols.append(((t1, t2, t3, a4, psi - t3 - a4, t6), sigma, shoulder, 1, singular))
        t4 = -a4
        t3 = az - _atan2(A4 * _sin(t4), den)
        sols.append(((t1, t2, t3, t4, psi - t3 - t4, t6), sigma, shoulder, -1, singular))
    return sols


def left_dh_branches(
    R: list[list[float]],
    p: list[float],
    reach_tol: float,
    singular_tol: float,
    singular_t6: float,
) -> tuple[list[Raw], str]:
    """Left-arm DH solutions of ``0T6 = (R, p)`` and, if none, why. ``R`` is read by
    ``R[i][j]`` for ``i, j < 3`` only (the rows of ``T`` do)."""
    r31, r32, r33 = R[2][0], R[2][1], R[2][2]
    rho = math.hypot(r31, r32)
    reasons: list[str] = []
    if rho < singular_tol:
        # Tool axis vertical: only phi -+ t6 is fixed. Take t6 = singular_t6, or the nearest
        # t6 (1 degree steps) for which the wrist centre is reachable.
        psi = _atan2(-r33, rho)
        for delta in SINGULAR_SCAN:
            t6 = singular_t6 + delta
            sols = position_branches(p, 1, psi, t6, phi_from_t6(R, t6), True, reach_tol, reasons)
            if sols:
                return sols, ""
        return [], "; ".join(dict.fromkeys(reasons))
    psi = _atan2(-r33, rho)
    t6 = _atan2(-r32, r31)
    sols = position_branches(p, 1, psi, t6, phi_from_t6(R, t6), False, reach_tol, reasons)
    psi = _atan2(-r33, -rho)
    t6 = _atan2(r32, -r31)
    sols += position_branches(p, -1, psi, t6, phi_from_t6(R, t6), False, reach_tol, reasons)
    return sols, "; ".join(dict.fromkeys(reasons))
