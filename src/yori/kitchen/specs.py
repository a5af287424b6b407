"""Building blocks of a kitchen layout: modules, frames, tools, objects, placements.

See :mod:`yori.kitchen.layout` for the conventions (frames, units) and the top-level model.
"""

from __future__ import annotations

import functools
import json
import math
from importlib import resources
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from yori.kitchen.frames import FrameKind

__all__ = [
    "DEFAULT_TILT",
    "MODULE_TYPES",
    "OBJECT_TYPES",
    "RESTING_KINDS",
    "TOOL_TYPES",
    "Approach",
    "FrameSpec",
    "GraspSpec",
    "LayoutReferenceError",
    "Material",
    "Model",
    "ModuleSpec",
    "Name",
    "ObjectSpec",
    "Placement",
    "RingSpec",
    "RobotPlacement",
    "ToolSpec",
    "smdra_table",
]

MODULE_TYPES: tuple[str, ...] = (
    "storage_shelf",
    "rotating_pot",
    "dish_trolley",
    "convection_oven",
    "salamander_broiler",
    "deep_fryer",
    "pasta_cooker",
    "spice_dispenser",
    "induction_cooktop",
    "food_processor",
    "tool_rack",
)
"""Module types: the seed's Fig. 3.2 A-I, then food processor and tool rack (catalog order)."""

TOOL_TYPES: tuple[str, ...] = ("fry_basket", "induction_pan", "squeegee", "tongs", "pot", "spatula")
OBJECT_TYPES: tuple[str, ...] = ("food", "plate", "tray", "box")

ModuleType = Literal[
    "storage_shelf",
    "rotating_pot",
    "dish_trolley",
    "convection_oven",
    "salamander_broiler",
    "deep_fryer",
    "pasta_cooker",
    "spice_dispenser",
    "induction_cooktop",
    "food_processor",
    "tool_rack",
]
ToolType = Literal["fry_basket", "induction_pan", "squeegee", "tongs", "pot", "spatula"]
ObjectType = Literal["food", "plate", "tray", "box"]

Name = Annotated[
    str,
    Field(
        pattern=r"^[a-z][a-z0-9]*(_[a-z0-9]+)*$",
        max_length=48,
        description="snake_case name (no dots, no double underscores)",
    ),
]
Vec3 = tuple[float, float, float]
PositiveVec3 = tuple[
    Annotated[float, Field(gt=0)], Annotated[float, Field(gt=0)], Annotated[float, Field(gt=0)]
]
RESTING_KINDS = (FrameKind.SLOT, FrameKind.MOUNT, FrameKind.TOOL, FrameKind.WORK)


class LayoutReferenceError(ValueError):
    """A cross-reference error inside a layout; ``loc`` is the offending key path."""

    def __init__(self, message: str, loc: tuple[str | int, ...]) -> None:
        super().__init__(message)
        self.loc = loc


class Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


Approach = Vec3 | Literal["radial"]
_APPROACH_TEXT = (
    "Direction the tool point moves along to arrive (becomes the frame's z axis): a vector in "
    "the owner's frame, or 'radial' = away from the robot's waist axis through the frame, "
    "tilted down by 'tilt' from the vertical (reachable by this 5-DoF arm almost everywhere)."
)
DEFAULT_TILT = math.radians(60.0)


def _check_approach(approach: Approach) -> None:
    if approach != "radial" and math.hypot(*approach) < 1e-6:
        raise ValueError("approach must be a non-zero vector or 'radial'")


class FrameSpec(Model):
    """A frame a module offers, in the module frame."""

    name: Name = Field(description="Local name; the full name is '<module>.<name>'.")
    kind: FrameKind = Field(description="What the frame is for: slot, mount, drop, outlet, ...")
    position: Vec3 = Field(description="Origin in the module frame, m (slots: on the surface).")
    approach: Approach = Field(default="radial", description=_APPROACH_TEXT)
    tilt: float = Field(
        default=DEFAULT_TILT,
        ge=0.0,
        le=math.pi,
        description="Radial approach: angle from "
        "straight down, rad (0 = from above, pi/2 = horizontal).",
    )
    description: str = Field(default="", description="What happens at this frame.")

    @model_validator(mode="after")
    def _unit_approach(self) -> FrameSpec:
        _check_approach(self.approach)
        return self


