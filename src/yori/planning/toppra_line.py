"""TOPP-RA on a straight joint segment, jerk-limited, sampled on the planning grid.

:func:`toppra_segment` times the line ``q(s) = q0 + s (q1 - q0)``, ``s`` in [0, 1], by TOPP-RA
(:mod:`yori.planning.toppra_grid`: joint velocity, acceleration and RNEA torque limits with
the model's payload, the torque constraint computed for the whole grid at once; the grid's
discretisation is absorbed by the final fit), then makes the result jerk-limited without leaving the line: TOPP-RA's
``s(t)`` has a piecewise-constant second derivative (infinite jerk at each switch), so it is
replaced by its moving average over a window ``w``,

    s_w(t) = (1 / w) * integral of s over [t - w, t]     (s = 0 before the start, 1 after the end)

whose derivatives are differences of those of ``s``: ``ds_w = (s(t) - s(t - w)) / w`` and so on
(rest to rest, at zero acceleration at both ends, the third derivative bounded by the largest
jump of ``dds`` over ``w``), and once more over :data:`SMOOTH` (the third derivative continuous,
so the executor's quintic interpolation of the 0.01 s knots follows it). ``w`` is twice the
acceleration limit over the jerk limit (the ramp from full acceleration to full deceleration),
at most half TOPP-RA's time (then the acceleration pulses become triangles: the shape of the
time-optimal jerk-limited motion). The averaging spreads each limit over a
slightly different stretch of the line, so the final duration is the shortest uniform time
scaling of ``s_w`` within every limit, found on the planned 0.01 s knots as the executor
interpolates them, checked every :data:`CHECK_DT` (:func:`verified`): velocity, acceleration
and jerk in closed form (they scale as 1/T, 1/T^2, 1/T^3), the torque by the exact time
scale of :func:`yori.planning.timing.torque_scale` where it binds. The result meets the limits
it was given at the control rate, by construction rather than by TOPP-RA's grid.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.planning.limits import JointLimits, LimitKind
from yori.planning.timing import kinematic_duration
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

__all__ = ["CHECK_DT", "LinePath", "ToppraLine", "toppra_segment", "torque_bounds"]

FloatArray = NDArray[np.float64]

CHECK_DT = 0.002
"""Grid (s) on which the final time scaling is checked against the limits."""
CHECK_MARGIN = 0.995
"""Share of each limit the fit aims at (what lies between the check samples stays inside)."""
JERK_MARGIN = 0.98
"""Share of the jerk limit the fit aims at: the jerk of the averaged law jumps where TOPP-RA's
acceleration does, and the executor's quintic interpolation of the 0.01 s knots overshoots a
jump by up to ~1 %."""
SMOOTH = 0.03
"""The second averaging window (s): three knots of the planning grid, over which the jerk of
the once-averaged law ramps instead of jumping."""
_FINE = 1e-4
"""Step (s) of the integral of ``s`` behind the moving average."""


@dataclass(frozen=True)
class LinePath:
    """The straight joint path ``q0 + s (q1 - q0)`` in toppra's path interface."""

    q0: FloatArray
    q1: FloatArray
    joint_names: tuple[str, ...]
    held_q: FloatArray | None = None

    @property
    def n(self) -> int:
        return len(self.joint_names)

    @property
    def ss(self) -> FloatArray:
        return np.array([0.0, 1.0])

    @property
    def q(self) -> FloatArray:
        return np.vstack([self.q0, self.q1])

    def __call__(self, s: Any, order: int = 0) -> FloatArray:
        ss = np.asarray(s, dtype=float)
        d = self.q1 - self.q0
        if order == 0:
            return np.asarray(self.q0 + np.multiply.outer(np.clip(ss, 0.0, 1.0), d))
        if order == 1:
            return np.asarray(np.multiply.outer(np.ones_like(ss), d))
        return np.zeros((*ss.shape, self.n))


