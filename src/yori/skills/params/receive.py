"""``receive``: catch a thrown box: intercept, absorb compliantly, hold (seed chapter 5)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from yori.schemas.units import Duration, Length, Stiffness
from yori.schemas.world import WorldIndex
from yori.skills.params.base import Arm, FrameRef, ObjectRef, SkillParams
from yori.skills.params.hands import Hands, Holding
from yori.skills.params.rules import require_empty

__all__ = ["ReceiveParams"]


class ReceiveParams(SkillParams):
    """Wait at ``catch_zone`` for ``object`` to be thrown and catch it."""

    skill_name = "receive"

    arm: Arm = Field(description="Arm that catches (bare gripper).")
    object: ObjectRef = Field(description="The box to be caught.")
    catch_zone: FrameRef = Field(description="Centre of the catch envelope.")
    radius: Length = Field(default=0.15, gt=0.0, le=0.5, description="Catch envelope radius.")
    policy: Literal["mpc", "lpt", "diffusion"] = Field(
        default="mpc", description="Intercept planner: MPC, latent plan transformer, diffusion."
    )
    stiffness: Stiffness | Literal["soft", "medium"] = Field(
        default="soft", description="Impedance at impact."
    )
    controller: Literal["inverse_dynamics", "mpc"] = Field(
        default="inverse_dynamics",
        description=(
            "Controller of the intercept approach (model-based intercept): inverse dynamics, or "
            "the jerk-optimised MPC over the approach's own trajectory; the catch is compliant."
        ),
    )
    hold: Duration = Field(default=1.0, ge=0.0, le=30.0, description="Hold time for success.")
    timeout: Duration = Field(default=10.0, gt=0.0, le=600.0, description="Wait for the throw.")

    def apply(self, hands: Hands, world: WorldIndex) -> Hands:
        require_empty(hands, self.arm, "arm")
        return hands.set(self.arm, Holding(item=self.object))
