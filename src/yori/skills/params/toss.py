"""``toss``: compliant periodic motion of a held basket or pan (seasoning fries, seed 3.2)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from yori.schemas.units import Frequency, Length, Stiffness
from yori.schemas.world import WorldIndex
from yori.skills.params.base import Arm, HoldableRef, SkillParams
from yori.skills.params.hands import Hands
from yori.skills.params.rules import require_holding

__all__ = ["TossParams"]


class TossParams(SkillParams):
    """Shake the held object ``cycles`` times along ``axis`` with a compliant arm."""

    skill_name = "toss"

    arm: Arm = Field(description="Arm that tosses (compliant).")
    object: HoldableRef = Field(description="Held basket or pan.")
    amplitude: Length = Field(gt=0.0, le=0.15, description="Half stroke (e.g. 4 cm).")
    frequency: Frequency = Field(gt=0.0, le=5.0, description="Toss frequency (e.g. 2 Hz).")
    cycles: int = Field(default=5, ge=1, le=100, description="Number of periods.")
    axis: Literal["x", "y", "z"] = Field(default="z", description="Toss direction (tool frame).")
    stiffness: Stiffness | Literal["soft", "medium"] = Field(
        default="soft", description="Arm impedance while tossing (controller: impedance)."
    )
    controller: Literal["impedance", "mpc"] = Field(
        default="impedance",
        description=(
            "impedance: the compliant arm follows the stroke at `stiffness`; mpc: the "
            "jerk-optimised MPC tracks it (horizon 0.2 s, re-solved every 10 ms)."
        ),
    )

    def apply(self, hands: Hands, world: WorldIndex) -> Hands:
        require_holding(hands, self.arm, self.object, "object")
        return hands
