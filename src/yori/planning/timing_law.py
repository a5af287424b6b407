"""The one place a motion gets its timing: ``timing: min_jerk | toppra | jerk_time``.

Every joint motion the skills plan goes through :class:`Timer` (held by the
:class:`~yori.planning.joint_planner.JointPlanner`, whose ``law`` the planning context sets per
step: a step's ``timing:``, else the recipe's, else :data:`DEFAULT_LAW`):

- ``min_jerk``: the quintic rest-to-rest law of :func:`yori.planning.min_jerk.min_jerk`
  with the shortest duration within ``speed`` x the velocity, acceleration and jerk limits
  (peak |dq| = 1.875 dq/T, |ddq| = 5.7735 dq/T^2, |jerk| = 60 dq/T^3), at least 0.3 s.
- ``toppra`` (default): TOPP-RA along the same straight joint segment
  (:mod:`yori.planning.toppra_line`, the constraints of the whole grid computed at once by
  :mod:`yori.planning.toppra_grid`)
  within ``speed`` x the velocity and acceleration limits and the RNEA torques with the carried
  payload at the actuators' continuous ratings (the peak rating on a joint where gravity alone
  needs more), then smoothed within the jerk limit the dynamic level checks, at least 0.3 s.
- ``jerk_time``: the seed's jerk/time optimisation (:mod:`yori.planning.jerk_time_nlp`, eq.
  2.38-2.52, weights ``lambda_jerk = 1`` and ``lambda_time = time_weight * 6 J0 / T0`` with
  ``time_weight = 0.25``: :class:`~yori.planning.jerk_time_qp.JerkTimeSettings`) from the
  minimum-jerk motion as warm start, over the joints that move, then uniformly time-scaled to
  the shortest duration within the same limits as ``toppra`` (the NLP bounds no jerk).

A duration given explicitly (an author's ``duration:``, a skill's own timing) keeps its meaning
with every law: the law's motion is uniformly time-scaled to it. A hold (no motion) is the same
constant trajectory under every law. Every trajectory has knots every :data:`PLAN_DT` s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import UnknownNameError
from yori.planning.limits import JointLimits
from yori.planning.min_jerk import PEAK_ACCELERATION, PEAK_JERK, PEAK_VELOCITY, min_jerk
from yori.planning.timing import fit_duration
from yori.planning.toppra_line import JERK_MARGIN, verified
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

__all__ = ["DEFAULT_LAW", "PLAN_DT", "TIMING_LAWS", "Timer", "check_law"]

FloatArray = NDArray[np.float64]

TIMING_LAWS: tuple[str, ...] = ("min_jerk", "toppra", "jerk_time")
DEFAULT_LAW = "toppra"
PLAN_DT = 0.01
"""Knot spacing (s) of every planned motion."""
MIN_DURATION = 0.3
"""Shortest motion (s) of every law."""
MEMO = 2048
"""Timed motions a :class:`Timer` remembers (skills ask the duration, then the motion)."""

MARGIN = 0.995
"""Share of each bound the jerk/time fit aims at (checked every 2 ms, run at 1 kHz)."""


def check_law(name: str) -> str:
    """``name`` if it is a timing law; else :class:`UnknownNameError` listing the valid ones."""
    if name not in TIMING_LAWS:
        raise UnknownNameError("timing law", name, TIMING_LAWS)
    return name


class Timer:
    """Durations and trajectories of straight joint motions under each timing law."""

    def __init__(self, robot: RobotModel, limits: JointLimits, speed: float) -> None:
        self.robot = robot
        self.limits = limits
        self.speed = speed
        self._memo: dict[tuple[object, ...], tuple[Any, RobotModel | None]] = {}

    def bounds(self) -> JointLimits:
        """What ``toppra`` and ``jerk_time`` keep within: ``speed`` x the velocity and
        acceleration limits (TOPP-RA's constraints), the jerk limit the dynamic level checks,
        torque at the continuous ratings."""
        desc = self.robot.description
        rating = np.array(
            [desc.joints[desc.joint_index(j)].continuous_torque for j in self.limits.joint_names]
        )
        scaled = self.limits.scaled(velocity=self.speed, acceleration=self.speed)
        return replace(scaled, torque=rating)

    def min_jerk_duration(
        self, q0: ArrayLike, q1: ArrayLike, minimum: float = MIN_DURATION
    ) -> float:
        """Shortest min-jerk duration within ``speed`` x the velocity/acceleration/jerk limits."""
        d = np.abs(np.asarray(q1, dtype=float) - np.asarray(q0, dtype=float))
        v = self.speed * self.limits.velocity
        a = self.speed * self.limits.acceleration
        t_v = float(np.max(PEAK_VELOCITY * d / v))
        t_a = float(np.max(np.sqrt(PEAK_ACCELERATION * d / a)))
        t_j = float(np.max(np.cbrt(PEAK_JERK * d / (self.speed * self.limits.jerk))))
        return max(minimum, t_v, t_a, t_j)

    def duration(
        self,
        law: str,
        q0: ArrayLike,
        q1: ArrayLike,
        model: RobotModel | None = None,
        loose: Any = None,
    ) -> float:
        """The shortest duration of the motion ``q0 -> q1`` under ``law`` (``loose``: a
        :class:`~yori.planning.toppra_grid.LooseLoad` TOPP-RA keeps within its accelerations;
        the other laws leave it to the caller)."""
        if law == "min_jerk" or _still(q0, q1):
            return self.min_jerk_duration(q0, q1)
        return max(MIN_DURATION, self._timed(law, q0, q1, model, loose).duration)

    def motion(
        self,
        law: str,
        q0: ArrayLike,
        q1: ArrayLike,
        duration: float | None = None,
        model: RobotModel | None = None,
        loose: Any = None,
    ) -> Trajectory:
        """The motion ``q0 -> q1`` of all joints under ``law``, ``duration`` long (None: the
        shortest, :meth:`duration`; ``loose`` as there)."""
        names = self.robot.joint_names
        if law == "min_jerk" or _still(q0, q1):
            T = self.min_jerk_duration(q0, q1) if duration is None else float(duration)
            return min_jerk(q0, q1, names, T, dt=PLAN_DT, label="min_jerk")
        timed = self._timed(law, q0, q1, model, loose)
        T = max(MIN_DURATION, timed.duration) if duration is None else float(duration)
        return timed.trajectory(T, PLAN_DT)

    def _timed(
        self, law: str, q0: ArrayLike, q1: ArrayLike, model: RobotModel | None, loose: Any = None
    ) -> Any:
        """The law's timing of the line (remembered: a skill asks the duration, then the
        motion; the key holds the model, whose payload the torques depend on, and the loose
        load's points)."""
        a, b = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
        held = None if loose is None or law != "toppra" else loose
        key = (check_law(law), a.tobytes(), b.tobytes(), id(model), held and held.key)
        hit = self._memo.get(key)
        if hit is None:
            timed = (
                _toppra(self, a, b, model, held)
                if law == "toppra"
                else _LAWS[law](self, a, b, model)
            )
            hit = (timed, model)  # the model kept alive with its id
            if len(self._memo) >= MEMO:
                self._memo.pop(next(iter(self._memo)))
            self._memo[key] = hit
        return hit[0]


def _still(q0: ArrayLike, q1: ArrayLike) -> bool:
    return bool(np.array_equal(np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)))


