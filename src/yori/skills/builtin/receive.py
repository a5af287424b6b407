"""``receive``: catch a thrown box (seed chapter 5), in simulation.

**The throw.** In simulation the skill is its own thrower: the first segment starts with a
``throw`` action that puts the box (a free body) 1.8 m beyond its catch point, on the far side
from the robot, and gives it the velocity of the ballistic arc that passes the catch point after
:data:`FLIGHT_TIME` seconds. The catch point is the ``catch_zone`` frame plus a seeded offset
inside the declared ``radius`` (uniform in the ball; the seed defaults to a stable hash of the
box and the zone, so validation and execution see the same throw). On hardware the launch state
would come from perception; the rest of the skill is the same.

**Flight prediction.** Drag-free projectile (:class:`Flight`); MuJoCo's cell has no air
density or viscosity, so the closed form is the simulated flight up to the integrator's error
(about 0.5 g dt t, i.e. 5 mm after 1 s at 1 kHz).

**Intercept (policy ``mpc``).** A model-based intercept planner: a one-shot, finite-horizon
search over candidate intercept times on the descending branch of the predicted flight (the
catch point and +-0.12 s around it). For each candidate the box's pose fixes the tool point
(palm up, the box centre at the tool point), IK gives the arm's configuration (waist included
outside ``parallel`` blocks) and the fastest minimum-jerk approach within
:data:`APPROACH_SPEED` of the velocity, acceleration and jerk limits gives the arrival time. Feasible
candidates reach the pose at least :data:`LEAD_MARGIN` before the box; the cheapest (joint
travel, plus a pull towards the declared catch point) wins. There is no re-planning from
measured box positions during the flight (the sim's flight matches the prediction).

**Learned policies** (``lpt``: latent plan transformer, ``diffusion``: diffusion policy; seed
chapter 5, trained on human demonstrations, :mod:`yori.learning.receive`). The robot turns so
that the catching arm's plane contains the flight, moves to the policy's ready pose, and the
policy (the shipped weights) runs at plan time in closed loop against the predicted flight at
50 Hz; its actions, interpolated, are the ``reach`` segment (stiff, starts the throw), the
``catch`` segment (compliant from :data:`IMPACT_LEAD` before the predicted latch, ends at the
latch), the ``absorb`` segment (compliant: what the policy does after the catch) and a stiff
``hold``. Needs the ``learning`` extra (torch).

**Segments.** ``intercept`` (stiff, inverse dynamics; starts the throw), ``catch`` (compliant
at ``stiffness``: waits for the box and ends when the box centre is within
:data:`CAPTURE_DISTANCE` of the tool point, then the gripper latches it), ``hold`` (compliant,
``hold`` seconds). Success = caught (the latch fired) and still held at the end of ``hold``.
"""

from __future__ import annotations

import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import HardwareError, InfeasibleError, InvalidInputError, NoSolutionFound
from yori.planning.joint_planner import ToolTarget
from yori.skills.base import Action, ActionKind, ControlMode, Segment, Skill, SkillPlan
from yori.skills.context import Held, PlanContext, Runtime
from yori.skills.params.receive import ReceiveParams
from yori.skills.primitives import payloads

