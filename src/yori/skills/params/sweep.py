"""``sweep``: two arms: the pan arm stiff, the squeegee arm compliant pressing down (seed 3.2)."""

from __future__ import annotations

from pydantic import Field, model_validator

from yori.schemas.units import Force, Length
from yori.schemas.world import WorldIndex
from yori.skills.params.base import Arm, HoldableRef, TargetRef, TimedParams
from yori.skills.params.hands import Hands
from yori.skills.params.rules import require_holding

__all__ = ["SweepParams"]


class SweepParams(TimedParams):
    """Sweep the pan's contents with the squeegee (optionally over ``into``, e.g. a plate)."""

    skill_name = "sweep"

    pan_arm: Arm = Field(description="Arm holding the pan (stiff).")
    squeegee_arm: Arm = Field(description="Arm holding the squeegee (compliant, pressing).")
    pan: HoldableRef = Field(description="The pan.")
    squeegee: HoldableRef = Field(description="The squeegee tool.")
    into: TargetRef | None = Field(
        default=None, description="Where the contents go (frame, plate)."
    )
    strokes: int = Field(default=3, ge=1, le=20, description="Number of strokes.")
    stroke_length: Length = Field(default=0.2, gt=0.0, le=0.4, description="Stroke length.")
    press_force: Force = Field(default=5.0, gt=0.0, le=30.0, description="Downward force.")

    @model_validator(mode="after")
    def _two_arms(self) -> SweepParams:
        if self.pan_arm == self.squeegee_arm:
            raise ValueError("pan_arm and squeegee_arm must be different arms")
        return self

    def arms(self) -> tuple[str, ...]:
        return (self.pan_arm, self.squeegee_arm)

    def apply(self, hands: Hands, world: WorldIndex) -> Hands:
        require_holding(hands, self.pan_arm, self.pan, "pan")
        require_holding(hands, self.squeegee_arm, self.squeegee, "squeegee")
        return hands