class GraspSpec(Model):
    """A grasp (tool-changer latch) point on a tool or object, in its body frame.

    A 'radial' approach is evaluated at the body's initial pose and then fixed in the body.
    """

    position: Vec3 = Field(description="Grasp point in the body frame, m.")
    approach: Approach = Field(default="radial", description=_APPROACH_TEXT)
    tilt: float = Field(
        default=DEFAULT_TILT,
        ge=0.0,
        le=math.pi,
        description="Radial approach: angle from straight down, rad.",
    )

    @model_validator(mode="after")
    def _unit_approach(self) -> GraspSpec:
        _check_approach(self.approach)
        return self


class Placement(Model):
    """Where a module stands: a ring index around the robot, or explicit x, y (and yaw)."""

    ring: int | None = Field(default=None, ge=0, description="Ring position index.")
    x: float | None = Field(default=None, description="World x of the front-edge centre, m.")
    y: float | None = Field(default=None, description="World y of the front-edge centre, m.")
    z: float = Field(default=0.0, ge=0.0, description="Base height (stacked modules), m.")
    yaw: float | None = Field(
        default=None, description="Heading of the module x axis, rad (default: facing the robot)."
    )

    @model_validator(mode="after")
    def _one_kind(self) -> Placement:
        explicit = self.x is not None or self.y is not None
        if self.ring is None and not (self.x is not None and self.y is not None):
            raise ValueError("give either 'ring' or both 'x' and 'y'")
        if self.ring is not None and explicit:
            raise ValueError("give either 'ring' or 'x'/'y', not both")
        return self


class RingSpec(Model):
    """The ring of module positions around the robot (seed Fig. 3.2)."""

    radius: float = Field(gt=0, description="Waist axis to module front edges, m.")
    count: int = Field(ge=1, le=36, description="Number of equally spaced ring positions.")
    start: float = Field(default=0.0, description="Angle of position 0 from robot x, rad.")


class RobotPlacement(Model):
    """The robot's body (torso) frame in the world."""

    position: Vec3 = Field(default=(0.0, 0.0, 1.25), description="Body frame origin, m.")
    yaw: float = Field(default=0.0, description="Body frame heading, rad.")


_Unit = Annotated[float, Field(ge=0.0, le=1.0)]
_SMDRA_TABLE = ("data", "friction", "materials", "materials.json")
"""Package data: SMDRA's measured mean coefficient and mean texture colour of each measured
material (written by ``benchmarks/smdra_materials.py`` from the dataset; read, never the dataset,
at run time)."""


@functools.lru_cache(maxsize=1)
def smdra_table() -> dict[str, tuple[float, tuple[float, float, float]]]:
    """SMDRA material (snake_case) -> (measured mean friction, mean texture RGB in [0, 1])."""
    index = json.loads(resources.files("yori").joinpath(*_SMDRA_TABLE).read_text())
    rgb = index.get("rgb", {})
    return {
        name.replace(" ", "_"): (float(mu), tuple(rgb.get(name, (0.7, 0.7, 0.7))))
        for name, mu in index["friction"].items()
    }


