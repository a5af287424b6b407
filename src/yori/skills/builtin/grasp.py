"""``grasp``: approach compliant, latch the object or tool, lift (seed 3.2, 4.4).

The grip force follows the seed's friction-aware law (section 4.4.1, :mod:`yori.grasping.force_law`)
for a two-finger grip with the object hanging under gravity in a level grip: ``f = SF * m g /
(2 mu)``, ``mu`` the object's material friction and the safety factor ``SF`` = 3. It is
reported in the outcome margins (and checked against the gripper's rating) -- the simulation
holds the latched object rigidly.
"""

from __future__ import annotations

import numpy as np

from yori.exceptions import InfeasibleError
from yori.skills.base import Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.params.grasp import GraspParams
from yori.skills.primitives import pick

__all__ = ["GRIPPER_MAX_FORCE", "Grasp", "friction_aware_force"]

GRIPPER_MAX_FORCE = 60.0
"""Rated grip force of the tool-changer gripper, N (assumption)."""
GRAVITY = 9.81


def friction_aware_force(mass: float, mu: float, safety_factor: float = 3.0) -> float:
    """Grip force per finger (seed 4.4.1) for an object of ``mass`` kg hanging in a level grip
    (:func:`yori.grasping.force_law.grip_forces` is the law for any orientation)."""
    from yori.grasping.force_law import level_grip_force

    return level_grip_force(mass, mu, safety_factor)


class Grasp(Skill):
    name = "grasp"
    params: GraspParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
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
        mu = float(spec.material.friction) if spec is not None else 0.5
        if isinstance(p.friction, float):  # the recipe names the coefficient
            mu = p.friction
        mass = float(spec.mass) if spec is not None else 0.0
        force = (
            p.force
            if isinstance(p.force, float)
            else friction_aware_force(mass, mu, p.safety_factor)
        )
        if force > GRIPPER_MAX_FORCE:
            raise InfeasibleError(
                f"grasp {p.object}: needs {force:.1f} N grip force (mu {mu}), gripper rated "
                f"{GRIPPER_MAX_FORCE:.0f} N"
            )
        stiffness = p.stiffness if isinstance(p.stiffness, float) else 400.0
        segments = pick(ctx, p.arm, p.object, stiffness)
        return SkillPlan(
            tuple(segments), ctx.state.q.copy(), {"grip_force_N": force, "friction": mu}
        )
