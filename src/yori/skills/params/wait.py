"""``wait``: wait a duration, or until an appliance condition holds (with a timeout)."""

from __future__ import annotations

from pydantic import Field, model_validator

from yori.exceptions import UnknownNameError
from yori.schemas.units import Duration
from yori.schemas.world import WorldIndex
from yori.skills.params.base import Problem, SkillParams

__all__ = ["WaitParams"]


class WaitParams(SkillParams):
    """``wait: {duration: 30 s}`` or ``wait: {until: deep_fryer.timer_done, timeout: 300 s}``."""

    skill_name = "wait"

    duration: Duration | None = Field(default=None, ge=0.0, le=4 * 3600.0, description="Time.")
    until: str | None = Field(
        default=None,
        pattern=r"^[A-Za-z_][A-Za-z0-9_]*\.[A-Za-z_][A-Za-z0-9_]*$",
        description="'<appliance>.<condition>' (a boolean status of the appliance's type).",
    )
    timeout: Duration | None = Field(
        default=None, gt=0.0, le=4 * 3600.0, description="Fail if the condition is not met in time."
    )

    @model_validator(mode="after")
    def _one_of(self) -> WaitParams:
        if (self.duration is None) == (self.until is None):
            raise ValueError("give exactly one of 'duration' or 'until'")
        if self.until is not None and self.timeout is None:
            raise ValueError("'until' needs a 'timeout' (how long to wait at most)")
        if self.duration is not None and self.timeout is not None:
            raise ValueError("'timeout' only applies to 'until'")
        return self

    @property
    def condition(self) -> tuple[str, str] | None:
        """``(appliance, condition)`` of ``until``."""
        if self.until is None:
            return None
        device, name = self.until.split(".", 1)
        return device, name

    def bind(self, world: WorldIndex) -> tuple[SkillParams, list[Problem]]:
        params, problems = super().bind(world)
        cond = self.condition
        if cond is None:
            return params, problems
        device, name = cond
        if device not in world.appliances:
            exc = UnknownNameError("appliance", device, world.appliances)
            return params, [*problems, Problem(("until",), "R004", str(exc))]
        kind = world.appliance_type(device)
        if kind is None:
            return params, [*problems, Problem(("until",), "R004", f"{device!r} has no type")]
        if name not in kind.conditions:
            exc = UnknownNameError(f"{kind.name} condition", name, kind.conditions)
            problems.append(Problem(("until",), "R011", str(exc)))
        return params, problems