__all__ = [
    "CAPTURE_DISTANCE",
    "Flight",
    "Intercept",
    "InterceptUnreachable",
    "PolicyUnavailable",
    "Receive",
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
CAPTURE_DISTANCE = 0.05
"""The latch closes when the box centre is this close to the tool point, m."""
LEAD_MARGIN = 0.1
"""The arm must be at the intercept pose this long before the box, s."""
APPROACH_SPEED = 0.9
"""Fraction of the velocity, acceleration and jerk limits the intercept approach may use."""
CATCH_SLACK = 0.3
"""How long after the predicted arrival the catch segment still waits, s."""
IMPACT_LEAD = 0.08
"""Learned policies: the arm turns compliant this long before the predicted latch, s (the box
touches the gripper before its centre is within the latch distance)."""
DROP_DISTANCE = 0.05
"""At the end of ``hold`` the box centre must be within this of where it was latched, m."""
AXIS_WEIGHT = 0.3
"""The gripper axis is a soft IK goal (the position is exact): the arm's shoulder offset tilts
the one level direction it can hold slightly away from :func:`_facing`'s estimate."""
READY_RADIUS = 0.55
"""Distance of the ready pose's tool point from the waist axis (inside the module ring), m."""
CANDIDATES = np.linspace(-0.1, 0.1, 9)
"""Intercept times tried around the nominal catch time, s."""
POLICIES: Mapping[str, str] = {
    "mpc": "model-based intercept planner (available)",
    "lpt": "latent plan transformer (learned from demonstrations; needs torch)",
    "diffusion": "diffusion policy (learned from demonstrations; needs torch)",
}
_STIFFNESS = {"soft": 200.0, "medium": 600.0}


class PolicyUnavailable(InvalidInputError):
    """The requested receive policy is not available (learned policies do not ship)."""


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
    t_v = float(np.max(1.875 * d / (APPROACH_SPEED * lim.velocity)))
    t_a = float(np.max(np.sqrt(5.773502691896258 * d / (APPROACH_SPEED * lim.acceleration))))
    t_j = float(np.max(np.cbrt(60.0 * d / (APPROACH_SPEED * lim.jerk))))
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


class Receive(Skill):
    """Catch a thrown box (module docstring)."""

    name = "receive"
    params: ReceiveParams

    def __init__(
        self, params: ReceiveParams, offset: FloatArray | None = None, seed: int | None = None
    ) -> None:
        super().__init__(params)
        self.offset = offset
        """Catch-point offset from the zone centre (world, m); default: seeded in the radius."""
        self.seed = seed
        """Seed of the offset; default: a stable hash of the object and the catch zone."""

    def throw(self, ctx: PlanContext) -> Flight:
        """The (deterministic) throw this call receives."""
        p = self.params
        offset = self.offset
        if offset is None:
            seed = self.seed
            if seed is None:
                seed = zlib.crc32(f"{p.object}@{p.catch_zone}".encode())
            offset = catch_offset(float(p.radius), seed)
        catch = ctx.frame(p.catch_zone)[:3, 3] + np.asarray(offset, dtype=float)
        return plan_throw(catch, ctx.world_T_body[:2, 3])

    def plan(self, ctx: PlanContext, q_start: FloatArray) -> SkillPlan:
        """Predict the flight, then (``policy: mpc``) choose the intercept and plan ready,
        approach, catch and hold; a learned policy plans in :meth:`_plan_learned`.

        Long because the four phases share the flight, the intercept and the catch conditions."""
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        spec = ctx.layout.objects().get(p.object)
        box_half = float(spec.size[2]) / 2.0 if spec is not None else 0.06
        mass = float(spec.mass) if spec is not None else 0.2
        flight = self.throw(ctx)
        if flight.flight_time > p.timeout:
            raise InfeasibleError(
                f"the box flies {flight.flight_time:.2f} s, longer than timeout {p.timeout:g} s"
            )
        if p.policy != "mpc":
            return self._plan_learned(ctx, q_start, flight, box_half, mass)
        segments: list[Segment] = []
        q_ready = _ready_pose(ctx, p.arm, flight, q_start)
        if q_ready is not None:
            segments.append(
                Segment(
                    label="ready to catch",
                    duration=(t := ctx.planner.duration_for(q_start, q_ready)),
                    trajectory=ctx.planner.segment(q_start, q_ready, t),
                    modes={p.arm: ControlMode.stiff()},
                    payloads=payloads(ctx),
                )
            )
            q_start = q_ready
        icpt = plan_intercept(ctx, p.arm, flight, q_start, box_half)
        stiffness = p.stiffness if isinstance(p.stiffness, float) else _STIFFNESS[p.stiffness]
        soft = ControlMode.compliant(stiffness)
        carried = payloads(ctx)
        approach = Segment(
            label=f"intercept at {np.round(icpt.tcp, 2).tolist()} (lead {icpt.lead:.2f} s)",
            duration=icpt.approach_time,
            trajectory=ctx.planner.segment(q_start, icpt.q, icpt.approach_time),
            modes={p.arm: ControlMode.stiff()},
            start=(
                Action(
                    ActionKind.THROW,
                    target=p.object,
                    args={"position": flight.launch.copy(), "velocity": flight.velocity.copy()},
                ),
            ),
            payloads=carried,
        )
        ctx.state = ctx.state.with_q(icpt.q.copy())
        near, missed, still_held = _conditions(p.arm, p.object, box_half)
        wait = icpt.lead + CATCH_SLACK
        catch = Segment(
            label=f"catch {p.object}",
            duration=wait,
            trajectory=ctx.planner.segment(icpt.q, icpt.q, wait),
            modes={p.arm: soft},
            until=near,
            check=missed,
            payloads=carried,
        )
        # belief: the box is held with its centre at the tool point, upright
        T_box = np.eye(4)
        T_box[:3, 3] = icpt.tcp - np.array([0.0, 0.0, box_half])
        ctx.state = ctx.state.with_pose(p.object, T_box)
        tcp_box = np.asarray(np.linalg.solve(ctx.tcp(p.arm, icpt.q), T_box), dtype=np.float64)
        ctx.state = ctx.state.with_held(p.arm, Held(p.object, tcp_box, mass))
        hold_for = max(float(p.hold), 0.02)
        hold_seg = Segment(
            label=f"hold {p.object} {p.hold:g} s",
            duration=hold_for,
            trajectory=ctx.planner.segment(icpt.q, icpt.q, hold_for),
            modes={p.arm: soft},
            start=(Action(ActionKind.ATTACH, arm=p.arm, target=p.object),),
            check=still_held,
            payloads=payloads(ctx),
        )
        margins = {
            "intercept_lead_s": icpt.lead,
            "intercept_time_s": icpt.time,
            "approach_time_s": icpt.approach_time,
            "catch_offset_m": float(
                np.linalg.norm(flight.catch_point - ctx.frame(p.catch_zone)[:3, 3])
            ),
            "impact_speed_m_s": float(np.linalg.norm(flight.speed_at(icpt.time))),
        }
        segments += [approach, catch, hold_seg]
        return SkillPlan(tuple(segments), icpt.q.copy(), margins)

    def _plan_learned(
        self, ctx: PlanContext, q_start: FloatArray, flight: Flight, box_half: float, mass: float
    ) -> SkillPlan:
        """``policy: lpt | diffusion`` (module docstring; :mod:`yori.skills.builtin.receive_learned`)."""
        from yori.exceptions import MissingExtraError

        try:
            from yori.skills.builtin.receive_learned import learned_plan

            return learned_plan(self, ctx, q_start, flight, box_half, mass)
        except MissingExtraError as exc:
            p = self.params
            raise PolicyUnavailable(
                f"receive policy {p.policy!r} ({POLICIES[p.policy]}): {exc}; 'mpc' needs nothing"
            ) from exc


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


def _pose(rt: Runtime, name: str) -> FloatArray:
    cell = rt.cell  # the simulated cell (object poses); the throw refuses to run without one
    if cell is None:
        raise HardwareError("receive needs the simulated box: no perception on hardware yet")
    return np.asarray(cell.object_pose(name), dtype=np.float64)


def _box_centre(rt: Runtime, name: str, box_half: float) -> FloatArray:
    T = _pose(rt, name)
    return np.asarray(T[:3, 3] + T[:3, 2] * box_half, dtype=float)


def _conditions(arm: str, name: str, box_half: float) -> tuple[Any, Any, Any]:
    """``until``/``check`` closures of the catch and hold segments."""
    latched: dict[str, FloatArray] = {}

    def gap(rt: Runtime) -> float:
        tcp = rt.ctx.tcp(arm, rt.state.q)[:3, 3]
        return float(np.linalg.norm(_box_centre(rt, name, box_half) - tcp))

    def near(rt: Runtime) -> bool:
        d = gap(rt)
        rt.catch_closest[name] = min(rt.catch_closest.get(name, np.inf), d)
        if d < CAPTURE_DISTANCE:
            tcp = rt.ctx.tcp(arm, rt.state.q)
            latched["tcp_box"] = np.asarray(np.linalg.solve(tcp, _pose(rt, name)), dtype=np.float64)
            return True
        return False

    def missed(rt: Runtime) -> str | None:
        if "tcp_box" in latched:
            return None
        closest = rt.catch_closest.get(name, np.inf)
        return f"{name} was not caught (closest {closest:.3f} m, capture {CAPTURE_DISTANCE} m)"

    def still_held(rt: Runtime) -> str | None:
        cell = rt.cell
        if cell is not None and cell.held(arm) != name:
            return f"{name} is no longer latched by the {arm} arm"
        tcp_box = np.linalg.solve(rt.ctx.tcp(arm, rt.state.q), _pose(rt, name))
        drift = float(np.linalg.norm(tcp_box[:3, 3] - latched["tcp_box"][:3, 3]))
        if drift > DROP_DISTANCE:
            return f"{name} slipped {drift:.3f} m in the {arm} gripper"
        rt.caught.append(name)
        return None

    return near, missed, still_held
