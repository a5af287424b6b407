"""Pydantic models of the file headers: recipe, motion and robot configuration.

Every file starts with ``yori: 1`` (the file-format version) and ``kind:``. Steps are validated
step by step by :mod:`yori.engine.compiler.compile` (so every error has its own position); here they are
a list of mappings. The kitchen layout model lives in :mod:`yori.kitchen.layout`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from yori.schemas.timing import TIMING_DESCRIPTION, TimingLaw
from yori.schemas.units import Duration

__all__ = [
    "FILE_VERSION",
    "BearBackendConfig",
    "JointLimitOverride",
    "MotionFile",
    "MotionParam",
    "ParamValue",
    "RecipeFile",
    "RobotFile",
    "SimBackendConfig",
    "StepPolicy",
]

FILE_VERSION = 1
ParamValue = str | int | float | bool
Identifier = Annotated[str, Field(pattern=r"^[a-z][a-z0-9_]*$", max_length=64)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class RecipeFile(_Strict):
    """A dish: parameters, the kitchen it runs in, and its steps."""

    yori: Literal[1] = Field(description="File-format version (1).")
    kind: Literal["recipe"] = Field(description="File kind.")
    name: Identifier = Field(description="Recipe name (snake_case).")
    description: str = Field(default="", description="What the dish is.")
    kitchen: str = Field(
        default="kitchens/yori_cell.yaml", description="Kitchen layout file (search path)."
    )
    robot: str | None = Field(default=None, description="Robot configuration file (optional).")
    timing: TimingLaw | None = Field(
        default=None, description=TIMING_DESCRIPTION + " A step's own timing wins."
    )
    params: dict[Identifier, ParamValue] = Field(
        default_factory=dict, description="Values for ${name} substitution (quantities as text)."
    )
    steps: list[Any] = Field(min_length=1, description="The behaviour sequence.")


class MotionParam(_Strict):
    """A parameter of a reusable motion; without ``default`` it must be given in ``with:``."""

    description: str = Field(default="", description="What the parameter means.")
    default: ParamValue | None = Field(default=None, description="Value when not given.")


class MotionFile(_Strict):
    """A reusable, parameterised behaviour sequence (``use: motions/x.yaml`` + ``with:``)."""

    yori: Literal[1] = Field(description="File-format version (1).")
    kind: Literal["motion"] = Field(description="File kind.")
    name: Identifier = Field(description="Motion name (snake_case).")
    description: str = Field(default="", description="What the motion does.")
    params: dict[Identifier, MotionParam] = Field(
        default_factory=dict, description="Parameters, used as ${name} in the steps."
    )
    steps: list[Any] = Field(min_length=1, description="The behaviour sequence.")


class StepPolicy(_Strict):
    """Modifiers every step may carry next to its skill or control key."""

    name: str | None = Field(default=None, description="Label shown in reports and logs.")
    retry: int = Field(default=0, ge=0, le=10, description="Extra attempts after a failure.")
    timeout: Duration | None = Field(
        default=None, gt=0.0, description="Fail the step if it runs longer (per attempt)."
    )
    on_failure: list[Any] | None = Field(
        default=None,
        description="Recovery steps after the last failed attempt; the failure still propagates.",
    )
    after: str | list[str] | None = Field(
        default=None,
        description=(
            "Top-level steps (by name) whose result this top-level step needs: when orders are "
            "scheduled together it starts after them, whatever else it shares with them."
        ),
    )
    hold_max: Duration | None = Field(
        default=None,
        ge=0.0,
        description=(
            "Top-level step: the most its result may wait for the next step of the dish (food "
            "timing when orders are scheduled together: a seared steak plated within 30 s)."
        ),
    )


class JointLimitOverride(_Strict):
    """Narrow a joint's limits (never widen: checked against the robot description)."""

    lower: float | None = Field(default=None, description="Lower position limit (rad).")
    upper: float | None = Field(default=None, description="Upper position limit (rad).")
    velocity: float | None = Field(default=None, gt=0.0, description="Velocity limit (rad/s).")
    torque: float | None = Field(default=None, gt=0.0, description="Torque limit (N m).")


class SimBackendConfig(_Strict):
    """The MuJoCo simulation backend."""

    type: Literal["sim"] = "sim"
    realtime: bool = Field(default=False, description="Pace the simulation to wall-clock time.")
    timestep: Duration = Field(default=0.001, gt=0.0, le=0.01, description="Physics step.")


class BearBackendConfig(_Strict):
    """Real BEAR actuators over CAN (python-can) or RS-485."""

    type: Literal["bear"] = "bear"
    transport: Literal["can", "rs485"] = Field(default="can", description="Bus type.")
    interface: str = Field(default="socketcan", description="python-can interface name.")
    channels: dict[str, str] = Field(
        default_factory=lambda: {"left": "can0", "right": "can1"},
        description="Bus channel per chain (left, right, body).",
    )
    port: str | None = Field(default=None, description="Serial port for rs485.")


class RobotFile(_Strict):
    """Robot configuration: model, actuator assignment and limit overrides, backend."""

    yori: Literal[1] = Field(description="File-format version (1).")
    kind: Literal["robot"] = Field(description="File kind.")
    name: Identifier = Field(description="Configuration name.")
    model: Literal["yori_dual_arm"] = Field(default="yori_dual_arm", description="Robot model.")
    actuators: dict[str, Literal["koala", "panda", "panda_plus"]] = Field(
        default_factory=dict, description="Joint name -> BEAR model override."
    )
    limits: dict[str, JointLimitOverride] = Field(
        default_factory=dict, description="Joint name -> limit overrides."
    )
    backend: SimBackendConfig | BearBackendConfig = Field(
        default_factory=SimBackendConfig, discriminator="type", description="Where to run."
    )
