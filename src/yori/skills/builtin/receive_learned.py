"""The ``receive`` skill's segments for a learned policy (``policy: lpt | diffusion``).

:func:`learned_plan` rolls the policy out (:func:`yori.learning.receive.plan.plan_policy`) and
cuts its knots into the skill's segments: ``ready`` (stiff, face the throw, the policy's ready
pose), ``reach`` (stiff, starts the throw), ``catch`` (compliant from ``IMPACT_LEAD`` before
the predicted latch until the latch), ``absorb`` (compliant, the policy's motion after the
catch, the box attached) and a stiff ``hold`` (the impedance's low rotational stiffness lets
the wrist sag past the tracking guard under the box).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori.skills.base import Action, ActionKind, ControlMode, Segment, SkillPlan
from yori.skills.primitives import payloads
from yori.world.state import Held

__all__ = ["learned_plan"]

FloatArray = NDArray[np.float64]


def learned_plan(
    skill: Any, ctx: Any, q_start: FloatArray, flight: Any, box_half: float, mass: float
) -> SkillPlan:
    """The segments of a learned receive policy's catch (module docstring)."""
    from yori.learning.receive.plan import plan_policy
    from yori.skills.builtin.receive import CAPTURE_DISTANCE

    p = skill.params
    pp = plan_policy(
        ctx, p.arm, p.policy, flight, q_start, box_half, CAPTURE_DISTANCE, skill.seed or 0
    )
    segments, still_held = _segments(p, ctx, q_start, flight, pp, box_half)
    k = int(np.searchsorted(pp.times, pp.latch))
    walls = pp.rollout.act_seconds
    margins = {
        "intercept_time_s": pp.latch,
        "policy_closest_m": pp.rollout.closest,
        "policy_act_mean_s": float(walls.mean()),
        "policy_act_max_s": float(walls.max()),
        "catch_offset_m": float(
            np.linalg.norm(flight.catch_point - ctx.frame(p.catch_zone)[:3, 3])
        ),
        "impact_speed_m_s": float(np.linalg.norm(flight.speed_at(pp.latch))),
    }
    after = _after_latch(p, ctx, pp, k, box_half, mass, still_held)
    return SkillPlan((*segments, *after), pp.q[-1].copy(), margins)


def _stiffness(p: Any) -> float:
    from yori.skills.builtin.receive import _STIFFNESS

    return float(p.stiffness) if isinstance(p.stiffness, float) else _STIFFNESS[p.stiffness]


def _segments(
    p: Any, ctx: Any, q_start: FloatArray, flight: Any, pp: Any, box_half: float
) -> tuple[tuple[Segment, ...], Any]:
    """``ready``, ``reach`` and ``catch`` (module docstring), and the ``hold``'s check."""
    from yori.skills.builtin.receive import CATCH_SLACK, IMPACT_LEAD, _conditions

    names = ctx.robot.joint_names
    k = int(np.searchsorted(pp.times, pp.latch))
    carried = payloads(ctx)
    t_ready = ctx.planner.duration_for(q_start, pp.q_ready)
    ready = Segment(
        label="ready to catch (facing the throw)",
        duration=t_ready,
        trajectory=ctx.planner.segment(q_start, pp.q_ready, t_ready),
        modes={p.arm: ControlMode.stiff()},
        payloads=carried,
    )
    near, missed, still_held = _conditions(p.arm, p.object, box_half)  # they share the latch
    reach_end = min(k + round(CATCH_SLACK / pp.times[1]), pp.times.size - 1)
    c = max(1, int(np.searchsorted(pp.times, pp.latch - IMPACT_LEAD)))
    throw = Action(
        ActionKind.THROW,
        target=p.object,
        args={"position": flight.launch.copy(), "velocity": flight.velocity.copy()},
    )
    reach = Segment(
        label=f"{p.policy} policy: reach for {p.object}",
        duration=float(pp.times[c]),
        trajectory=pp.trajectory(0, c, names),
        modes={p.arm: ControlMode.stiff()},
        start=(throw,),
        payloads=carried,
    )
    catch = Segment(
        label=f"{p.policy} policy: catch {p.object} (latch at {pp.latch:.2f} s)",
        duration=float(pp.times[reach_end] - pp.times[c]),
        trajectory=pp.trajectory(c, reach_end, names),
        modes={p.arm: ControlMode.compliant(_stiffness(p))},
        until=near,
        check=missed,
        payloads=carried,
    )
    return (ready, reach, catch), still_held


def _after_latch(
    p: Any, ctx: Any, pp: Any, k: int, box_half: float, mass: float, still_held: Any
) -> tuple[Segment, Segment]:
    """The belief after the catch, ``absorb`` and ``hold`` (module docstring)."""
    names = ctx.robot.joint_names
    q_end = pp.q[-1]
    T_box = np.eye(4)
    T_box[:3, 3] = ctx.tcp(p.arm, pp.q[k])[:3, 3] - np.array([0.0, 0.0, box_half])
    ctx.state = ctx.state.with_q(q_end)
    tcp_box = np.asarray(np.linalg.solve(ctx.tcp(p.arm, pp.q[k]), T_box), dtype=np.float64)
    ctx.state = ctx.state.with_held(p.arm, Held(p.object, tcp_box, mass))
    ctx.state = ctx.state.with_pose(p.object, ctx.tcp(p.arm, q_end) @ tcp_box)
    hold_for = max(float(p.hold), 0.02)
    absorb = Segment(
        label=f"{p.policy} policy: absorb {p.object}",
        duration=float(pp.times[-1] - pp.times[k]),
        trajectory=pp.trajectory(k, pp.times.size - 1, names),
        modes={p.arm: ControlMode.compliant(_stiffness(p))},
        start=(Action(ActionKind.ATTACH, arm=p.arm, target=p.object),),
        payloads=payloads(ctx),
    )
    hold = Segment(
        label=f"hold {p.object} {p.hold:g} s",
        duration=hold_for,
        trajectory=ctx.planner.segment(q_end, q_end, hold_for),
        modes={p.arm: ControlMode.stiff()},
        check=still_held,
        payloads=payloads(ctx),
    )
    return absorb, hold
