"""``release``: open the gripper / unlatch (optionally after placing at a frame)."""

from __future__ import annotations

from pydantic import Field

from yori.schemas.world import WorldIndex
from yori.skills.params.base import Arm, ObjectRef, Placement, TargetRef, TimedParams
from yori.skills.params.hands import Hands, Holding
from yori.skills.params.rules import require_holding

__all__ = ["ReleaseParams"]


class ReleaseParams(TimedParams):
    """Let go of the held object where it is, or place it at ``at`` first."""

    skill_name = "release"

    arm: Arm = Field(description="Arm that releases.")
    object: ObjectRef = Field(description="The held object (checked against the arm's state).")
    at: TargetRef | None = Field(
        default=None,
        description="Place the object here first: a frame, or on top of an object or tool "
        "(food onto a plate).",
    )

    def apply(self, hands: Hands, world: WorldIndex) -> Hands:
        require_holding(hands, self.arm, self.object, "object")
        held = hands.of(self.arm)
        return hands.set(self.arm, Holding(tool=held.tool, item=None))

    def placement(self) -> Placement | None:
        return Placement(self.object, self.at, let_go=True)