@dataclass(frozen=True)
class _Averaged:
    """TOPP-RA's ``s(t)`` (sampled finely once from its velocity profile) averaged
    over ``w1`` seconds, then over ``w2``: evaluated at any time, with three derivatives (the
    third continuous: piecewise linear)."""

    T: float
    w1: float
    w2: float
    fine_t: FloatArray
    fine: FloatArray
    """(5, M): the second and first integrals of ``s``, ``s`` and its two derivatives at
    ``fine_t`` (every :data:`_FINE` s; TOPP-RA's own evaluation is ~100x slower per call)."""

    @classmethod
    def of(cls, ss: FloatArray, sd: FloatArray, w1: float, w2: float) -> _Averaged:
        """From TOPP-RA's grid points ``ss`` and path speeds ``sd``: constant acceleration
        between grid points (toppra's ``ParametrizeConstAccel``), sampled every :data:`_FINE`."""
        ds_ = np.diff(ss)
        u = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds_)
        dt_ = 2.0 * ds_ / np.maximum(sd[1:] + sd[:-1], 1e-12)
        ts = np.concatenate([[0.0], np.cumsum(dt_)])
        T = float(ts[-1])
        t = np.linspace(0.0, T, max(2, int(np.ceil(T / _FINE))) + 1)
        i = np.clip(np.searchsorted(ts, t, side="right") - 1, 0, len(u) - 1)
        tau = t - ts[i]
        s = np.clip(ss[i] + sd[i] * tau + 0.5 * u[i] * tau**2, 0.0, 1.0)
        ds = sd[i] + u[i] * tau
        dds = u[i]
        S = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(t))])
        SS = np.concatenate([[0.0], np.cumsum(0.5 * (S[1:] + S[:-1]) * np.diff(t))])
        return cls(T, w1, w2, t, np.stack([SS, S, s, ds, dds]))

    @property
    def span(self) -> float:
        """Duration (s) of the averaged law."""
        return self.T + self.w1 + self.w2

    def _raw(self, t: FloatArray, order: int) -> FloatArray:
        """``s`` (``order`` 0..2) or its first and second integrals (``order`` -1, -2),
        extended past both ends (0 before the start, 1 after the end)."""
        val = np.interp(np.clip(t, 0.0, self.T), self.fine_t, self.fine[order + 2])
        after = np.maximum(t - self.T, 0.0)
        if order == -2:
            val = val + self.fine[1, -1] * after + 0.5 * after**2
        elif order == -1:
            val = val + after
        elif order == 0:
            val = np.where(t >= self.T, 1.0, val)
        else:
            val = np.where(t >= self.T, 0.0, val)
        return np.where(t <= 0.0, 0.0, val)

    def _once(self, t: FloatArray, order: int) -> FloatArray:
        """``s`` averaged over ``w1`` (``order`` -1 .. 2)."""
        w = self.w1
        return (self._raw(t, order - 1) - self._raw(t - w, order - 1)) / w

    def __call__(self, t: FloatArray) -> tuple[FloatArray, ...]:
        """The twice-averaged ``s`` and its first three derivatives at times ``t``."""
        w = self.w2
        s, ds, dds, ddds = ((self._once(t, k - 1) - self._once(t - w, k - 1)) / w for k in range(4))
        return np.clip(s, 0.0, 1.0), ds, dds, ddds


def _line_trajectory(
    law: _Averaged, path: LinePath, duration: float, dt: float, label: str
) -> Trajectory:
    """The line timed by ``law`` uniformly scaled to ``duration``, knots every ``dt``."""
    base = law.span
    k = max(2, int(np.ceil(duration / dt - 1e-9)))
    t = np.linspace(0.0, duration, k + 1)
    r = base / duration
    s, ds, dds, ddds = law(t * r)
    s[-1] = 1.0  # exactly at the goal
    d = path.q1 - path.q0
    q = path.q0 + np.outer(s, d)
    q[-1] = path.q1
    return Trajectory(
        t,
        q,
        np.outer(ds * r, d).astype(float),
        np.outer(dds * r**2, d).astype(float),
        np.outer(ddds * r**3, d).astype(float),
        path.joint_names,
        path.held_q,
        label,
    )


def torque_bounds(path: LinePath, lim: JointLimits, peak: FloatArray, model: RobotModel) -> Any:
    """``lim`` with each joint's torque bound raised to ``peak`` where gravity alone along the
    line needs more than 98 % of it (a heavy load held out: no timing fits the continuous
    rating there; the dynamic level's sustained-load check still judges the dish)."""
    from yori.planning.toppra_grid import gravity_along

    g = np.max(np.abs(gravity_along(path, model, np.linspace(0.0, 1.0, 11))), axis=0)
    torque = np.where(g > 0.98 * lim.torque, np.maximum(peak, lim.torque), lim.torque)
    return replace(lim, torque=torque)


def _held_still(path: LinePath, lim: JointLimits, model: RobotModel) -> str | None:
    """Why no timing exists when gravity alone needs more torque than a joint may give
    somewhere on the line (a load too heavy to hold, however slowly it moves), or None."""
    from yori.planning.toppra_grid import gravity_along

    s = np.linspace(0.0, 1.0, 21)
    g = gravity_along(path, model, s)
    over = np.abs(g) / np.maximum(lim.torque, 1e-12)
    i, j = np.unravel_index(int(np.argmax(over)), over.shape)
    if over[i, j] <= 1.0:
        return None
    return (
        f"no timing can carry this: torque of {path.joint_names[j]} is {g[i, j]:.2f} N m "
        f"holding still at {100 * s[i]:.0f} % of the motion (gravity on the arm and its "
        f"payload alone), limit {lim.torque[j]:.3g}; lighten the payload or hold it closer in"
    )


