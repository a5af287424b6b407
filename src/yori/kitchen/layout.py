"""The kitchen layout file (``kind: kitchen``): modules, tools, objects and the robot's place.

A layout is plain data validated by pydantic (``extra="forbid"``, every field described, so the
exported JSON Schema drives editor completion). Units are SI: metres, radians, kilograms.

Conventions (docs/kitchen.md has the long version):

* **World**: x forward from the robot, y to its left, z up, origin on the floor under the
  waist axis. The robot's body (torso) frame sits at ``robot.position``.
* **Module frame**: origin on the floor at the middle of the module's front edge (the edge that
  faces the robot), x pointing away from the robot (into the module), z up. ``size`` is
  (depth along x, width along y, worktop height). A module placed on ring index ``i`` stands at
  angle ``ring.start + i * 2 pi / ring.count`` (counter-clockwise = to the robot's left) with its
  front edge ``ring.radius`` from the waist axis, facing the robot.
* **Tool / object frame**: origin at the bottom centre of the body; parked with its x axis along
  the holding module's x axis (handles point to -x, toward the robot) turned by ``yaw``.
* **Frame orientation**: see :mod:`yori.kitchen.frames` (z = approach direction).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from functools import cached_property
from types import MappingProxyType
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from yori.exceptions import UnknownNameError, closest
from yori.kitchen.frames import (
    Frame,
    FrameKind,
    frame_name,
    frame_rotation,
    quat_from_matrix,
    rot_z,
)
from yori.kitchen.specs import (
    MODULE_TYPES,
    OBJECT_TYPES,
    RESTING_KINDS,
    TOOL_TYPES,
    Approach,
    FrameSpec,
    GraspSpec,
    LayoutReferenceError,
    Material,
    Model,
    ModuleSpec,
    Name,
    ObjectSpec,
    Placement,
    RingSpec,
    RobotPlacement,
    ToolSpec,
    Vec3,
)

__all__ = [
    "MODULE_TYPES",
    "OBJECT_TYPES",
    "TOOL_TYPES",
    "FrameSpec",
    "GraspSpec",
    "KitchenLayout",
    "LayoutReferenceError",
    "Material",
    "ModuleSpec",
    "ObjectSpec",
    "Placement",
    "RingSpec",
    "RobotPlacement",
    "ToolSpec",
]


class KitchenLayout(Model):
    """A kitchen cell: the robot in the middle of modules, with tools and objects."""

    yori: Literal[1] = Field(description="File-format version.")
    kind: Literal["kitchen"] = Field(description="File kind.")
    name: Name = Field(description="Layout name.")
    description: str = Field(default="", description="Free text.")
    robot: RobotPlacement = Field(default_factory=RobotPlacement, description="Robot base.")
    ring: RingSpec = Field(description="Ring of module positions.")
    module_specs: tuple[ModuleSpec, ...] = Field(alias="modules", description="Modules.")
    tool_specs: tuple[ToolSpec, ...] = Field(default=(), alias="tools", description="Tools.")
    object_specs: tuple[ObjectSpec, ...] = Field(
        default=(), alias="objects", description="Objects."
    )

    @model_validator(mode="after")
    def _references(self) -> KitchenLayout:
        seen: dict[str, str] = {}
        named: list[tuple[str, tuple[ModuleSpec | ToolSpec | ObjectSpec, ...]]] = [
            ("modules", self.module_specs),
            ("tools", self.tool_specs),
            ("objects", self.object_specs),
        ]
        for group, items in named:
            for i, item in enumerate(items):
                if item.name in seen:
                    raise LayoutReferenceError(
                        f"name {item.name!r} is already used in {seen[item.name]}: names must be "
                        "unique across modules, tools and objects",
                        (group, i, "name"),
                    )
                seen[item.name] = group
        ids: dict[int, str] = {}
        for i, m in enumerate(self.module_specs):
            if m.bus_id in ids:
                raise LayoutReferenceError(
                    f"bus_id {m.bus_id} is already used by {ids[m.bus_id]!r}: each module has "
                    "its own ID",
                    ("modules", i, "bus_id"),
                )
            ids[m.bus_id] = m.name
            if m.pose.ring is not None and m.pose.ring >= self.ring.count:
                raise LayoutReferenceError(
                    f"ring index {m.pose.ring} is out of range 0..{self.ring.count - 1}",
                    ("modules", i, "pose", "ring"),
                )
        resting = sorted(
            frame_name(m.name, f.name)
            for m in self.module_specs
            for f in m.frames
            if f.kind in RESTING_KINDS
        )
        used: dict[str, str] = {}
        bodies: list[tuple[str, int, ToolSpec | ObjectSpec]]
        bodies = [("tools", i, b) for i, b in enumerate(self.tool_specs)]
        bodies += [("objects", i, b) for i, b in enumerate(self.object_specs)]
        for group, i, body in bodies:
            if body.at not in resting:
                hint = closest(body.at, resting)
                extra = f"did you mean {hint!r}? " if hint else ""
                raise LayoutReferenceError(
                    f"{body.at!r} is not a slot/mount/tool/work frame of a module; {extra}"
                    f"valid: {', '.join(resting)}",
                    (group, i, "at"),
                )
            if body.at in used:
                raise LayoutReferenceError(
                    f"{body.name!r} and {used[body.at]!r} both start at {body.at!r}",
                    (group, i, "at"),
                )
            used[body.at] = body.name
        return self

    # -- lookups -------------------------------------------------------------------------------
    def appliances(self) -> Mapping[str, ModuleSpec]:
        """Every module by name (each has a bus ID, passive shelves included)."""
        return MappingProxyType({m.name: m for m in self.module_specs})

    def tools(self) -> Mapping[str, ToolSpec]:
        """Every tool by name."""
        return MappingProxyType({t.name: t for t in self.tool_specs})

    def objects(self) -> Mapping[str, ObjectSpec]:
        """Every movable object by name."""
        return MappingProxyType({o.name: o for o in self.object_specs})

    def body(self, name: str) -> ToolSpec | ObjectSpec | None:
        """The tool or movable object ``name`` (tool and object names are distinct), or None."""
        return self.tools().get(name) or self.objects().get(name)

    def module(self, name: str) -> ModuleSpec:
        """The module ``name`` or :class:`UnknownNameError`."""
        found = self.appliances().get(name)
        if found is None:
            raise UnknownNameError("module", name, self.appliances())
        return found

    # -- poses ---------------------------------------------------------------------------------
    def module_pose(self, name: str) -> NDArray[np.float64]:
        """4x4 world pose of module ``name``'s frame."""
        m = self.module(name)
        rx, ry = self.robot.position[0], self.robot.position[1]
        if m.pose.ring is not None:
            angle = self.robot.yaw + self.ring.start + m.pose.ring * 2.0 * math.pi / self.ring.count
            x = rx + self.ring.radius * math.cos(angle)
            y = ry + self.ring.radius * math.sin(angle)
            yaw = angle if m.pose.yaw is None else m.pose.yaw
        else:
            x, y = float(m.pose.x or 0.0), float(m.pose.y or 0.0)
            yaw = math.atan2(y - ry, x - rx) if m.pose.yaw is None else m.pose.yaw
        T = np.eye(4)
        T[:3, :3] = rot_z(yaw)
        T[:3, 3] = (x, y, m.pose.z)
        return T

    def body_pose(self, name: str) -> NDArray[np.float64]:
        """4x4 initial world pose of tool or object ``name`` (bottom centre, resting)."""
        body = self.body(name)
        if body is None:
            raise UnknownNameError("tool or object", name, [*self.tools(), *self.objects()])
        owner, local = body.at.split(".", 1)
        spec = next(f for f in self.module(owner).frames if f.name == local)
        M = self.module_pose(owner)
        T = np.eye(4)
        T[:3, :3] = M[:3, :3] @ rot_z(body.yaw)
        T[:3, 3] = M[:3, :3] @ np.asarray(spec.position) + M[:3, 3]
        return T

    def frames(self) -> Mapping[str, Frame]:
        """Every named frame with its world pose: module frames, then tool/object grasp frames
        (built once: the layout is immutable)."""
        return self._frames

    @cached_property
    def _frames(self) -> Mapping[str, Frame]:
        out: dict[str, Frame] = {}
        xy = (self.robot.position[0], self.robot.position[1])
        for m in self.module_specs:
            M = self.module_pose(m.name)
            for f in m.frames:
                name = frame_name(m.name, f.name)
                out[name] = _make_frame(
                    name,
                    m.name,
                    f.kind,
                    M,
                    f.position,
                    f.approach,
                    f.tilt,
                    False,
                    f.description,
                    xy,
                )
        for body in (*self.tool_specs, *self.object_specs):
            B = self.body_pose(body.name)
            g = body.grasp_spec()
            name = frame_name(body.name, "grasp")
            text = f"grasp point of {body.name} (initial pose)"
            out[name] = _make_frame(
                name,
                body.name,
                FrameKind.HANDLE,
                B,
                g.position,
                g.approach,
                g.tilt,
                True,
                text,
                xy,
            )
        return MappingProxyType(out)

    def frame(self, name: str) -> Frame:
        """The frame ``name`` or :class:`UnknownNameError` listing the frames."""
        frames = self.frames()
        if name not in frames:
            raise UnknownNameError("frame", name, frames)
        return frames[name]


def _make_frame(
    name: str,
    owner: str,
    kind: FrameKind,
    parent: NDArray[np.float64],
    position: Vec3,
    approach: Approach,
    tilt: float,
    movable: bool,
    description: str,
    robot_xy: tuple[float, float],
) -> Frame:
    R = parent[:3, :3]
    p = R @ np.asarray(position, dtype=float) + parent[:3, 3]
    if approach == "radial":
        phi = math.atan2(p[1] - robot_xy[1], p[0] - robot_xy[0])
        st, ct = math.sin(tilt), math.cos(tilt)
        a = np.array([math.cos(phi) * st, math.sin(phi) * st, -ct])
        hint = np.array([math.cos(phi), math.sin(phi), 0.0])
    else:
        a = R @ np.asarray(approach, dtype=float)
        hint = R[:, 0]
    rot = frame_rotation(a, hint, R[:, 2])
    pos = (float(p[0]), float(p[1]), float(p[2]))
    return Frame(name, owner, kind, pos, quat_from_matrix(rot), movable, description)
