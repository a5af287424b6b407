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

Speed (docs/performance.md, "IK"): one pose with every branch is a few dozen plain-float
statements a branch (:mod:`.analytic_branches` for the angles, :func:`_finish` for limits, dedupe
and flags) and one small numpy array a branch; numpy calls cost ~1 us each here, so the joint
arithmetic stays in Python floats, which also keeps every bit of the first derivation's results.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError, NoSolutionFound
from yori.planning.ik.analytic_branches import Raw, left_dh_branches
from yori.planning.ik.limits import JOINT_NAMES, chain_indices, check_arm, default_limits
from yori.robot.dh import MODEL_TO_DH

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
_PI = math.pi
_TWO_PI = 2.0 * math.pi
_OFFSET: tuple[float, ...] = tuple(float(x) for x in MODEL_TO_DH)
_O2, _O3 = _OFFSET[2], _OFFSET[3]  # the others are 0.0 (x - 0.0 is x, bit for bit)
_F = TypeVar("_F")
_new, _set = object.__new__, object.__setattr__

#: A raw branch as :func:`build_solution` takes it: theta may be any 6 numbers.
_Raw = tuple[Sequence[float] | NDArray[np.float64], int, int, int, bool]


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


def _frozen(cls: type[_F], fields: dict[str, object]) -> _F:
    """An instance of the frozen dataclass ``cls`` with ``fields``, without running its
    ``__init__`` (one ``object.__setattr__`` per field, half of a branch's cost). Only for
    classes with no ``__post_init__``; equality, hashing and repr read the same fields."""
    obj = _new(cls)
    _set(obj, "__dict__", fields)
    return obj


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
    if TT.shape != (4, 4):
        raise InvalidInputError(f"IK target must be a finite 4x4 pose, got shape {TT.shape}")
    r0, r1, r2, r3 = TT.tolist()
    if not math.isfinite(sum(r0) + sum(r1) + sum(r2) + sum(r3)) and not np.isfinite(TT).all():
        raise InvalidInputError(f"IK target must be a finite 4x4 pose, got shape {TT.shape}")
    if arm == "right":
        # mirror_pose(T) = S T S, S = diag(1, -1, 1, 1), entry by entry; "+ 0.0" turns a -0.0
        # into the +0.0 the matrix product gives (atan2 tells the two apart)
        R = [
            [r0[0] + 0.0, -r0[1] + 0.0, r0[2] + 0.0],
            [-r1[0] + 0.0, r1[1] + 0.0, -r1[2] + 0.0],
            [r2[0] + 0.0, -r2[1] + 0.0, r2[2] + 0.0],
        ]
        p = [r0[3] + 0.0, -r1[3] + 0.0, r2[3] + 0.0]
    else:
        R, p = [r0, r1, r2], [r0[3], r1[3], r2[3]]
    raw, reason = left_dh_branches(R, p, reach_tol, singular_tol, float(singular_t6))
    if lower is None and upper is None:
        le, he = _default_edges(arm)
    else:
        le, he = _edges(*chain_limits(arm, lower, upper))
    return _finish(arm, raw, reason, convention, le, he, dedupe_tol)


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


def _edges(lo: NDArray[np.float64], hi: NDArray[np.float64]) -> tuple[list[float], list[float]]:
    """The limits widened by 1e-12 rad (the in-limit test's slack), as plain floats."""
    return [float(a) - 1e-12 for a in lo], [float(b) + 1e-12 for b in hi]


@functools.lru_cache(maxsize=2)
def _default_edges(arm: str) -> tuple[list[float], list[float]]:
    return _edges(*_default_chain(arm))


@functools.lru_cache(maxsize=2)
def _chain_names(arm: str) -> tuple[str, ...]:
    return tuple(JOINT_NAMES[i] for i in chain_indices(arm))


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
    rows: list[Raw] = [
        (tuple(float(x) for x in th), sigma, shoulder, elbow, singular)
        for th, sigma, shoulder, elbow, singular in raw
    ]
    le, he = _edges(lo, hi)
    return _finish(arm, rows, reason, convention, le, he, dedupe_tol)