class Material(Model):
    """Surface material of a movable body (the grasp force law uses its friction).

    Either ``smdra: <material>`` -- one of the SMDRA dataset's measured materials, which sets the
    friction (the dataset's mean measured coefficient) and the colour (its texture's mean) and
    lets ``friction: estimate`` grasps look at its texture -- or an explicit ``friction``.
    """

    model_config = ConfigDict(
        extra="forbid",
        frozen=True,
        populate_by_name=True,
        json_schema_extra=lambda schema: schema.update(required=[]),
    )

    smdra: str | None = Field(
        default=None,
        description="SMDRA material (cardboard, carpet, concrete, grass, rubber, sand, "
        "stainless_steel, wood): friction and colour from the dataset.",
    )
    name: str = Field(
        default="",
        description="Material name, e.g. stainless_steel, raw_beef (default: the SMDRA material).",
    )
    friction: float = Field(
        default=0.0,
        gt=0,
        le=2.0,
        description="Coulomb friction coefficient against the tool (required without 'smdra').",
    )
    rgb: tuple[_Unit, _Unit, _Unit] | None = Field(
        default=None, description="Display colour, 0-1 (default: the SMDRA texture's mean)."
    )

    @model_validator(mode="before")
    @classmethod
    def _from_smdra(cls, data: object) -> object:
        if not isinstance(data, dict):
            return data
        smdra = data.get("smdra")
        if smdra is None:
            missing = [k for k in ("name", "friction") if k not in data]
            if missing:
                raise ValueError(
                    f"missing {' and '.join(repr(k) for k in missing)}: give 'name' and "
                    "'friction', or 'smdra' (a measured SMDRA material)"
                )
            return data
        table = smdra_table()
        key = str(smdra).replace(" ", "_")
        if key not in table:
            raise ValueError(f"unknown SMDRA material {smdra!r}; valid: {', '.join(sorted(table))}")
        if "friction" in data:
            raise ValueError(
                "give either 'smdra' (the friction is the dataset's measured one) or "
                "'friction', not both"
            )
        mu, rgb = table[key]
        return {
            **data,
            "smdra": key,
            "friction": mu,
            "name": data.get("name") or key,
            "rgb": data.get("rgb", rgb),
        }


class ModuleSpec(Model):
    """One modular unit (its own microcontroller on the appliance bus, seed Fig. 3.4)."""

    name: Name = Field(description="Unique module name; prefixes its frames.")
    type: ModuleType = Field(description="Module type (appliance catalog name).")
    bus_id: int = Field(ge=1, le=254, description="Appliance microcontroller ID on the bus.")
    pose: Placement = Field(description="Where the module stands.")
    size: PositiveVec3 = Field(description="(depth, width, worktop height) of the cabinet, m.")
    frames: tuple[FrameSpec, ...] = Field(default=(), description="Frames the module offers.")
    step_depth: float | None = Field(
        default=None,
        gt=0,
        description="Stepped modules (storage_shelf, tool_rack, dish_trolley): depth of the "
        "front step, m (default: half the depth).",
    )
    step_height: float | None = Field(
        default=None,
        gt=0,
        description="Stepped modules: height of the back step, m (default: the highest "
        "slot/tool frame behind the step).",
    )
    description: str = Field(default="", description="Free text.")

    @model_validator(mode="after")
    def _unique_frames(self) -> ModuleSpec:
        names = [f.name for f in self.frames]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"duplicate frame names {dup}")
        return self


class _Movable(Model):
    name: Name = Field(description="Unique name; its grasp frame is '<name>.grasp'.")
    mass: float = Field(gt=0, le=20.0, description="Mass, kg.")
    size: PositiveVec3 = Field(description="Extents of the main body (x, y, z), m.")
    material: Material = Field(description="Surface material.")
    at: str = Field(description="Initial resting frame (a module slot/mount/tool holder).")
    yaw: float = Field(default=0.0, description="Extra heading relative to the holder, rad.")
    grasp: GraspSpec | None = Field(default=None, description="Grasp point; default: top centre.")

    def grasp_spec(self) -> GraspSpec:
        """The grasp point (default: top centre, approached from above)."""
        return self.grasp or GraspSpec(position=(0.0, 0.0, self.size[2]))


class ToolSpec(_Movable):
    """A tool the arms pick up with the tool changer (seed 3.1: no human-like hand)."""

    type: ToolType = Field(description="Tool type (selects the geometry).")
    interface: str = Field(default="yori_tc1", description="Tool-changer interface the tool fits.")
    tip: Vec3 | None = Field(default=None, description="Working point in the tool frame, m.")


class ObjectSpec(_Movable):
    """A movable body: food portion, plate, tray, the box for receiving."""

    type: ObjectType = Field(description="Object type.")
    shape: Literal["box", "cylinder"] = Field(
        default="box", description="Collision shape; cylinder uses size x as diameter."
    )
