"""``dispense``: dose a spice from the spice dispenser, optionally into a held container."""

from __future__ import annotations

from pydantic import Field, model_validator

from yori.schemas.units import Mass
from yori.schemas.world import WorldIndex
from yori.skills.params.appliance import check_command
from yori.skills.params.base import ApplianceRef, Arm, FrameRef, HoldableRef, Problem, SkillParams
from yori.skills.params.hands import Hands
from yori.skills.params.rules import require_holding

__all__ = ["DispenseParams"]


class DispenseParams(SkillParams):
    """Dose ``amount`` of ``spice``; with ``arm``, the arm holds ``container`` under the spout."""

    skill_name = "dispense"

    dispenser: ApplianceRef = Field(default="spice_dispenser", description="Dispenser id.")
    spice: str = Field(description="Ingredient module (a choice of the dispenser).")
    amount: Mass = Field(gt=0.0, description="Mass to dispense (e.g. 2 g).")
    arm: Arm | None = Field(default=None, description="Arm holding the container under the spout.")
    container: HoldableRef | None = Field(default=None, description="Held container.")
    at: FrameRef | None = Field(default=None, description="Spout frame to hold the container at.")

    @model_validator(mode="after")
    def _arm_and_container(self) -> DispenseParams:
        if (self.arm is None) != (self.container is None):
            raise ValueError("'arm' and 'container' go together (who holds what under the spout)")
        return self

    def bind(self, world: WorldIndex) -> tuple[SkillParams, list[Problem]]:
        params, problems = super().bind(world)
        if problems:
            return params, problems
        _, found = check_command(
            world, self.dispenser, "dispense", {"spice": self.spice, "amount": self.amount}
        )
        fixed = [
            Problem(("dispenser",) if p.field == ("command",) else p.field, p.code, p.message)
            for p in found
        ]
        return params, fixed

    def apply(self, hands: Hands, world: WorldIndex) -> Hands:
        if self.arm is not None and self.container is not None:
            require_holding(hands, self.arm, self.container, "container")
        return hands
