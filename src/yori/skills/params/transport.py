"""``transport``: move a held object to a frame, stiff, with inverse dynamics (seed 3.2)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from yori.schemas.units import Duration, Mass
from yori.schemas.world import WorldIndex
from yori.skills.params.base import (
    Arm,
    FrameRef,
    HoldableRef,
    Placement,
    Problem,
    SkillParams,
    TargetRef,
    TimedParams,
)
from yori.skills.params.hands import Hands
from yori.skills.params.rules import require_holding

__all__ = ["TransportParams"]


class TransportParams(TimedParams):
    """Carry the object the arm holds to ``to`` (through ``via``), stiff and payload-aware."""

    skill_name = "transport"

    arm: Arm = Field(description="Arm that carries the object.")
    object: HoldableRef = Field(description="What is carried (the arm must hold it).")
    to: TargetRef = Field(
        description="Target frame (deep_fryer.basket_mount), or above an object/tool."
    )
    via: list[FrameRef] = Field(default_factory=list, description="Via frames, in order.")
    payload: Mass | None = Field(
        default=None, ge=0.0, le=50.0, description="Carried mass; default: the kitchen's mass."
    )
    duration: Duration | None = Field(
        default=None, gt=0.0, le=60.0, description="Motion time; default: time-optimal."
    )
    keep_level: bool = Field(default=True, description="Keep the object upright (no tilt).")
    controller: Literal["inverse_dynamics", "impedance"] = Field(
        default="inverse_dynamics", description="Controller during the motion."
    )

    def bind(self, world: WorldIndex) -> tuple[SkillParams, list[Problem]]:
        params, problems = super().bind(world)
        if self.payload is None and self.object in world.masses:
            params = self.model_copy(update={"payload": world.masses[self.object]})
        return params, problems

    def apply(self, hands: Hands, world: WorldIndex) -> Hands:
        require_holding(hands, self.arm, self.object, "object")
        return hands

    def placement(self) -> Placement | None:
        return Placement(self.object, self.to, let_go=False)