def _finish(
    arm: str,
    raw: Sequence[Raw],
    reason: str,
    convention: str,
    le: list[float],
    he: list[float],
    dedupe_tol: float,
) -> AnalyticSolution:
    """Each raw branch: to the model convention (right arm: waist negated), every angle wrapped
    to (-pi, pi] then by +-2 pi into the limits ``[le, he]`` where that is possible, dropped if
    it equals an earlier one to ``dedupe_tol`` (angle-wrapped), flagged against the limits.

    Long because the six joints are written out: for six numbers a branch, plain float
    statements beat numpy's per-call overhead, and a loop over the joints costs a third more."""
    names = _chain_names(arm)
    right = arm == "right"
    model = convention == "model"
    conv = "model" if model else "dh"
    a0, a1, a2, a3, a4, a5 = le
    b0, b1, b2, b3, b4, b5 = he
    pi, tau, o2, o3 = _PI, _TWO_PI, _O2, _O3  # locals: the loop reads them 20 times a branch
    branches: list[IKBranch] = []
    seen: list[list[float]] = []
    for (t0, t1, t2, t3, t4, t5), sigma, shoulder, elbow, singular in raw:
        x0 = ((-t0 if right else t0) + pi) % tau - pi
        x1 = (t1 + pi) % tau - pi
        x2 = (t2 - o2 + pi) % tau - pi
        x3 = (t3 - o3 + pi) % tau - pi
        x4 = (t4 + pi) % tau - pi
        x5 = (t5 + pi) % tau - pi
        inside = True
        if x0 < a0 or x0 > b0:
            x0, inside = _shift(x0, a0, b0, inside)
        if x1 < a1 or x1 > b1:
            x1, inside = _shift(x1, a1, b1, inside)
        if x2 < a2 or x2 > b2:
            x2, inside = _shift(x2, a2, b2, inside)
        if x3 < a3 or x3 > b3:
            x3, inside = _shift(x3, a3, b3, inside)
        if x4 < a4 or x4 > b4:
            x4, inside = _shift(x4, a4, b4, inside)
        if x5 < a5 or x5 > b5:
            x5, inside = _shift(x5, a5, b5, inside)
        qm = [x0, x1, x2, x3, x4, x5]
        if seen and _seen_before(qm, seen, dedupe_tol):
            continue
        seen.append(qm)
        bad: tuple[str, ...] = ()
        if not inside:
            bad = tuple(n for n, x, a, b in zip(names, qm, le, he, strict=True) if x < a or x > b)
        fields = {
            "q": np.array(qm if model else [x + o for x, o in zip(qm, _OFFSET, strict=True)]),
            "convention": conv,
            "within_limits": inside,
            "violations": bad,
            "wrist": sigma,
            "shoulder": shoulder,
            "elbow": elbow,
            "singular": singular,
        }
        branches.append(_frozen(IKBranch, fields))
    found = tuple(branches)
    return _frozen(
        AnalyticSolution, {"arm": arm, "branches": found, "reason": "" if found else reason}
    )


def _shift(x: float, a: float, b: float, inside: bool) -> tuple[float, bool]:
    """``x`` (outside ``[a, b]``) moved by +2 pi or else -2 pi into it, else kept (and flagged)."""
    if a <= x + _TWO_PI <= b:
        return x + _TWO_PI, inside
    if a <= x - _TWO_PI <= b:
        return x - _TWO_PI, inside
    return x, False


def _seen_before(q: list[float], seen: list[list[float]], tol: float) -> bool:
    """Whether ``q`` equals one of ``seen`` to ``tol`` (angle-wrapped), the elbow compared first
    (the elbow pair of a shoulder branch differs there, the other pairs mostly everywhere)."""
    for s in seen:
        if abs((q[3] - s[3] + _PI) % _TWO_PI - _PI) >= tol:
            continue
        for x, y in zip(q, s, strict=True):  # a plain loop: no generator overhead
            if abs((x - y + _PI) % _TWO_PI - _PI) >= tol:
                break
        else:
            return True
    return False