def verified(
    build: Callable[[float], Trajectory],
    duration: float,
    limits: JointLimits,
    model: RobotModel | None,
    *,
    step: float = 1.01,
    tries: int = 30,
    torque_aim: FloatArray | None = None,
) -> float:
    """``duration``, or the first of it times ``step``, ``step^2`` ... whose planned knots
    (``build(T)``), interpolated as the executor does and sampled every :data:`CHECK_DT`, keep
    within ``limits`` (the interpolant of the 0.01 s knots may overshoot the law it samples).

    ``torque_aim``: the torque each joint is held to (below ``limits``' own, whatever lies
    between the check samples stays inside); a duration over it is lengthened in one jump,
    by the exact time scale that brings the sampled motion onto it
    (:func:`~yori.planning.timing.torque_scale`), before any ``step``."""
    from yori.planning.timing import torque_scale

    kinds: tuple[LimitKind, ...] = (LimitKind.VELOCITY, LimitKind.ACCELERATION, LimitKind.JERK)
    if model is not None:
        kinds = (*kinds, LimitKind.TORQUE)
    check = limits if torque_aim is None else replace(limits, torque=torque_aim)
    T, jumped = duration, torque_aim is None or model is None
    for _ in range(tries):
        sampled = build(T).resample(CHECK_DT)
        report = sampled.check_limits(check, model, kinds=kinds)
        if report.ok:
            return T
        if not jumped and report.worst.kind is LimitKind.TORQUE:
            assert model is not None
            T *= max(step, torque_scale(sampled, check, model))
            jumped = True
            continue
        T *= step
    return T


@dataclass(frozen=True)
class ToppraLine:
    """A line's jerk-limited TOPP-RA time law and its shortest duration within the limits."""

    law: _Averaged
    path: LinePath
    duration: float
    label: str

    def trajectory(self, duration: float | None = None, dt: float = 0.01) -> Trajectory:
        """Knots every ``dt`` of the motion at its shortest duration, or uniformly time-scaled
        to ``duration`` (an author's explicit duration keeps its meaning: longer is gentler;
        shorter is what the author asked for, and the dynamic level judges it)."""
        T = self.duration if duration is None else float(duration)
        return _line_trajectory(self.law, self.path, T, dt, self.label)


def toppra_segment(
    q0: ArrayLike,
    q1: ArrayLike,
    joint_names: Sequence[str],
    bounds: JointLimits,
    model: RobotModel | None = None,
    *,
    peak_torque: ArrayLike | None = None,
    held_q: ArrayLike | None = None,
    label: str = "TOPP-RA",
    points: int | None = None,
    loose: Any = None,
    robot: RobotModel | None = None,
) -> ToppraLine:
    """The jerk-limited TOPP-RA timing of the line ``q0 -> q1`` (module docstring).

    ``bounds``: velocity, acceleration, jerk and torque limits of ``joint_names`` (torque with
    ``model``, whose payload counts; ``peak_torque``: the bound of a joint where gravity alone
    needs more than its given torque bound; ``points``: TOPP-RA's grid points, None: by the
    line's length, :func:`~yori.planning.toppra_grid.gridpoints`; ``loose``: a
    :class:`~yori.planning.toppra_grid.LooseLoad` whose accelerations TOPP-RA bounds too, its
    points placed by ``robot``'s kinematics, default ``model``'s). Raises
    :class:`~yori.planning.toppra_param.ParameterizationError` when TOPP-RA finds no timing."""
    from yori.exceptions import InvalidInputError
    from yori.planning.toppra_grid import line_profile, loose_rows
    from yori.planning.toppra_param import ParameterizationError

    a, b = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    if float(np.max(np.abs(b - a))) <= 1e-12:
        raise InvalidInputError("toppra_segment: the line has no length (a hold has no timing)")
    hq = None if held_q is None else np.asarray(held_q, dtype=float)
    path = LinePath(a, b, tuple(joint_names), hq)
    lim = bounds.subset(path.joint_names)
    if model is not None and peak_torque is not None:
        lim = torque_bounds(path, lim, np.asarray(peak_torque, dtype=float), model)
    aim = lim.scaled(
        velocity=CHECK_MARGIN, acceleration=CHECK_MARGIN, jerk=JERK_MARGIN, torque=CHECK_MARGIN
    )
    kin = model if model is not None else robot
    if loose is not None and kin is None:
        raise InvalidInputError("toppra_segment: loose points need a robot model")
    extra = loose_rows(path, kin, loose) if loose is not None and kin is not None else None
    ss, sd, code = line_profile(path, aim, model, points, extra)
    if ss is None or sd is None:
        held = _held_still(path, lim, model) if model is not None else None
        if held is not None:
            raise ParameterizationError(held, code, "torque")
        raise ParameterizationError(f"TOPP-RA failed on the line ({code})", code, "combined")
    T = float(np.sum(2.0 * np.diff(ss) / np.maximum(sd[1:] + sd[:-1], 1e-12)))
    w = min(2.0 * float(np.max(lim.acceleration / lim.jerk)), 0.5 * T)
    law = _Averaged.of(ss, sd, w, min(SMOOTH, 0.5 * w))
    fastest = kinematic_duration(_line_trajectory(law, path, 1.0, CHECK_DT, label), aim)
    duration = verified(
        lambda D: _line_trajectory(law, path, D, 0.01, label),
        max(fastest, 1e-3),
        lim,
        model,
        torque_aim=aim.torque,
    )
    return ToppraLine(law, path, duration, label)
