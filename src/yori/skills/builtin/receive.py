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
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import InfeasibleError, InvalidInputError
from yori.skills.base import Action, ActionKind, ControlMode, Segment, Skill, SkillPlan
from yori.skills.builtin.receive_catch import CAPTURE_DISTANCE, _conditions
from yori.skills.builtin.receive_flight import (
    LEAD_MARGIN,
    Flight,
    Intercept,
    InterceptUnreachable,
    _ready_pose,
    catch_offset,
    plan_intercept,
    plan_throw,
)
from yori.skills.context import Held, PlanContext
from yori.skills.params.receive import ReceiveParams
from yori.skills.primitives import payloads

__all__ = [
    "CAPTURE_DISTANCE",
    "LEAD_MARGIN",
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
CATCH_SLACK = 0.3
"""How long after the predicted arrival the catch segment still waits, s."""
IMPACT_LEAD = 0.08
"""Learned policies: the arm turns compliant this long before the predicted latch, s (the box
touches the gripper before its centre is within the latch distance)."""
POLICIES: Mapping[str, str] = {
    "mpc": "model-based intercept planner (available)",
    "lpt": "latent plan transformer (learned from demonstrations; needs torch)",
    "diffusion": "diffusion policy (learned from demonstrations; needs torch)",
}
_STIFFNESS = {"soft": 200.0, "medium": 600.0}


class PolicyUnavailable(InvalidInputError):
    """The requested receive policy is not available (learned policies do not ship)."""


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
        approach, catch and hold; a learned policy plans in :meth:`_plan_learned`."""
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
        segments += self._catch(ctx, flight, icpt, q_start, box_half, mass)
        margins = {
            "intercept_lead_s": icpt.lead,
            "intercept_time_s": icpt.time,
            "approach_time_s": icpt.approach_time,
            "catch_offset_m": float(
                np.linalg.norm(flight.catch_point - ctx.frame(p.catch_zone)[:3, 3])
            ),
            "impact_speed_m_s": float(np.linalg.norm(flight.speed_at(icpt.time))),
        }
        return SkillPlan(tuple(segments), icpt.q.copy(), margins)

    def _catch(
        self,
        ctx: PlanContext,
        flight: Flight,
        icpt: Intercept,
        q_start: FloatArray,
        box_half: float,
        mass: float,
    ) -> list[Segment]:
        """The intercept approach (stiff, starts the throw), the compliant catch that waits for
        the box, and the hold; the belief after it has the box held upright at the tool point."""
        p = self.params
        stiffness = p.stiffness if isinstance(p.stiffness, float) else _STIFFNESS[p.stiffness]
        soft = ControlMode.compliant(stiffness)
        carried = payloads(ctx)
        approach = _approach(ctx, p, flight, icpt, q_start, carried)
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
        return [approach, catch, hold_seg]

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


def _approach(
    ctx: PlanContext,
    p: ReceiveParams,
    flight: Flight,
    icpt: Intercept,
    q_start: FloatArray,
    carried: Any,
) -> Segment:
    """The intercept approach (stiff or under the MPC; it starts the throw), by minimum jerk
    whatever the step's timing law: its duration is the quintic's shortest at
    ``APPROACH_SPEED`` x the full limits (``receive_flight``), and another law's motion
    squeezed into it exceeds them (TOPP-RA's: the jerk limit)."""
    with ctx.timed("min_jerk"):
        to_intercept = ctx.planner.segment(q_start, icpt.q, icpt.approach_time)
    return Segment(
        label=f"intercept at {np.round(icpt.tcp, 2).tolist()} (lead {icpt.lead:.2f} s)",
        duration=icpt.approach_time,
        trajectory=to_intercept,
        modes={
            p.arm: ControlMode.mpc(to_intercept) if p.controller == "mpc" else ControlMode.stiff()
        },
        start=(
            Action(
                ActionKind.THROW,
                target=p.object,
                args={"position": flight.launch.copy(), "velocity": flight.velocity.copy()},
            ),
        ),
        payloads=carried,
    )
