"""``grasp``: approach compliant, latch the object or tool, lift (seed 3.2, 4.4).

The grip force follows the seed's friction-aware law (section 4.4.1, :mod:`yori.grasping.force_law`)
for a two-finger grip with the object hanging under gravity in a level grip: ``f = SF * m g /
(2 mu)``, the safety factor ``SF`` = 3 and ``mu`` the coefficient the law believes
(:func:`yori.grasping.estimate.choose_friction`): the recipe's number, else the shipped
estimator's view of the object's SMDRA material, else its material's table value. It must stay
within the gripper's rating (:data:`yori.grasping.gripper.MAX_GRIP_FORCE`).

An object (not a tool-changer tool) is held by friction: the attach action carries the squeeze
and the law's mu, and the simulation lets the object go when its load exceeds what that squeeze
holds with the object's true friction (:mod:`yori.hardware.sim.grip`).

An object in a slot entered from the side (an oven's tray slot) is reached along the slot's
axis on a straight line, and taken out the same way (:mod:`yori.skills.slot_approach`).
"""

from __future__ import annotations

from dataclasses import replace
from types import MappingProxyType

import numpy as np

from yori.exceptions import InfeasibleError
from yori.grasping.gripper import MAX_GRIP_FORCE
from yori.kitchen.specs import ObjectSpec
from yori.skills.base import ActionKind, Segment, Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.params.grasp import GraspParams
from yori.skills.primitives import pick
from yori.skills.slot_approach import fetch, slot_of

__all__ = ["Grasp", "friction_aware_force"]


def friction_aware_force(mass: float, mu: float, safety_factor: float = 3.0) -> float:
    """Grip force per finger (seed 4.4.1) for an object of ``mass`` kg hanging in a level grip
    (:func:`yori.grasping.force_law.grip_forces` is the law for any orientation)."""
    from yori.grasping.force_law import level_grip_force

    return level_grip_force(mass, mu, safety_factor)


def _gripped(segments: list[Segment], force: float, mu: float) -> list[Segment]:
    """The segments with their attach action asking for a friction grip."""
    args = MappingProxyType({"grip_force": force, "grip_friction": mu})
    out = []
    for seg in segments:
        end = tuple(replace(a, args=args) if a.kind == ActionKind.ATTACH else a for a in seg.end)
        out.append(replace(seg, end=end) if end != seg.end else seg)
    return out


class Grasp(Skill):
    name = "grasp"
    params: GraspParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        from yori.grasping.estimate import choose_friction

        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        holding = ctx.state.held.get(p.arm)
        if holding is not None:
            raise InfeasibleError(
                f"grasp {p.object}: the {p.arm} arm already holds {holding.name}; the gripper "
                "latches one body at a time (grasping with a worn tool such as the tongs is not "
                "modelled yet: park the tool and grasp with the bare gripper)"
            )
        spec = ctx.layout.body(p.object)
        true_mu = float(spec.material.friction) if spec is not None else 0.5
        smdra = spec.material.smdra if spec is not None else None
        choice = choose_friction(p.friction, smdra, true_mu)
        mass = float(spec.mass) if spec is not None else 0.0
        force = (
            p.force
            if isinstance(p.force, float)
            else friction_aware_force(mass, choice.mu, p.safety_factor)
        )
        if force > MAX_GRIP_FORCE:
            raise InfeasibleError(
                f"grasp {p.object}: needs {force:.1f} N grip force (mu {choice.mu:.3f}, "
                f"{choice.source}), gripper rated {MAX_GRIP_FORCE:.0f} N"
            )
        stiffness = p.stiffness if isinstance(p.stiffness, float) else 400.0
        slot = slot_of(ctx, p.object)
        if slot is not None:  # in a slot entered from the side: in and out along its axis
            segments = fetch(ctx, p.arm, p.object, slot)
        else:
            segments = pick(ctx, p.arm, p.object, stiffness)
        if isinstance(spec, ObjectSpec):  # tools are latched by the tool changer
            segments = _gripped(segments, force, choice.mu)
        margins = {
            "grip_force_N": force,
            "friction": choice.mu,
            "friction_true": true_mu,
            "friction_estimated": 1.0 if choice.source == "estimate" else 0.0,
        }
        return SkillPlan(tuple(segments), ctx.state.q.copy(), margins)
