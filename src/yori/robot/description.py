"""The robot description: joints, limits, actuators and link mass properties, from one file.

``models/yori_dual_arm/description.yaml`` is the single source of truth; the URDF and the MJCF
are generated from it (:mod:`yori.robot.generate`). The file describes the waist and the left arm;
the right arm is its mirror image (joint names ``right_*``, BEAR ids 7-11).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Literal

import numpy as np
import yaml
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from yori.exceptions import InvalidInputError, UnknownNameError
from yori.robot.paths import model_dir

__all__ = [
    "ARMS",
    "ARM_JOINTS",
    "ActuatorSpec",
    "JointSpec",
    "PartSpec",
    "RobotDescription",
    "load_description",
]

ARMS: tuple[str, str] = ("left", "right")
#: The five arm joints, proximal to distal (seed 2.1.2).
ARM_JOINTS: tuple[str, ...] = (
    "shoulder_yaw",
    "shoulder_pitch",
    "elbow",
    "wrist_pitch",
    "wrist_roll",
)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ActuatorSpec(_Strict):
    """One BEAR actuator model (seed Fig. 2.9) plus our assumptions."""

    model: str = ""
    mass: float = Field(gt=0, description="kg")
    size: tuple[float, float, float] = Field(description="housing extents, m")
    continuous_torque: float = Field(gt=0, description="stall torque for 15 s, N m")
    peak_torque: float = Field(gt=0, description="stall torque for 1.5 s, N m")
    speed_constant: float = Field(gt=0, description="rpm per volt")
    bus_voltage: float = Field(gt=0, description="supply voltage, V")
    torque_constant: float = Field(gt=0, description="output torque per q-axis amp, N m/A")
    armature: float = Field(ge=0, description="reflected rotor inertia, kg m^2")
    friction: float = Field(ge=0, description="Coulomb friction, N m")

    @property
    def no_load_speed(self) -> float:
        """Output speed at the bus voltage with no load, rad/s."""
        return self.speed_constant * self.bus_voltage * 2.0 * np.pi / 60.0


class _JointEntry(_Strict):
    name: str
    bear_id: int = Field(ge=1, le=252)
    actuator: str
    lower: float
    upper: float
    velocity_limit: float = Field(gt=0)


@dataclass(frozen=True)
class JointSpec:
    """One joint: name, BEAR id, limits (model convention) and its actuator."""

    name: str
    bear_id: int
    lower: float
    upper: float
    velocity_limit: float
    actuator: ActuatorSpec

    @property
    def effort_limit(self) -> float:
        """Peak torque of the joint's actuator, N m."""
        return self.actuator.peak_torque

    @property
    def continuous_torque(self) -> float:
        return self.actuator.continuous_torque


class PartSpec(_Strict):
    """A rigid part of a link, in the link's DH frame."""

    name: str
    shape: Literal["box", "tube", "point", "actuator"]
    pos: tuple[float, float, float]
    mass: float | None = Field(default=None, gt=0)
    size: tuple[float, float, float] | None = None
    radius: float | None = None
    length: float | None = None
    axis: Literal["x", "y", "z"] = "z"
    actuator: str | None = None


class _File(_Strict):
    yori: Literal[1]
    kind: Literal["robot_description"]
    name: str
    base_height: float
    tcp_offset: float
    actuators: dict[str, ActuatorSpec]
    joints: list[_JointEntry]
    links: dict[str, list[PartSpec]]


@dataclass(frozen=True)
class RobotDescription:
    """The whole robot: 11 joints (waist, left 1-5, right 1-5) and the link parts."""

    name: str
    base_height: float
    tcp_offset: float
    actuators: Mapping[str, ActuatorSpec]
    joints: tuple[JointSpec, ...]
    links: Mapping[str, tuple[PartSpec, ...]]

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    def _array(self, attr: str) -> NDArray[np.float64]:
        return np.array([getattr(j, attr) for j in self.joints], dtype=float)

    @property
    def lower(self) -> NDArray[np.float64]:
        return self._array("lower")

    @property
    def upper(self) -> NDArray[np.float64]:
        return self._array("upper")

    @property
    def velocity_limit(self) -> NDArray[np.float64]:
        return self._array("velocity_limit")

    @property
    def effort_limit(self) -> NDArray[np.float64]:
        """Peak torque per joint, N m."""
        return self._array("effort_limit")

    @property
    def continuous_torque(self) -> NDArray[np.float64]:
        return self._array("continuous_torque")

    def joint(self, name: str) -> JointSpec:
        for j in self.joints:
            if j.name == name:
                return j
        raise UnknownNameError("joint", name, self.joint_names)

    def joint_index(self, name: str) -> int:
        return self.joint_names.index(self.joint(name).name)

    def arm_joint_names(self, arm: str) -> tuple[str, ...]:
        """The five joints of ``arm``."""
        _check_arm(arm)
        return tuple(f"{arm}_{j}" for j in ARM_JOINTS)

    def chain_joint_names(self, arm: str) -> tuple[str, ...]:
        """The six joints of ``arm``'s kinematic chain: the shared waist, then the arm."""
        return ("waist", *self.arm_joint_names(arm))

    def chain_indices(self, arm: str) -> tuple[int, ...]:
        """Indices of the chain joints in the 11-joint vector."""
        return tuple(self.joint_index(n) for n in self.chain_joint_names(arm))


def _check_arm(arm: str) -> None:
    if arm not in ARMS:
        raise UnknownNameError("arm", arm, ARMS)


def _expand(file: _File) -> RobotDescription:
    acts = {k: v.model_copy(update={"model": k}) for k, v in file.actuators.items()}
    joints: list[JointSpec] = []
    by_name = {j.name: j for j in file.joints}
    if "waist" not in by_name or set(by_name) - {"waist"} != set(ARM_JOINTS):
        raise InvalidInputError(
            f"robot description must list joints waist + {', '.join(ARM_JOINTS)}; "
            f"got {', '.join(by_name)}"
        )
    for j in file.joints:
        if j.actuator not in acts:
            raise UnknownNameError("actuator", j.actuator, acts)
        if not j.lower < j.upper:
            raise InvalidInputError(f"joint {j.name}: lower limit must be below upper")

    def spec(entry: _JointEntry, name: str, bear_id: int) -> JointSpec:
        return JointSpec(
            name=name,
            bear_id=bear_id,
            lower=entry.lower,
            upper=entry.upper,
            velocity_limit=entry.velocity_limit,
            actuator=acts[entry.actuator],
        )

    waist = by_name["waist"]
    joints.append(spec(waist, "waist", waist.bear_id))
    for side, id_shift in (("left", 0), ("right", len(ARM_JOINTS))):
        for name in ARM_JOINTS:
            j = by_name[name]
            joints.append(spec(j, f"{side}_{name}", j.bear_id + id_shift))
    links = {k: tuple(v) for k, v in file.links.items()}
    return RobotDescription(
        name=file.name,
        base_height=file.base_height,
        tcp_offset=file.tcp_offset,
        actuators=acts,
        joints=tuple(joints),
        links=links,
    )


def parse_description(path: Path) -> RobotDescription:
    """Load and validate a description file (see ``description.yaml``)."""
    try:
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
        return _expand(_File.model_validate(raw))
    except (OSError, yaml.YAMLError, ValidationError) as exc:
        raise InvalidInputError(f"{path}: invalid robot description: {exc}") from exc


@cache
def load_description() -> RobotDescription:
    """The packaged YORI dual-arm description (cached; it is immutable)."""
    return parse_description(model_dir() / "description.yaml")
