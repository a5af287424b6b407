"""Shortest duration of a duration-parameterised trajectory family that fits given limits.

Planners whose shape is fixed up to the total time (minimum jerk, a path with a fixed time
scaling) call :func:`fit_duration` with a builder ``T -> Trajectory``: velocity, acceleration and
jerk scale as 1/T, 1/T^2, 1/T^3, so the kinematic bound is closed form; the torque bound
too (:func:`torque_scale`: gravity does not scale, the rest of the inverse dynamics goes as 1/T^2).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

import numpy as np

from yori.exceptions import InfeasibleError
from yori.planning.limits import JointLimits, LimitKind
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

__all__ = ["LimitInfeasibleError", "fit_duration", "kinematic_duration", "torque_scale"]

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


def torque_scale(traj: Trajectory, limits: JointLimits, model: RobotModel) -> float:
    """Smallest factor ``k`` for which ``traj.retimed(k)`` keeps within ``limits``' torque at
    every knot (below 1 where ``traj`` has torque to spare).

    Time scaling by ``k`` divides velocities by ``k`` and accelerations by ``k^2``, so the
    inverse dynamics split exactly: ``tau(k) = (tau(1) - g) / k^2 + g`` with ``g`` the gravity
    torque of each knot (``M ddq`` and ``C(q, dq) dq`` are both quadratic in the time scale).
    Two RNEA passes give every knot's bound on ``k^2`` in closed form. Raises
    :class:`LimitInfeasibleError` where gravity alone exceeds a limit."""
    lim = limits.subset(traj.joint_names).torque
    tau = traj.torques(model)
    full, idx = traj.full_q(model)
    zero = np.zeros_like(full)
    g = model.rnea_many(full, zero, zero)[:, idx]
    over = np.abs(g) - lim
    if float(np.max(over)) > 0.0:
        i, j = np.unravel_index(int(np.argmax(over)), over.shape)
        raise LimitInfeasibleError(
            f"no duration fits the torque limit: gravity alone needs {g[i, j]:.3g} N m of "
            f"{traj.joint_names[j]} (limit {lim[j]:.3g}) at {float(traj.times[i]):.2f} s",
            LimitKind.TORQUE,
            traj.joint_names[j],
        )
    a = tau - g
    room = np.where(a > 0.0, lim - g, lim + g)  # what the scaled part may use, > 0 here
    k2 = np.abs(a) / np.maximum(room, 1e-12)
    return float(np.sqrt(np.max(k2)))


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

    ``build(T)`` samples one shape uniformly time-scaled to ``T``. The kinematic bound is closed
    form; the torque bound too (:func:`torque_scale` on the shape sampled at the kinematic
    bound, the densest grid any longer duration samples it on); a build whose own samples
    still exceed a torque limit (it samples the shape at other points) is lengthened by
    ``rel_tol`` steps until it fits. Position limits are not a function of T and are the
    builder's business. Raises :class:`LimitInfeasibleError` when even ``max_duration`` does
    not fit.
    """
    kinds = tuple(kinds)
    use_torque = model is not None and LimitKind.TORQUE in kinds
    lo = max(kinematic_duration(build(1.0), limits, kinds), 1e-3)
    if not use_torque:
        return build(lo * (1.0 + 1e-9))
    assert model is not None
    traj = build(lo)
    rep = traj.check_limits(limits, model, kinds=kinds)
    if rep.ok:  # the torque has room at the kinematic bound (most motions)
        return traj
    T = lo * max(1.0, torque_scale(traj, limits, model))
    while True:
        traj = build(min(T, max_duration))
        rep = traj.check_limits(limits, model, kinds=kinds)
        if rep.ok:
            return traj
        if max_duration <= T:
            break
        T *= 1.0 + rel_tol
    worst = rep.worst
    raise LimitInfeasibleError(
        f"no duration up to {max_duration:.1f} s fits the {worst.kind.value} limit: {worst}",
        worst.kind,
        worst.joint,
    )
