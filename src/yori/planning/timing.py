"""Shortest duration of a duration-parameterised trajectory family that fits given limits.

Planners whose shape is fixed up to the total time (minimum jerk, a path with a fixed time
scaling) call :func:`fit_duration` with a builder ``T -> Trajectory``: velocity, acceleration and
jerk scale as 1/T, 1/T^2, 1/T^3, so the kinematic bound is closed form; the torque bound
(gravity does not scale) is found by bracketing and bisection on T with RNEA.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

import numpy as np

from yori.exceptions import InfeasibleError
from yori.planning.limits import JointLimits, LimitKind, LimitReport
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

__all__ = ["LimitInfeasibleError", "fit_duration", "kinematic_duration"]

_KIN = (LimitKind.VELOCITY, LimitKind.ACCELERATION, LimitKind.JERK)
_POWER = {LimitKind.VELOCITY: 1.0, LimitKind.ACCELERATION: 2.0, LimitKind.JERK: 3.0}


class LimitInfeasibleError(InfeasibleError):
    """No duration makes the trajectory fit a limit (e.g. gravity alone exceeds a torque limit).

    ``kind`` and ``joint`` name the binding constraint.
    """

    def __init__(self, message: str, kind: LimitKind, joint: str) -> None:
        super().__init__(message)
        self.kind = kind
        self.joint = joint


def kinematic_duration(
    unit: Trajectory, limits: JointLimits, kinds: Iterable[LimitKind] = _KIN
) -> float:
    """Smallest T for which ``unit`` (a duration-1 member of the family) scaled to T fits."""
    lim = limits.subset(unit.joint_names)
    T = 0.0
    for kind in kinds:
        if kind not in _POWER:
            continue
        val = {LimitKind.VELOCITY: unit.dq, LimitKind.ACCELERATION: unit.ddq}.get(kind, unit.jerk)
        peak = float(np.max(np.abs(val) / lim.bound(kind)))
        T = max(T, peak ** (1.0 / _POWER[kind]))
    return T


def fit_duration(
    build: Callable[[float], Trajectory],
    limits: JointLimits,
    model: RobotModel | None = None,
    *,
    kinds: Iterable[LimitKind] = (*_KIN, LimitKind.TORQUE),
    rel_tol: float = 1e-3,
    max_duration: float = 60.0,
) -> Trajectory:
    """The shortest ``build(T)`` (to ``rel_tol``) within the limits of ``kinds``.

    Position limits are not a function of T and are the builder's business. Raises
    :class:`LimitInfeasibleError` when even ``max_duration`` does not fit.
    """
    kinds = tuple(kinds)
    use_torque = model is not None and LimitKind.TORQUE in kinds
    lo = max(kinematic_duration(build(1.0), limits, kinds), 1e-3)
    traj = build(lo)
    if not use_torque:
        return build(lo * (1.0 + 1e-9))

    def fits(tr: Trajectory) -> tuple[bool, LimitReport]:
        rep = tr.check_limits(limits, model, kinds=kinds)
        return rep.ok, rep

    ok, rep = fits(traj)
    if ok:
        return traj
    hi = lo
    while True:
        hi *= 1.6
        if hi > max_duration:
            worst = rep.worst
            raise LimitInfeasibleError(
                f"no duration up to {max_duration:.1f} s fits the {worst.kind.value} limit: "
                f"{worst}",
                worst.kind,
                worst.joint,
            )
        traj = build(hi)
        ok, rep = fits(traj)
        if ok:
            break
        lo = hi
    best = traj
    while hi - lo > rel_tol * hi:
        mid = 0.5 * (lo + hi)
        cand = build(mid)
        ok, _ = fits(cand)
        if ok:
            hi, best = mid, cand
        else:
            lo = mid
    return best
