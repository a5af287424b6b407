"""Closed-form inverse kinematics of a 6-joint chain (waist + 5 arm joints), all branches.

Derived here from eq. 2.8 (the seed's eq. 2.16 is garbled in print); every branch is checked by
``FK(IK(T)) = T`` in the tests. Notation: DH angles ``t1..t6``, ``phi = t1 + t2`` (equal to
``~t1 + ~t2``), ``psi = t3 + t4 + t5``, ``~t2 = t2 - offset``, ``c = cos``, ``s = sin``.

Orientation. Eq. 2.8 factors as ``R = Rz(phi) A(psi) Rz(t6)`` with
``A = [[s_psi, 0, c_psi], [0, -1, 0], [c_psi, 0, -s_psi]]``. Its third row
``(c_psi c6, -c_psi s6, -s_psi)`` gives ``psi = atan2(-r33, sigma sqrt(r31^2 + r32^2))`` with the
wrist sign ``sigma = sign(c_psi) = +-1`` and ``t6 = atan2(-sigma r32, sigma r31)``. Then
``R Rz(-t6) e_y = (s_phi, -c_phi, 0)`` gives ``phi`` without dividing by ``c_psi``.

Position. With ``u = (c_phi, s_phi, 0)``, ``v = (-s_phi, c_phi, 0)`` the wrist centre is
``p = a1 (c~1, s~1, 0) + (a3 c3 + a4 c34) u + (d3 + d5) v - (a3 s3 + a4 s34) z``, and
``~t1 - phi = -~t2``, so

* ``p . v = d3 + d5 - a1 sin(~t2)``: ``~t2 = asin(k)`` or ``pi - asin(k)``, ``k = (d3+d5 - p.v)/a1``
  (the shoulder branch, sign of ``cos ~t2``);
* ``X = p . u - a1 cos(~t2) = a3 c3 + a4 c34``, ``Z = -p_z = a3 s3 + a4 s34``: a planar two-link
  arm, ``cos t4 = (X^2 + Z^2 - a3^2 - a4^2) / (2 a3 a4)``, ``t4 = +-acos`` (the elbow branch),
  ``t3 = atan2(Z, X) - atan2(a4 s4, a3 + a4 c4)``;
* ``t2 = ~t2 + offset``, ``t1 = phi - t2``, ``t5 = psi - t3 - t4``.

That is 2 (wrist) x 2 (shoulder) x 2 (elbow) = 8 branches; fewer where a square root or an
arcsine argument is zero (coinciding branches are reported once).

Wrist singularity ``c_psi = 0`` (tool axis vertical, parallel to the waist and shoulder-yaw
axes): only ``phi - sigma' t6`` is determined and the self-motion is one-dimensional. By
convention ``t6`` is then set to ``singular_t6`` (default 0 rad, DH convention = model
convention for the roll joint; pass the current roll to stay put) and ``phi`` follows; where
that ``phi`` leaves the wrist centre out of reach, the nearest ``t6`` (1 degree steps) that
reaches it is used. Such branches carry ``singular=True``; there are at most 4 of them.

Right arm: ``T_right(qw, q) = S T_left(-qw, q) S`` (:func:`yori.robot.dh.fk_dh`), so the right
arm is solved as the left arm at the mirrored pose and the waist is negated.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError, NoSolutionFound
from yori.planning.ik.limits import JOINT_NAMES, chain_indices, check_arm, default_limits
from yori.robot.dh import A1, A3, A4, D3, D5, MODEL_TO_DH, THETA_OFFSET, mirror_pose

__all__ = [
    "AnalyticSolution",
    "Convention",
    "IKBranch",
    "UnreachablePose",
    "solve_analytic",
    "to_convention",
]

Convention = Literal["model", "dh"]
_CONVENTIONS = ("model", "dh")
_TWO_PI = 2.0 * math.pi


class UnreachablePose(NoSolutionFound):
    """No branch of the analytic IK reaches the pose (raised only by ``raise_if_empty``)."""


@dataclass(frozen=True)
class IKBranch:
    """One closed-form solution: 6 chain joints (waist first) in ``convention``."""

    q: NDArray[np.float64]
    convention: Convention
    within_limits: bool
    violations: tuple[str, ...]
    wrist: int  # sign of cos(t3 + t4 + t5)
    shoulder: int  # sign of cos(~t2)
    elbow: int  # sign of sin(t4) (DH t4)
    singular: bool = False  # wrist singularity: t6 fixed by convention

    def q_model(self) -> NDArray[np.float64]:
        return to_convention(self.q, self.convention, "model")


@dataclass(frozen=True)
class AnalyticSolution:
    """All branches for one pose; empty with ``reason`` when the pose is out of reach."""

    arm: str
    branches: tuple[IKBranch, ...]
    reason: str = ""

    @property
    def reachable(self) -> bool:
        return bool(self.branches)

    @property
    def feasible(self) -> tuple[IKBranch, ...]:
        """The branches within the joint limits."""
        return tuple(b for b in self.branches if b.within_limits)

    def __len__(self) -> int:
        return len(self.branches)

    def __iter__(self):  # type: ignore[no-untyped-def]
        return iter(self.branches)

    def __getitem__(self, i: int) -> IKBranch:
        return self.branches[i]

    def raise_if_empty(self) -> AnalyticSolution:
        if not self.branches:
            raise UnreachablePose(f"{self.arm} arm: no analytic IK solution: {self.reason}")
        return self

    def nearest(self, q_ref: ArrayLike, feasible_only: bool = True) -> IKBranch | None:
        """The branch closest to ``q_ref`` (same convention, angle-wrapped distance)."""
        pool = self.feasible if feasible_only else self.branches
        if not pool:
            return None
        ref = np.asarray(q_ref, dtype=float)
        return min(pool, key=lambda b: float(np.linalg.norm(_wrap(b.q - ref))))


def to_convention(q: ArrayLike, src: str, dst: str) -> NDArray[np.float64]:
    """Convert 6 chain joint values between the 'model' and 'dh' conventions."""
    check_convention(src)
    check_convention(dst)
    qq = np.asarray(q, dtype=float)
    if src == dst:
        return qq.copy()
    return qq + MODEL_TO_DH if src == "model" else qq - MODEL_TO_DH


def check_convention(convention: str) -> None:
    if convention not in _CONVENTIONS:
        from yori.exceptions import UnknownNameError

        raise UnknownNameError("convention", convention, _CONVENTIONS)


def _wrap(x: NDArray[np.float64]) -> NDArray[np.float64]:
    return (x + math.pi) % _TWO_PI - math.pi


def _phi_from_t6(R: list[list[float]], t6: float) -> float:
    s6, c6 = math.sin(t6), math.cos(t6)
    b0 = s6 * R[0][0] + c6 * R[0][1]  # R Rz(-t6) e_y = (s_phi, -c_phi, 0)
    b1 = s6 * R[1][0] + c6 * R[1][1]
    return math.atan2(b0, -b1)


def _clip_unit(x: float, tol: float) -> float | None:
    if abs(x) > 1.0 + tol:
        return None
    return max(-1.0, min(1.0, x))


#: (left-arm DH theta, wrist sign, shoulder sign, elbow sign, singular)
_Raw = tuple[tuple[float, ...] | NDArray[np.float64], int, int, int, bool]


def _position_branches(
    p: list[float],
    sigma: int,
    psi: float,
    t6: float,
    phi: float,
    singular: bool,
    reach_tol: float,
    reasons: list[str],
) -> list[_Raw]:
    """Shoulder x elbow branches for a known wrist (psi, t6, phi)."""
    cphi, sphi = math.cos(phi), math.sin(phi)
    pv = -sphi * p[0] + cphi * p[1]
    pu = cphi * p[0] + sphi * p[1]
    k = _clip_unit((D3 + D5 - pv) / A1, reach_tol)
    if k is None:
        reasons.append(
            f"wrist sign {sigma:+d}: lateral offset needs |sin(~t2)| <= 1, "
            f"got {(D3 + D5 - pv) / A1:.4f}"
        )
        return []
    a = math.asin(k)
    sols: list[_Raw] = []
    for tt2 in (a, math.pi - a):
        X = pu - A1 * math.cos(tt2)
        Z = -p[2]
        c4 = _clip_unit((X * X + Z * Z - A3 * A3 - A4 * A4) / (2.0 * A3 * A4), reach_tol)
        if c4 is None:
            reasons.append(
                f"wrist sign {sigma:+d}: shoulder-wrist distance {math.hypot(X, Z):.4f} m "
                f"outside [{abs(A3 - A4):.4f}, {A3 + A4:.4f}] m"
            )
            continue
        shoulder = 1 if math.cos(tt2) >= 0 else -1
        for elbow in (1, -1):
            t4 = elbow * math.acos(c4)
            t3 = math.atan2(Z, X) - math.atan2(A4 * math.sin(t4), A3 + A4 * c4)
            t2 = tt2 + THETA_OFFSET
            th = (phi - t2, t2, t3, t4, psi - t3 - t4, t6)
            sols.append((th, sigma, shoulder, elbow, singular))
    return sols


#: t6 offsets tried at a wrist singularity when ``singular_t6`` leaves the position unreachable.
_SINGULAR_SCAN = np.radians(np.concatenate([[0.0], np.repeat(np.arange(1, 181), 2)]))
_SINGULAR_SCAN[2::2] *= -1.0


def _left_dh_branches(
    T: NDArray[np.float64], reach_tol: float, singular_tol: float, singular_t6: float
) -> tuple[list[_Raw], str]:
    """Left-arm DH solutions of ``0T6 = T`` and, if none, why."""
    R = T[:3, :3].tolist()
    p = T[:3, 3].tolist()
    r31, r32, r33 = R[2]
    rho = math.hypot(r31, r32)
    reasons: list[str] = []
    if rho < singular_tol:
        # Tool axis vertical: only phi -+ t6 is fixed. Take t6 = singular_t6, or the nearest
        # t6 (1 degree steps) for which the wrist centre is reachable.
        psi = math.atan2(-r33, rho)
        for delta in _SINGULAR_SCAN:
            t6 = singular_t6 + float(delta)
            phi = _phi_from_t6(R, t6)
            sols = _position_branches(p, 1, psi, t6, phi, True, reach_tol, reasons)
            if sols:
                return sols, ""
        return [], "; ".join(dict.fromkeys(reasons))
    sols = []
    for sigma in (1, -1):
        psi = math.atan2(-r33, sigma * rho)
        t6 = math.atan2(-sigma * r32, sigma * r31)
        phi = _phi_from_t6(R, t6)
        sols += _position_branches(p, sigma, psi, t6, phi, False, reach_tol, reasons)
    return sols, "; ".join(dict.fromkeys(reasons))


def _same(a: list[float], b: list[float], tol: float) -> bool:
    """Whether two joint vectors are equal to ``tol`` (angle-wrapped)."""
    for x, y in zip(a, b, strict=True):  # noqa: SIM110 - a plain loop: no generator overhead
        if abs((x - y + math.pi) % _TWO_PI - math.pi) >= tol:
            return False
    return True


def _into_limits(q: list[float], lo: list[float], hi: list[float]) -> list[float]:
    """Wrap each angle to (-pi, pi], then by +-2 pi into [lo, hi] where that is possible.
    (Plain floats: for six numbers Python's math beats numpy's per-call overhead ~10x.)"""
    out = []
    for x, a, b in zip(q, lo, hi, strict=True):
        x = (x + math.pi) % _TWO_PI - math.pi
        for shift in (0.0, _TWO_PI, -_TWO_PI):
            if a - 1e-12 <= x + shift <= b + 1e-12:
                x += shift
                break
        out.append(x)
    return out


def solve_analytic(
    arm: str,
    T: ArrayLike,
    convention: Convention = "model",
    *,
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    reach_tol: float = 1e-10,
    singular_tol: float = 1e-9,
    singular_t6: float = 0.0,
    dedupe_tol: float = 1e-9,
) -> AnalyticSolution:
    """All closed-form solutions of ``FK(arm, q) = T`` for the "ee" frame (DH frame 6).

    ``T`` is the 4x4 wrist-centre pose in the body frame. Returned ``q`` are the 6 chain joints
    (waist, shoulder yaw, shoulder pitch, elbow, wrist pitch, wrist roll) in ``convention``,
    each angle chosen (mod 2 pi) inside the limits where possible. ``lower``/``upper`` are the
    6 chain limits in the model convention (default: the robot's). Out of reach -> a solution
    with no branches and ``reason`` set (call ``raise_if_empty()`` to raise).
    """
    check_arm(arm)
    check_convention(convention)
    TT = np.asarray(T, dtype=float)
    if TT.shape != (4, 4) or not np.all(np.isfinite(TT)):
        raise InvalidInputError(f"IK target must be a finite 4x4 pose, got shape {TT.shape}")
    lo, hi = chain_limits(arm, lower, upper)
    left_T = mirror_pose(TT) if arm == "right" else TT
    raw, reason = _left_dh_branches(left_T, reach_tol, singular_tol, singular_t6)
    return build_solution(arm, raw, reason, convention, lo, hi, dedupe_tol)


def chain_limits(
    arm: str, lower: ArrayLike | None, upper: ArrayLike | None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The 6 chain limits (model convention), defaulting to the robot's."""
    dlo, dhi = _default_chain(arm)
    lo = dlo if lower is None else np.asarray(lower, dtype=float)
    hi = dhi if upper is None else np.asarray(upper, dtype=float)
    return lo, hi


@functools.lru_cache(maxsize=2)
def _default_chain(arm: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    lo, hi = default_limits().chain(arm)
    lo.setflags(write=False)
    hi.setflags(write=False)
    return lo, hi


def build_solution(
    arm: str,
    raw: Sequence[_Raw],
    reason: str,
    convention: str,
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    dedupe_tol: float = 1e-9,
) -> AnalyticSolution:
    """Left-arm DH solutions -> ``arm``'s branches in ``convention``, flagged against limits."""
    names = tuple(JOINT_NAMES[i] for i in chain_indices(arm))
    lo_l, hi_l = [float(x) for x in lo], [float(x) for x in hi]
    offset = [float(x) for x in MODEL_TO_DH]
    branches: list[IKBranch] = []
    seen: list[list[float]] = []
    for th, sigma, shoulder, elbow, singular in raw:
        t = [float(x) for x in th]
        if arm == "right":
            t[0] = -t[0]
        qm = _into_limits([x - o for x, o in zip(t, offset, strict=True)], lo_l, hi_l)
        if any(_same(qm, s, dedupe_tol) for s in seen):
            continue
        seen.append(qm)
        bad = [i for i, x in enumerate(qm) if x < lo_l[i] - 1e-12 or x > hi_l[i] + 1e-12]
        q_out = np.array(
            qm if convention == "model" else [x + o for x, o in zip(qm, offset, strict=True)]
        )
        branches.append(
            IKBranch(
                q=q_out,
                convention="model" if convention == "model" else "dh",
                within_limits=not bad,
                violations=tuple(names[i] for i in bad),
                wrist=sigma,
                shoulder=shoulder,
                elbow=elbow,
                singular=singular,
            )
        )
    return AnalyticSolution(arm=arm, branches=tuple(branches), reason="" if branches else reason)
