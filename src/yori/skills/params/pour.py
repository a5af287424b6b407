"""``pour``: tilt a held container over a frame and bring it back upright."""

from __future__ import annotations

from pydantic import Field

from yori.schemas.units import Angle, Duration
from yori.schemas.world import WorldIndex
from yori.skills.params.base import Arm, HoldableRef, TargetRef, TimedParams
from yori.skills.params.hands import Hands
from yori.skills.params.rules import require_holding

__all__ = ["PourParams"]


class PourParams(TimedParams):
    """Pour the contents of the held ``object`` into ``into``."""

    skill_name = "pour"

    arm: Arm = Field(description="Arm holding the container.")
    object: HoldableRef = Field(description="Held container (pot, pan, bowl).")
    into: TargetRef = Field(description="Receiving frame, object or tool (poured from above).")
    angle: Angle = Field(default=2.0944, gt=0.0, le=3.1416, description="Tilt (e.g. 120 deg).")
    duration: Duration = Field(
        default=3.0,
        gt=0.0,
        le=60.0,
        description="Tilt, hold and tilt back, a third each; the tilt takes longer where it "
        "would swing the rim the food leaves over faster than 0.15 m/s (it would fling it).",
    )

    def apply(self, hands: Hands, world: WorldIndex) -> Hands:
        require_holding(hands, self.arm, self.object, "object")
        return hands