def _toppra(
    timer: Timer, q0: FloatArray, q1: FloatArray, model: RobotModel | None, loose: Any = None
) -> Any:
    from yori.planning.toppra_line import toppra_segment

    names = timer.robot.joint_names
    return toppra_segment(
        q0,
        q1,
        names,
        timer.bounds(),
        model,
        peak_torque=timer.limits.torque,
        label="toppra",
        loose=loose,
        robot=timer.robot,
    )


class _Retimed:
    """A fixed shape uniformly time-scaled: ``trajectory(T, dt)`` (the jerk/time result)."""

    def __init__(self, shape: Trajectory, duration: float) -> None:
        self.shape = shape
        self.duration = duration

    def trajectory(self, duration: float | None = None, dt: float = PLAN_DT) -> Trajectory:
        T = self.duration if duration is None else float(duration)
        return self.shape.retimed(T / self.shape.duration).resample(dt)


def _jerk_time(timer: Timer, q0: FloatArray, q1: FloatArray, model: RobotModel | None) -> Any:
    """The seed's jerk/time NLP over the moving joints (warm start: minimum jerk), expanded to
    every joint and fitted to the bounds by uniform time scaling (checked every 2 ms)."""
    from yori.planning.jerk_time_nlp import optimize_jerk_time
    from yori.planning.toppra_line import LinePath, torque_bounds

    names = timer.robot.joint_names
    dyn = model if model is not None else timer.robot
    bounds = torque_bounds(LinePath(q0, q1, names), timer.bounds(), timer.limits.torque, dyn)
    moving = [i for i in range(len(names)) if q1[i] != q0[i]]
    sub = tuple(names[i] for i in moving)
    T0 = timer.min_jerk_duration(q0, q1)
    warm = min_jerk(q0[moving], q1[moving], sub, T0, held_q=q0, dt=PLAN_DT)
    nlp = optimize_jerk_time(warm, bounds, dyn, label="jerk_time").trajectory
    q = np.tile(q0, (nlp.times.size, 1))
    dq, ddq, jerk = np.zeros_like(q), np.zeros_like(q), np.zeros_like(q)
    q[:, moving], dq[:, moving], ddq[:, moving], jerk[:, moving] = nlp.q, nlp.dq, nlp.ddq, nlp.jerk
    q[-1] = q1  # exactly at the goal
    shape = Trajectory(nlp.times, q, dq, ddq, jerk, names, None, "jerk_time")

    def build(T: float) -> Trajectory:
        return shape.retimed(T / shape.duration).resample(0.002)

    aim = bounds.scaled(velocity=MARGIN, acceleration=MARGIN, jerk=JERK_MARGIN, torque=MARGIN)
    fitted = fit_duration(build, aim, dyn, rel_tol=2e-3)
    plan = _Retimed(shape, fitted.duration)
    return _Retimed(shape, verified(plan.trajectory, fitted.duration, bounds, dyn))


_LAWS: dict[str, Callable[[Timer, FloatArray, FloatArray, RobotModel | None], Any]] = {
    "toppra": _toppra,
    "jerk_time": _jerk_time,
}
