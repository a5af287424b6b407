"""The thrown box's flight and the model-based intercept of ``receive``: the drag-free
:class:`Flight` of a seeded throw (:func:`plan_throw`, :func:`catch_offset`), the ready pose
that faces it and the intercept on its descending branch (:func:`plan_intercept`; see
:mod:`yori.skills.builtin.receive`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import InfeasibleError, NoSolutionFound
from yori.planning.joint_planner import ToolTarget
from yori.planning.min_jerk import PEAK_ACCELERATION, PEAK_JERK, PEAK_VELOCITY
from yori.skills.context import PlanContext

__all__ = [
    "Flight",
    "Intercept",
    "InterceptUnreachable",
    "catch_offset",
    "plan_intercept",
    "plan_throw",
]

FloatArray = NDArray[np.float64]
GRAVITY = np.array([0.0, 0.0, -9.81])
FLIGHT_TIME = 0.6
"""Time from launch to the catch point, s."""
CATCH_SPEED = 2.5
"""Horizontal speed of the box at the catch point, towards the robot, m/s."""
CATCH_SINK = 1.5
"""Downward speed of the box at the catch point, m/s."""
LEAD_MARGIN = 0.1
"""The arm must be at the intercept pose this long before the box, s."""
APPROACH_SPEED = 0.9
"""Fraction of the velocity, acceleration and jerk limits the intercept approach may use."""
AXIS_WEIGHT = 0.3
"""The gripper axis is a soft IK goal (the position is exact): the arm's shoulder offset tilts
the one level direction it can hold slightly away from :func:`_facing`'s estimate."""
READY_RADIUS = 0.55
"""Distance of the ready pose's tool point from the waist axis (inside the module ring), m."""
CANDIDATES = np.linspace(-0.1, 0.1, 9)
"""Intercept times tried around the nominal catch time, s."""


class InterceptUnreachable(InfeasibleError):
    """No intercept pose on the predicted flight is reachable in time by the catching arm."""


@dataclass(frozen=True)
class Flight:
    """Drag-free flight of the box's body origin (its bottom-face centre), world frame."""

    launch: FloatArray
    velocity: FloatArray
    catch_point: FloatArray
    """Where the body origin passes at ``flight_time`` (the declared catch point)."""
    flight_time: float

    def position(self, t: float) -> FloatArray:
        return self.launch + self.velocity * t + 0.5 * GRAVITY * t * t

    def speed_at(self, t: float) -> FloatArray:
        return self.velocity + GRAVITY * t


def plan_throw(
    catch_point: FloatArray,
    robot_xy: FloatArray,
    flight_time: float = FLIGHT_TIME,
    speed: float = CATCH_SPEED,
    sink: float = CATCH_SINK,
) -> Flight:
    """The throw whose body origin passes ``catch_point`` after ``flight_time``, moving towards
    the robot at ``speed`` (horizontal) and down at ``sink`` (m/s): a flat, late arc that has
    cleared the modules' tops when it arrives (the launch point is the flight run backwards)."""
    c = np.asarray(catch_point, dtype=float)
    direction = c[:2] - np.asarray(robot_xy, dtype=float)
    direction /= max(float(np.linalg.norm(direction)), 1e-9)
    v_catch = np.array([*(-speed * direction), -sink])
    launch = c - v_catch * flight_time + 0.5 * GRAVITY * flight_time**2
    return Flight(launch, v_catch - GRAVITY * flight_time, c.copy(), flight_time)


def catch_offset(radius: float, seed: int) -> FloatArray:
    """A seeded offset uniform in the ball of ``radius`` (the declared catch envelope)."""
    rng = np.random.default_rng(seed)
    direction = rng.normal(size=3)
    direction /= np.linalg.norm(direction)
    return np.asarray(direction * radius * rng.random() ** (1.0 / 3.0), dtype=float)


@dataclass(frozen=True)
class Intercept:
    """The chosen intercept: when, where (tool point, world) and the arm's configuration."""

    time: float
    tcp: FloatArray
    q: FloatArray
    approach_time: float

    @property
    def lead(self) -> float:
        """How long the arm waits at the intercept pose before the box arrives, s."""
        return self.time - self.approach_time


def _approach_time(ctx: PlanContext, q0: FloatArray, q1: FloatArray) -> float:
    lim = ctx.planner.limits
    d = np.abs(q1 - q0)
    t_v = float(np.max(PEAK_VELOCITY * d / (APPROACH_SPEED * lim.velocity)))
    t_a = float(np.max(np.sqrt(PEAK_ACCELERATION * d / (APPROACH_SPEED * lim.acceleration))))
    t_j = float(np.max(np.cbrt(PEAK_JERK * d / (APPROACH_SPEED * lim.jerk))))
    return max(0.2, t_v, t_a, t_j)


