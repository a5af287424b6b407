"""``move``: move an arm's tool point to a named frame or a named robot pose."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from yori.schemas.units import Duration
from yori.skills.params.base import Arm, TargetRef, TimedParams

__all__ = ["POSES", "MoveParams"]

POSES = ("home", "ready", "stow")


class MoveParams(TimedParams):
    """Move to ``to`` (a kitchen frame) or ``pose`` (home / ready / stow); exactly one."""

    skill_name = "move"

    arm: Arm = Field(description="Arm to move.")
    to: TargetRef | None = Field(
        default=None, description="Target frame (or above an object/tool)."
    )
    pose: Literal["home", "ready", "stow"] | None = Field(
        default=None, description="Named joint-space pose."
    )
    duration: Duration | None = Field(default=None, gt=0.0, le=60.0, description="Motion time.")
    controller: Literal["inverse_dynamics", "impedance", "mpc"] = Field(
        default="inverse_dynamics",
        description=(
            "Controller during the motion: inverse dynamics (stiff), task-space impedance "
            "(compliant), or the jerk-optimised MPC over the motion's own trajectory."
        ),
    )

    @model_validator(mode="after")
    def _one_target(self) -> MoveParams:
        if (self.to is None) == (self.pose is None):
            raise ValueError("give exactly one of 'to' (a frame) or 'pose' (home, ready, stow)")
        return self