def plan_intercept(
    ctx: PlanContext, arm: str, flight: Flight, q0: FloatArray, box_half: float
) -> Intercept:
    """The model-based intercept (module docstring); raises :class:`InterceptUnreachable`."""
    best: tuple[float, Intercept] | None = None
    reasons: list[str] = []
    for dt in CANDIDATES:
        t = flight.flight_time + float(dt)
        if flight.speed_at(t)[2] >= 0.0:  # still rising: the palm cannot come from below
            continue
        centre = flight.position(t) + np.array([0.0, 0.0, box_half])
        T = np.eye(4)
        T[:3, 3] = centre
        body = ctx.to_body(T)
        axis = _facing(ctx, arm, q0, body[:3, 3])
        target = ToolTarget(body[:3, 3].copy(), axis, "intercept", axis_weight=AXIS_WEIGHT)
        try:
            q = ctx.planner.reach(arm, target, q0, with_waist=False).q
        except NoSolutionFound as exc:
            reasons.append(f"t={t:.2f} s: {exc}")
            continue
        approach = _approach_time(ctx, q0, q)
        cand = Intercept(t, centre, q, approach)
        if cand.lead < LEAD_MARGIN:
            reasons.append(
                f"t={t:.2f} s: the arm needs {approach:.2f} s, {cand.lead:+.2f} s lead "
                f"(< {LEAD_MARGIN} s)"
            )
            continue
        cost = float(np.abs(q - q0).sum()) + 5.0 * abs(float(dt))
        if best is None or cost < best[0]:
            best = (cost, cand)
    if best is None:
        where = np.round(flight.catch_point, 3).tolist()
        detail = reasons[len(reasons) // 2] if reasons else "the box never descends"
        raise InterceptUnreachable(
            f"the box's flight through {where} has no intercept in reach of the {arm} arm "
            f"in time ({len(CANDIDATES)} intercept times tried; e.g. {detail})"
        )
    return best[1]


def _ready_pose(ctx: PlanContext, arm: str, flight: Flight, q0: FloatArray) -> FloatArray | None:
    """Face the throw and get ready: outside ``parallel`` blocks the waist turns so that the
    catch point lies straight ahead of the catching arm's shoulder; the tool point goes to the
    catch height, :data:`READY_RADIUS` from the waist axis on the line to the catch point
    (inside the module ring: the joint-space paths are collision-unaware, and neither this
    motion nor the intercept then sweeps the hand through a module). ``None`` when unreachable
    (the intercept then starts from ``q0``)."""
    body = ctx.to_body(np.block([[np.eye(3), flight.catch_point[:, None]], [0, 0, 0, 1]]))
    p = body[:3, 3].copy()
    r = float(np.hypot(p[0], p[1]))
    q_from = q0.copy()
    if ctx.with_waist:
        lateral = float(ctx.robot.fk(np.zeros_like(q0), f"{arm}_tcp")[1, 3])
        turn = float(np.arctan2(p[1], p[0]) - np.arcsin(np.clip(lateral / max(r, 1e-6), -1, 1)))
        lo, hi = ctx.planner.limits.lower[0], ctx.planner.limits.upper[0]
        q_from[0] = float(np.clip(turn, lo, hi))
    if r > READY_RADIUS:
        p[:2] *= READY_RADIUS / r
    try:
        axis = _facing(ctx, arm, q_from, p)
        target = ToolTarget(p, axis, "ready to catch", axis_weight=AXIS_WEIGHT)
        return ctx.planner.reach(arm, target, q_from, with_waist=False).q
    except NoSolutionFound:
        return None


def _facing(ctx: PlanContext, arm: str, q: FloatArray, p_body: FloatArray) -> FloatArray:
    """The gripper's axis at a catch position (body frame): horizontal, from the arm's shoulder
    towards the point (the only level axis a 5-joint arm can hold there: it lies in the arm's
    vertical plane). The forearm then stays level behind the hand, above the modules'
    worktops, and the box comes into the open gripper from the front, from the thrower's side."""
    shoulder = ctx.robot.fk(q, f"{arm}_link2")[:3, 3]
    d = np.array([p_body[0] - shoulder[0], p_body[1] - shoulder[1], 0.0])
    n = float(np.linalg.norm(d))
    return d / n if n > 1e-6 else np.array([1.0, 0.0, 0.0])
